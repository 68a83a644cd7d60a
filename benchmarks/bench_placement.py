"""Placement throughput (issue 12): case 1's seam, camera front, every rule, the UR-like,
one task per placement, as `weldcpp place` runs them (weldcpp.execution.run_tasks, no
store). Side by side in one run: in this process, a Dask LocalCluster of 1 worker and of
2 workers (the cluster started beforehand, not timed), batched as run_tasks batches and
unbatched (one future per task). Dask's overhead per task is the workers' wall time not
spent in tasks: (wall x workers - summed task time) / tasks. The load (`uptime`) before
each figure, since the machine is shared.

Run: .venv/bin/python benchmarks/bench_placement.py [N_PLACEMENTS] > benchmarks/bench_placement.txt
"""

from __future__ import annotations

import os
import sys

from weldcpp.execution import client_for, close_client, run_tasks
from weldcpp.placement.tasks import PlacementTask, run_batch, task_key
from weldcpp.study import resolve_case


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def tasks(n: int, offset: float) -> dict:
    """n distinct placements (a 1 cm grid around base A, shifted by ``offset`` so that no
    two runs share a placement)."""
    case = str(resolve_case("case1"))
    side = int(n ** 0.5) + 1
    out = {}
    for k in range(n):
        t = PlacementTask(case, "ur_like", "A", round(-0.1 + 0.01 * (k % side) + offset, 6),
                          round(-0.1 + 0.01 * (k // side), 6), "1", "front")
        out[task_key(t)] = t
    return out


def line(what: str, stats, n: int, before: str) -> str:
    per_min = n / stats.wall_s * 60
    task_ms = stats.compute_s / n * 1e3
    overhead_ms = max(0.0, stats.wall_s * stats.workers - stats.compute_s) / n * 1e3
    return (f"| {what} | {stats.workers} | {stats.batches} | {per_min:,.0f} | {task_ms:.1f} | {overhead_ms:.2f} | "
            f"{100 * overhead_ms / task_ms:.1f} | {before} |")


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 240
    print(f"# bench_placement: {n} placements of case 1's seam 1 (602 samples), ur_like, camera front, every rule; "
          f"{os.cpu_count()} cores")
    print("| run | workers | Dask futures | placements / min | task ms (in the worker) | overhead ms / task | "
          "overhead % of task | load before |")
    print("|---|---|---|---|---|---|---|---|")
    run_batch(list(tasks(2, 0.5).items()))  # warm this process (case, scene, robot)
    rows = {}
    before = load()
    _, s = run_tasks(tasks(n, 0.0), run_batch, jobs=0)
    print(line("in this process (no Dask)", s, n, before), flush=True)
    for workers in (1, 2):
        client = client_for(workers)
        try:
            client.run(run_batch, list(tasks(2, 0.5).items()))  # warm every worker
            before = load()
            _, s = run_tasks(tasks(n, 0.001 * workers), run_batch, client=client)
            rows[workers] = s
            print(line(f"LocalCluster, batched ({s.batches} batches)", s, n, before), flush=True)
            before = load()
            _, s1 = run_tasks(tasks(n, 0.002 + 0.001 * workers), run_batch, client=client, batch_size=1)
            print(line("LocalCluster, one future per task", s1, n, before), flush=True)
        finally:
            close_client(client)
    ratio = rows[1].wall_s / rows[2].wall_s
    per_min = n / rows[2].wall_s * 60
    print(f"\n1 -> 2 workers (batched): {ratio:.2f}x; 2 workers: {per_min:,.0f} placements/min "
          f"(goal 10,000: {'met' if per_min >= 10_000 else 'not met'}; load now {load()})")


if __name__ == "__main__":
    main()
