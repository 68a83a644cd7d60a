"""Issue 27's speed figure: one-at-a-time over the default parameters of all five cases
for the paper's two arms, on the execution layer placement uses (a Dask LocalCluster),
with 2 workers and with 1, alternately, each with an empty store, so that both see the
same load. Prints each wall time with `uptime`'s load before it and the speed-up on 2
workers (goal >= 1.7x).

    .venv/bin/python benchmarks/bench_sensitivity.py [ROUNDS] [CASE...]
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

from weldcpp import sensitivity
from weldcpp.result_store import ResultStore


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def timed(plan, jobs: int, folder: Path) -> float:
    with ResultStore(folder / f"store_{jobs}_{time.monotonic_ns()}.sqlite") as store:
        t0 = time.perf_counter()
        sensitivity.run(plan, jobs=jobs, store=store)
        return time.perf_counter() - t0


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    cases = sys.argv[2:] or None
    plan = sensitivity.plan(cases, ["puma_like", "ur_like"], method="oat")
    print(f"{len(plan.tasks)} runs: " + ", ".join(f"{c.case} {len(c.factors)} parameters" for c in plan.cases))
    with tempfile.TemporaryDirectory() as tmp:
        timed(sensitivity.plan(["case1"], ["puma_like"], ["link_radius_scale"], "oat"), 0, Path(tmp))  # warm caches
        two, one = [], []
        for r in range(rounds):
            before = load()
            two.append(timed(plan, 2, Path(tmp)))
            mid = load()
            one.append(timed(plan, 1, Path(tmp)))
            print(f"round {r + 1}: 2 workers {two[-1]:.1f} s (load {before}), 1 worker {one[-1]:.1f} s (load {mid})")
    print(f"speed-up on 2 workers: {min(one) / min(two):.2f}x (best of {rounds}; {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
