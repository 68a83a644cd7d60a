"""The free spin's cost against one fixed-spin evaluation of the same seam (issue 11's goal:
free spin <= 5x a fixed spin), per case, robot and base: weldcpp._core.evaluate_path with
camera "front" and with the free spin (10-degree grid plus the exact front and behind
spins, the case's objective), on one thread, best of N, in the same run.

Run it with two builds to compare commits (same seams, same order):
    .venv/bin/python benchmarks/bench_free_spin.py [--repeat 3] [--cases case4 ...]
    /tmp/before/.venv/bin/python benchmarks/bench_free_spin.py ...
"""

from __future__ import annotations

import argparse
import os
from functools import partial

import weldcpp
from common import best_s
from weldcpp import cases
from weldcpp.evaluation import SPIN_OBJECTIVE


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cases", nargs="*", default=["case1", "case2", "case3", "case4", "case5"])
    args = ap.parse_args()
    load = os.getloadavg()
    print(f"# load before: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; {os.cpu_count()} cores; {weldcpp.__file__}")
    print("| case | robot | base | seam | samples | fixed (front) ms | free ms | free / fixed |")
    print("|---|---|---|---|---|---|---|---|")
    tot_fixed = tot_free = 0.0
    for f in cases.bundled():
        case = cases.load_case(f)
        if case.id not in args.cases:
            continue
        scene = case.scene()
        objective = SPIN_OBJECTIVE.get(case.criterion.name, "longest_run")
        for robot_name in ("puma_like", "ur_like"):
            robot = weldcpp.robots.load(robot_name)
            for base in case.bases.values():
                for seam in case.seams:
                    fixed = case.path(seam, "front")
                    free = case.path(seam, "free")
                    kw = {"mount": base.mounted_on, "threads": 1}
                    t_fixed = best_s(partial(weldcpp._core.evaluate_path, robot, fixed.contact_tips, fixed.times,
                                             base.pose, scene, **kw), args.repeat)
                    t_free = best_s(partial(weldcpp._core.evaluate_path, robot, free.contact_tips, free.times,
                                            base.pose, scene, free_spin=True, spin_objective=objective, **kw),
                                    args.repeat)
                    tot_fixed += t_fixed
                    tot_free += t_free
                    print(f"| {case.id} | {robot_name} | {base.name} | {seam} | {len(fixed.poses)} | "
                          f"{t_fixed * 1e3:.1f} | {t_free * 1e3:.1f} | {t_free / t_fixed:.1f} |")
    print(f"| all | | | | | {tot_fixed * 1e3:.0f} | {tot_free * 1e3:.0f} | {tot_free / tot_fixed:.1f} |")
    print(f"# load after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
