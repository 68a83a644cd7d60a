"""A stop request (SIGINT, SIGTERM) that cannot be lost.

The CLI's signal handler raises KeyboardInterrupt wherever the main thread happens to be.
When that is a garbage-collector callback or a ``__del__`` (dask.distributed installs a gc
callback), Python prints "Exception ignored in ..." and carries on, so a SIGTERM to
`weldcpp place` was once lost and the sweep ran to its end (CI, tests/test_results_faults.py).
The handler therefore also records the signal here, and the long loops call :func:`check`
(or iterate through :func:`checked`) between tasks, which raises it again."""

from __future__ import annotations

_requested: int | None = None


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


def clear() -> None:
    """Forget the request (once the command has stopped, e.g. between tests in one process)."""
    global _requested
    _requested = None


__all__ = ["check", "checked", "clear", "request"]
