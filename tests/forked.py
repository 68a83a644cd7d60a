"""Run a function in a forked child (issue 16): a crash (a signal) or a hang (no answer
within a limit) is reported to the test instead of killing or blocking the runner. The
limit guards against hangs only; no test asserts on how fast anything runs."""

from __future__ import annotations

import os
import pickle
import resource
import select
import signal
import time
import traceback
from dataclasses import dataclass


@dataclass
class Outcome:
    kind: str  # "returned", "raised", "crashed" (by a signal), "hung" (killed at the limit)
    value: object = None  # what fn returned
    error_type: str = ""  # the exception's class name, e.g. "CaseError"
    error_bases: tuple = ()  # its classes' names along the MRO (to check "is a ValueError")
    message: str = ""
    detail: str = ""  # the traceback, or the signal


def run_forked(fn, *args, limit_s: float = 30.0, memory_bytes: int | None = None) -> Outcome:
    """``fn(*args)`` in a forked child; ``memory_bytes`` caps the child's address space
    growth (RLIMIT_AS above what it has mapped already), so a large allocation fails."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        os.close(r)
        try:
            if memory_bytes is not None:
                with open("/proc/self/statm") as f:
                    mapped = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
                resource.setrlimit(resource.RLIMIT_AS, (mapped + memory_bytes, resource.RLIM_INFINITY))
            try:
                out = Outcome("returned", value=fn(*args))
            except BaseException as e:  # noqa: BLE001 - reported to the parent as data
                out = Outcome("raised", error_type=type(e).__name__,
                              error_bases=tuple(c.__name__ for c in type(e).__mro__), message=str(e),
                              detail=traceback.format_exc())
            data = pickle.dumps(out)
        except BaseException as e:  # noqa: BLE001 - e.g. an unpicklable value
            data = pickle.dumps(Outcome("raised", error_type=type(e).__name__, message=str(e),
                                        detail=traceback.format_exc()))
        with os.fdopen(w, "wb") as f:
            f.write(data)
        os._exit(0)
    os.close(w)
    chunks, deadline = [], time.monotonic() + limit_s
    with os.fdopen(r, "rb") as f:
        while True:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([f], [], [], left)[0]:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                return Outcome("hung", detail=f"no answer within {limit_s} s")
            chunk = os.read(f.fileno(), 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return Outcome("crashed", detail=f"signal {signal.Signals(os.WTERMSIG(status)).name}")
    if not chunks:
        return Outcome("crashed", detail=f"exit status {os.waitstatus_to_exitcode(status)} without an answer")
    return pickle.loads(b"".join(chunks))
