"""Run a call in a forked child, so that a crash (SIGABRT, SIGSEGV) or a hang of the C++
core fails one test instead of killing the test runner (issue 16).

`run_forked(fn)` returns an Outcome: "ok" with fn's value (picklable), "error" with the
exception's type name and message, "crash" with the signal, or "hang" past the time
limit (the child is then killed). It also captures what the child writes to stderr (the
library must print nothing). tests/forked.py is its twin for the case-file suites (with
arguments and a memory cap); the two grew in parallel and are not merged yet."""

import os
import pickle
import select
import signal
import time
from dataclasses import dataclass
from typing import Any, Callable


@dataclass
class Outcome:
    kind: str  # "ok", "error", "crash", "hang"
    value: Any = None  # fn's value (ok)
    error_type: str = ""  # exception class name (error)
    message: str = ""  # exception message (error), signal name (crash)
    stderr: bytes = b""  # what the child wrote to fd 2 (the library must print nothing)

    def __str__(self) -> str:
        if self.kind == "error":
            return f"{self.error_type}: {self.message}"
        return f"{self.kind} {self.message}".strip()


def _read_both(out_fd: int, err_fd: int, deadline: float) -> tuple[bytes, bytes, bool]:
    """Both pipes until the child closes them (True) or the deadline passes (False); read
    together, so that a child writing much to stderr cannot block on a full pipe."""
    data = {out_fd: [], err_fd: []}
    open_fds = [out_fd, err_fd]
    while open_fds:
        left = deadline - time.monotonic()
        ready = select.select(open_fds, [], [], left)[0] if left > 0 else []
        if not ready:
            return b"".join(data[out_fd]), b"".join(data[err_fd]), False
        for fd in ready:
            chunk = os.read(fd, 1 << 16)
            if chunk:
                data[fd].append(chunk)
            else:
                open_fds.remove(fd)
    return b"".join(data[out_fd]), b"".join(data[err_fd]), True


def run_forked(fn: Callable[[], Any], timeout_s: float = 20.0) -> Outcome:
    """fn() in a forked child with a time limit of timeout_s (a hang, not a speed test)."""
    out_r, out_w = os.pipe()
    err_r, err_w = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: never returns into the test runner
        code = 0
        try:
            os.close(out_r)
            os.close(err_r)
            os.dup2(err_w, 2)
            try:
                result = ("ok", fn())
            except BaseException as e:  # noqa: BLE001 - reported to the parent, not swallowed
                result = ("error", (type(e).__name__, str(e)))
            try:
                payload = pickle.dumps(result)
            except Exception as e:  # noqa: BLE001
                payload = pickle.dumps(("error", ("PicklingError", f"result not picklable: {e}")))
            os.write(out_w, payload)
        except BaseException:  # noqa: BLE001
            code = 3
        finally:
            os._exit(code)
    os.close(out_w)
    os.close(err_w)
    deadline = time.monotonic() + timeout_s
    try:
        payload, stderr, done = _read_both(out_r, err_r, deadline)
    finally:
        os.close(out_r)
        os.close(err_r)
    if not done:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        return Outcome("hang", message=f"no result after {timeout_s} s", stderr=stderr)
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return Outcome("crash", message=signal.Signals(os.WTERMSIG(status)).name, stderr=stderr)
    if not payload:
        return Outcome("crash", message=f"exit status {os.WEXITSTATUS(status)}", stderr=stderr)
    kind, value = pickle.loads(payload)
    if kind == "ok":
        return Outcome("ok", value=value, stderr=stderr)
    return Outcome("error", error_type=value[0], message=value[1], stderr=stderr)
