"""A stop request (SIGINT, SIGTERM) that cannot be lost.

The CLI's signal handler raises KeyboardInterrupt wherever the main thread happens to be.
When that is a garbage-collector callback or a ``__del__`` (dask.distributed installs a gc
callback), Python prints "Exception ignored in ..." and carries on, so a SIGTERM to
`weldcpp place` was once lost and the sweep ran to its end (CI, tests/test_results_faults.py).
The handler therefore also records the signal here, and the long loops call :func:`check`
(or iterate through :func:`checked`) between tasks, which raises it again. Inside
:func:`deferred` the handler only records the signal, raised when the block ends."""

from __future__ import annotations

import contextlib
import sys

_requested: int | None = None
_deferring = 0  # nesting depth of deferred() blocks


def request(signum: int) -> None:
    """Record that ``signum`` asked this process to stop."""
    global _requested
    _requested = signum


def check() -> None:
    """Raise KeyboardInterrupt(signum) if a stop was requested and has not yet unwound."""
    if _requested is not None:
        raise KeyboardInterrupt(_requested)


def checked(results):
    """The items of ``results``, with :func:`check` before each is handed on (task loops)."""
    for item in results:
        check()
        yield item


def deferring() -> bool:
    """True inside :func:`deferred`: the CLI's handler then records a signal, raising nothing."""
    return _deferring > 0


def requested() -> int | None:
    """The signal that asked this process to stop, or None."""
    return _requested


@contextlib.contextmanager
def deferred():
    """A block that a stop request does not interrupt: it is raised (KeyboardInterrupt) when
    the outermost such block ends. For what cannot be undone half-way: a Dask cluster
    interrupted while it starts or closes cannot be closed any more; its workers then stay
    in "init", and Dask's exit hook prints a traceback after "stopped by SIGTERM" (issue 16)."""
    global _deferring
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
    if not _deferring:
        check()


@contextlib.contextmanager
def quiet_lost_raises():
    """A block where the KeyboardInterrupt of a recorded stop request, raised where Python
    ignores it (a gc callback, a ``__del__``), is not printed as "Exception ignored in ...":
    it is not lost (:func:`check` raises it again), so the traceback would only bury the
    command's one-line "stopped by SIGTERM" (CI once showed it above that line). Every other
    unraisable exception goes to the hook that was there before."""
    previous = sys.unraisablehook

    def hook(unraisable):
        if isinstance(unraisable.exc_value, KeyboardInterrupt) and _requested is not None:
            return
        previous(unraisable)

    sys.unraisablehook = hook
    try:
        yield
    finally:
        sys.unraisablehook = previous


def clear() -> None:
    """Forget the request (once the command has stopped, e.g. between tests in one process)."""
    global _requested
    _requested = None


__all__ = ["check", "checked", "clear", "deferred", "deferring", "quiet_lost_raises", "request", "requested"]
