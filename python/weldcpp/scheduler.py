"""A ``--scheduler`` address, checked before dask.distributed's Client is given it (issue 30).

dask.distributed's Client bounds the TCP connect by its timeout, but not the handshake
that follows it: a port that accepts and never answers hung `weldcpp place` for 855 s, and
inside the block that defers SIGINT and SIGTERM while a client starts (weldcpp.interrupts)
neither stopped it. A peer that answers something other than Dask's protocol (an HTTP
server) ended in a 49-line traceback about a 6 EiB message. So :func:`probe` first talks
to the peer itself, within one deadline for the whole exchange (connect, handshake, an
``identity`` request that only a scheduler answers with ``"type": "Scheduler"``), on an
event loop in a thread of its own, while this thread waits in short steps that a signal
interrupts. Any failure is one line (:class:`SchedulerError`)."""

from __future__ import annotations

import argparse
import asyncio
import math
import os
import threading

# The default of --scheduler-timeout, as dask.distributed's Client's own connect timeout.
DEFAULT_TIMEOUT_S = 10.0
SCHEMES = ("tcp", "tls")  # what a Client reaches a scheduler by (inproc:// is this process's own)
_POLL_S = 0.1  # how often the waiting thread wakes: a signal is handled at the latest then


class SchedulerError(ValueError):
    """A --scheduler that is malformed, cannot be reached, or is not a Dask scheduler."""


def _shown(address: str) -> str:
    return address if address.isprintable() else repr(address)


def parse(address: str) -> tuple[str, str, int]:
    """(scheme, host, port) of ``address`` (tcp://HOST:PORT, tls://HOST:PORT or HOST:PORT);
    SchedulerError naming what is wrong. An empty address is an error: it once ran the
    tasks locally without a word (issue 30)."""
    from distributed.comm.addressing import parse_address, parse_host_port

    if not address.strip():
        raise SchedulerError("--scheduler: expected tcp://HOST:PORT, got an empty string")
    where = f"--scheduler {_shown(address)}"
    scheme, loc = parse_address(address.strip())
    if scheme not in SCHEMES:
        raise SchedulerError(f"{where}: unknown scheme {scheme!r}; expected tcp://HOST:PORT (or tls://)")
    _, colon, tail = loc.rpartition(":")
    if colon and "]" not in tail and not tail.isdigit():
        raise SchedulerError(f"{where}: port {tail!r} is not a number; expected tcp://HOST:PORT")
    try:
        host, port = parse_host_port(loc)
    except ValueError as e:
        raise SchedulerError(f"{where}: expected tcp://HOST:PORT ({e})") from None
    if not host:
        raise SchedulerError(f"{where}: no host; expected tcp://HOST:PORT")
    if not 0 < port < 65536:
        raise SchedulerError(f"{where}: port {port} is not in 1..65535")
    return scheme, host, port


def address_argument(text: str) -> str:
    """argparse type of --scheduler: the address, checked by :func:`parse`."""
    try:
        parse(text)
    except SchedulerError as e:
        raise argparse.ArgumentTypeError(str(e).removeprefix("--scheduler: ").removeprefix("--scheduler ")) from None
    return text.strip()


def timeout_argument(text: str) -> float:
    """argparse type of --scheduler-timeout: seconds, finite and above 0."""
    try:
        t = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
    if not (math.isfinite(t) and t > 0):
        raise argparse.ArgumentTypeError(f"expected seconds above 0, got {text!r}")
    return t


def add_arguments(parser, group=None, help_scheduler: str = "a running Dask scheduler instead") -> None:
    """--scheduler (into ``group``, e.g. one exclusive of --jobs, else ``parser``) and
    --scheduler-timeout."""
    (group or parser).add_argument("--scheduler", type=address_argument, metavar="tcp://HOST:PORT",
                                   help=help_scheduler)
    parser.add_argument("--scheduler-timeout", type=timeout_argument, metavar="SECONDS",
                        help=f"with --scheduler: how long to wait for it to connect and answer (default "
                             f"{DEFAULT_TIMEOUT_S:g})")


def timeout_of(args) -> float:
    """--scheduler-timeout, or the default; an error without --scheduler (it would do nothing)."""
    if args.scheduler_timeout is None:
        return DEFAULT_TIMEOUT_S
    if args.scheduler is None:
        raise SchedulerError("--scheduler-timeout: only with --scheduler")
    return args.scheduler_timeout


async def _exchange(address: str, scheme: str, host: str, port: int, timeout: float, stage: list) -> dict:
    from distributed.comm import connect
    from distributed.security import Security

    stage[0] = "connect"
    if scheme == "tcp":  # a refused or unroutable port in one line now, not after retries
        _, writer = await asyncio.open_connection(host, port)
        writer.close()
    stage[0] = "handshake"
    comm = await connect(address, timeout=timeout, **Security().get_connection_args("client"))
    try:
        stage[0] = "identity"
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def probe(address: str, timeout: float = DEFAULT_TIMEOUT_S) -> dict:
    """The identity of the Dask scheduler at ``address`` (its ``identity`` answer), within
    ``timeout`` seconds for connect, handshake and answer together; SchedulerError (one line)
    otherwise. A SIGINT or SIGTERM meanwhile raises here as anywhere (weldcpp.interrupts)."""
    scheme, host, port = parse(address)
    address = address.strip()
    where = f"--scheduler {_shown(address)}"
    stage = ["connect"]
    out: dict = {}
    running: dict = {}

    async def bounded():
        running["loop"], running["task"] = asyncio.get_running_loop(), asyncio.current_task()
        return await asyncio.wait_for(_exchange(address, scheme, host, port, timeout, stage), timeout)

    def run():
        try:
            out["identity"] = asyncio.run(bounded())
        except BaseException as e:  # noqa: BLE001 - reported by the waiting thread
            out["error"] = e

    # A thread of its own: the waiting thread stays free for signals, and a caller's running
    # event loop (a notebook's) is not this one.
    thread = threading.Thread(target=run, name="weldcpp-scheduler-probe", daemon=True)
    thread.start()
    try:
        while thread.is_alive():
            thread.join(_POLL_S)
    except BaseException:  # a stop request: the exchange is cancelled, its socket closed
        if "task" in running:
            running["loop"].call_soon_threadsafe(running["task"].cancel)
        raise
    if "error" in out:
        raise SchedulerError(_failure(where, stage[0], timeout, out["error"])) from None
    identity = out["identity"]
    kind = identity.get("type") if isinstance(identity, dict) else None
    if kind != "Scheduler":
        what = f"a Dask {kind}" if isinstance(kind, str) and kind.isprintable() else "something"
        raise SchedulerError(f"{where}: answered as {what}, not as a Dask scheduler")
    return identity


def _failure(where: str, stage: str, timeout: float, e: BaseException) -> str:
    from .messages import one_line

    if isinstance(e, (asyncio.TimeoutError, TimeoutError)):
        if stage == "connect":
            return f"{where}: cannot connect (no connection within {timeout:g} s)"
        return (f"{where}: connected, but no Dask scheduler answered within {timeout:g} s (is it one? "
                "--scheduler-timeout sets the wait)")
    if stage == "connect" and isinstance(e, OSError):
        return f"{where}: cannot connect ({os.strerror(e.errno) if e.errno else one_line(e)})"
    from distributed.comm.core import CommClosedError

    if isinstance(e, CommClosedError):
        return f"{where}: closed the connection without answering as a Dask scheduler"
    reason = one_line(e)[:200] or type(e).__name__
    return f"{where}: does not speak Dask's protocol ({type(e).__name__}: {reason})"


__all__ = ["DEFAULT_TIMEOUT_S", "SCHEMES", "SchedulerError", "add_arguments", "address_argument", "parse", "probe",
           "timeout_argument", "timeout_of"]
