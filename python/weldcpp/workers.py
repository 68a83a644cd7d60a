"""Worker processes that stop with their parent (issue 16).

Before this, SIGTERM to `weldcpp study --jobs 2` left workers that went on writing plots
after the parent died, and `--jobs 1000` started hundreds of processes. Here:

- :func:`worker_pool` is a ProcessPoolExecutor whose workers ignore SIGINT (Ctrl-C reaches
  the whole process group; the parent alone decides) and die with the parent even when it
  is killed outright (Linux ``prctl(PR_SET_PDEATHSIG)``); on any exception leaving the
  ``with`` block, KeyboardInterrupt included, the queued tasks are cancelled and every
  worker is terminated at once instead of being waited for;
- :func:`cap_jobs` caps a worker count at the cores this process may use.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
from concurrent.futures import ProcessPoolExecutor

from . import main_guard

_PR_SET_PDEATHSIG = 1
_STOP_TIMEOUT_S = 5.0  # a terminated worker that has not exited by then is killed


def cores() -> int:
    """The cores this process may run on (its CPU affinity, not the machine's count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def cap_jobs(jobs: int, force: bool = False) -> tuple[int, str | None]:
    """``jobs`` capped at :func:`cores` unless ``force``; the note says so, or is None."""
    n = cores()
    if jobs <= n or force:
        return jobs, None
    return n, f"--jobs {jobs} capped at {n}, the cores available (--force-jobs to start {jobs} workers)"


def _init_worker(parent: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)


def stop(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued tasks and end every worker now (terminate, then kill)."""
    # The executor keeps its processes in a private mapping; Python < 3.14 has no public
    # terminate_workers(), and shutdown() would wait for the running tasks.
    procs = list((getattr(pool, "_processes", None) or {}).values())
    # The call queue's feeder thread may be blocked writing a task into the pipe of a worker
    # about to be terminated; the executor's manager thread then waits for it forever at
    # exit (Python 3.11's join_executor_internals joins the queue's thread), and so does the
    # interpreter: seen once in a CI run, "stopped by SIGTERM" printed and the process alive
    # 120 s later. The tasks are cancelled anyway: do not wait for that thread.
    with contextlib.suppress(Exception):
        pool._call_queue.cancel_join_thread()
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.terminate()
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(_STOP_TIMEOUT_S)
            if p.is_alive():
                p.kill()
                p.join()


@contextlib.contextmanager
def worker_pool(jobs: int):
    """A ProcessPoolExecutor of ``jobs`` workers that stop with the parent (see above)."""
    # Forked workers do not import the main script; spawned ones (macOS, Python 3.14's
    # forkserver) do, and would run a script's unguarded study again (weldcpp.main_guard).
    if multiprocessing.get_start_method() != "fork":
        main_guard.check(f"jobs={jobs} starts {jobs} worker processes", "jobs=1")
    pool = ProcessPoolExecutor(max_workers=jobs, initializer=_init_worker, initargs=(os.getpid(),))
    try:
        yield pool
    except BaseException:
        stop(pool)
        raise
    pool.shutdown(wait=True)
