"""Running the study's plan: each RunSpec evaluated (weldcpp.evaluate) into its records
(weldcpp.study.records), in this process or in a pool of worker processes that every stage
of the study shares (weldcpp.workers)."""

from __future__ import annotations

from functools import partial

from .. import interrupts
from ..evaluation import evaluate
from ..workers import worker_pool
from .plan import RunSpec, load_case_cached
from .records import posture_record, profile_of, run_record


def run_one(spec: RunSpec, threads: int = 0) -> tuple[list[dict], dict, dict | None]:
    """Evaluate one run: (posture records, run record, best posture's profile)."""
    res = evaluate(load_case_cached(spec.case_file), spec.engine_robot, spec.base, spec.seam, spec.camera,
                   spin_step_deg=spec.spin_step_deg, threads=threads, torque_model=spec.torque_model)
    records = [posture_record(spec, res, p) for p in res.postures]
    return records, run_record(spec, res), (profile_of(res, res.best) if res.best is not None else None)


def pool_map(fn, items: list, jobs: int, pool=None, chunksize: int = 1):
    """fn over items, in order: in this process when jobs <= 1, else in ``pool`` (a
    ProcessPoolExecutor shared by the study's stages, so that its workers keep the cases and
    scenes they have loaded) or a pool of its own."""
    # interrupts.checked: a stop whose KeyboardInterrupt was swallowed ends the loop.
    if jobs <= 1:
        yield from interrupts.checked(map(fn, items))
    elif pool is not None:
        yield from interrupts.checked(pool.map(fn, items, chunksize=chunksize))
    else:
        with worker_pool(jobs) as own:  # stops its workers on an interrupt (weldcpp.workers)
            yield from interrupts.checked(own.map(fn, items, chunksize=chunksize))


def execute(specs: list[RunSpec], jobs: int = 1, progress=None, pool=None, threads: int | None = None):
    """Run the specs (in worker processes when jobs > 1), yielding results in spec order.
    ``threads``: the engine's threads per evaluation (default: every core in this process,
    1 in each worker)."""
    # Chunks keep one case per worker for a while (its scene is loaded once per process);
    # each worker evaluates on one thread, the processes share the cores.
    fn = partial(run_one, threads=(0 if jobs <= 1 else 1) if threads is None else threads)
    for out in pool_map(fn, specs, jobs, pool, chunksize=max(1, len(specs) // (8 * jobs))):
        # Counted before the yield: run_study zips the results with the plan and so never
        # resumes this generator after the last one (the bar stopped at N-1/N).
        if progress:
            progress(1)
        yield out


__all__ = ["execute", "pool_map", "run_one"]
