"""Where tasks run (design.md "an execution module"): in this process, on a Dask
LocalCluster of N worker processes, or on any running Dask scheduler, with finished
results kept in a weldcpp.result_store.ResultStore. Callers hand over keyed tasks and a
batch function; they do not know where the work runs.

The idiom is dask.distributed's own: ``Client.map`` over batches, then ``as_completed``.
Tasks are batched (a batch is one Dask future) so that the scheduler's per-future cost,
some milliseconds, stays a small share of the work (benchmarks/bench_placement.py
measures it). Results are returned by key, so they do not depend on the number of workers
or the order batches finish in."""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

from . import interrupts, main_guard
from . import scheduler as scheduler_check

# Batches per worker when the batch size is left to run_tasks: enough for the load to even
# out between workers, few enough for Dask's overhead per batch to vanish.
BATCHES_PER_WORKER = 6
MAX_BATCH = 64

# Dask configuration of the LocalCluster's workers. Dask's statistical profiler samples
# every worker thread's stack every 10 ms (under the GIL) for the dashboard's profile page,
# which these clusters do not serve. Off, 2 workers made about 5 % more placements a
# minute (benchmarks/bench_placement.txt, issue 12: medians of 3 rounds in one run).
WORKER_CONFIG = {"distributed.worker.profile.enabled": False}


class ExecutionError(ValueError):
    """A bad --jobs or --scheduler, or a scheduler that cannot be reached."""


@dataclass
class RunStats:
    """What a run did: tasks evaluated now, taken from the store, their summed compute
    seconds (in the workers), the wall time and the number of workers."""

    evaluated: int = 0
    from_store: int = 0
    compute_s: float = 0.0
    wall_s: float = 0.0
    workers: int = 0
    batches: int = 0


def _batches(items: list, size: int) -> list[list]:
    return [items[i:i + size] for i in range(0, len(items), size)]


def client_for(jobs: int = 1, scheduler: str | None = None, timeout: float = scheduler_check.DEFAULT_TIMEOUT_S):
    """A dask.distributed Client: of ``scheduler`` (tcp://HOST:PORT) when given, else of a new
    LocalCluster of ``jobs`` single-threaded worker processes (closed with the client).
    ``timeout``: seconds for the scheduler to connect and answer (weldcpp.scheduler)."""
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        # issue 30: probed first, within the timeout and interruptible; the Client's own
        # handshake is not bounded, and runs where a stop request is deferred (see below).
        scheduler_check.probe(scheduler, timeout)
        try:
            with interrupts.deferred():  # see below
                client = Client(scheduler.strip(), timeout=timeout)
                if interrupts.requested() is not None:
                    client.close()
            return client
        except (OSError, TimeoutError) as e:
            raise ExecutionError(f"--scheduler {scheduler}: cannot connect ({e})") from None
    if jobs < 1:
        raise ExecutionError(f"--jobs: expected at least 1 worker, got {jobs}")
    # Dask spawns its workers (unless configured to fork), each importing the main script
    # again (weldcpp.main_guard).
    if dask.config.get("distributed.worker.multiprocessing-method", "spawn") != "fork":
        main_guard.check(f"jobs={jobs} starts {jobs} Dask worker processes", "jobs=0")
    # A SIGINT or SIGTERM while the cluster starts is raised once it has started, and closed
    # (issue 16: interrupted half-way, its workers stayed in "init" and Dask's exit hook
    # printed a traceback after "stopped by SIGTERM").
    with interrupts.deferred(), dask.config.set(WORKER_CONFIG):
        # The scheduler's HTTP server on a free port: on 8787, a second cluster (two `place`
        # runs at once) warned "Port 8787 is already in use" over three lines of stderr.
        cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=":0",
                               scheduler_kwargs={"dashboard": False}, silence_logs=logging.ERROR)
        client = Client(cluster)
        client._weldcpp_cluster = cluster  # closed with the client, see close_client
        if interrupts.requested() is not None:
            close_client(client)
    return client


def close_client(client) -> None:
    """Close the client and its LocalCluster, if it made one; a stop request meanwhile is
    raised afterwards (a cluster interrupted while closing cannot be closed again)."""
    cluster = getattr(client, "_weldcpp_cluster", None)
    with interrupts.deferred():
        client.close()
        if cluster is not None:
            cluster.close()


def run_tasks(tasks: dict, run_batch, *, store=None, jobs: int = 1, scheduler: str | None = None, client=None,
              progress=None, batch_size: int | None = None) -> tuple[dict, RunStats]:
    """Results of ``tasks`` (key -> task) by key: from ``store`` where it has them, the rest
    computed by ``run_batch`` (a module-level function from a list of (key, task) to a list
    of (key, result, seconds)) and put into the store as each batch completes.

    ``jobs`` 0 computes in this process (no Dask); otherwise on ``client``, or a client of
    ``scheduler``, or of a LocalCluster of ``jobs`` workers made (and closed) here.
    ``progress(n)`` is called with the number of tasks done, the stored ones first."""
    t0 = time.perf_counter()
    stats = RunStats()
    results = {}
    missing = []
    for key, task in tasks.items():
        hit = store.get(key) if store is not None else None
        if hit is not None:
            results[key] = hit
        else:
            missing.append((key, task))
    stats.from_store = len(results)
    if progress and results:
        progress(len(results))

    def done(out):
        interrupts.check()  # a SIGTERM whose KeyboardInterrupt was swallowed stops here
        if store is not None:
            store.put_many((k, r) for k, r, _ in out)
        for k, r, sec in out:
            results[k] = r
            stats.compute_s += sec
        stats.evaluated += len(out)
        stats.batches += 1
        if progress:
            progress(len(out))

    if missing and jobs == 0 and client is None and scheduler is None:
        stats.workers = 1
        for batch in _batches(missing, batch_size or 1):
            done(run_batch(batch))
    elif missing:
        own = client is None
        client = client or client_for(jobs, scheduler)
        try:
            from dask.distributed import as_completed

            stats.workers = max(1, len(client.scheduler_info()["workers"]))
            size = batch_size or max(1, min(MAX_BATCH, math.ceil(len(missing) / (BATCHES_PER_WORKER * stats.workers))))
            futures = client.map(run_batch, _batches(missing, size), pure=False)
            for future in as_completed(futures):
                done(future.result())
        finally:
            if own:
                close_client(client)
    stats.wall_s = time.perf_counter() - t0
    return results, stats


__all__ = ["ExecutionError", "RunStats", "client_for", "close_client", "run_tasks"]
