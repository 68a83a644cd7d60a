"""Closed-form IK, all solutions: µs per pose in a batch of 100,000 poses and per single
Python call, next to ur-analytic-ik on UR5e in the same run.

Run: .venv/bin/python benchmarks/bench_ik.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import ur_analytic_ik
import weldcpp
from common import once_us, per_call_us, table

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from dh_urdf import TEST_DH, urdf_from_dh


def main() -> None:
    rng = np.random.default_rng(0)
    ur5e = weldcpp.Robot.from_urdf_string(urdf_from_dh("ur5e", TEST_DH["ur5e"]), tool="flange")
    X = ur5e.fk(rng.uniform(-np.pi, np.pi, (100_000, 6)))
    few = X[:20_000]

    def theirs_loop():
        for x in few:
            ur_analytic_ik.ur5e.inverse_kinematics(x)

    def ours_loop():
        for x in few:
            ur5e.ik(x)

    rows = [
        ("UR5e, one Python call per pose", once_us(ours_loop, len(few), 3), once_us(theirs_loop, len(few), 3)),
        ("UR5e, our batch of 100,000 vs their per-pose call", once_us(lambda: ur5e.ik_batch(X), len(X)),
         once_us(theirs_loop, len(few), 3)),
    ]
    print("UR5e, all solutions per pose (ur-analytic-ik has no batch call: a Python loop)")
    print(table(rows, "weldcpp", "ur-analytic-ik"))
    print("\nBundled robots, batch of 100,000 poses (weld-tip frame, tool handled inside)")
    print("| robot | batch µs/pose | single call µs/pose |\n|---|---|---|")
    for name in weldcpp.robots.names():
        print(bundled_row(name, rng))


def bundled_row(name: str, rng: np.random.Generator) -> str:
    robot = weldcpp.robots.load(name)
    X = robot.fk(rng.uniform(-np.pi, np.pi, (100_000, 6)))
    one = X[0]
    return (f"| {name} | {once_us(lambda: robot.ik_batch(X), len(X)):.3f} | "
            f"{per_call_us(lambda: robot.ik(one), 20_000):.3f} |")


if __name__ == "__main__":
    main()
