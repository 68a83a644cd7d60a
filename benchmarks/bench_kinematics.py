"""fk and gravity_torques, single calls and batches of 10,000, next to Pinocchio
(framesForwardKinematics, computeGeneralizedGravity) on the same URDF in the same run.

Run: .venv/bin/python benchmarks/bench_kinematics.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import weldcpp
from common import once_us, per_call_us, table

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_statics import pinocchio_q as pin_q


def bench_robot(name: str, rng: np.random.Generator) -> None:
    robot = weldcpp.robots.load(name)
    model = pin.buildModelFromUrdf(str(weldcpp.robots.urdf_path(name)))
    data = model.createData()
    tip = model.getFrameId("weld_tip")
    Q = rng.uniform(-np.pi, np.pi, (10_000, 6))
    PQ = np.array([pin_q(model, q) for q in Q])
    q, pq = Q[0], PQ[0]

    def pin_fk_batch():
        for x in PQ:
            pin.framesForwardKinematics(model, data, x)
            _ = data.oMf[tip].homogeneous  # the pose, as weldcpp returns it

    def pin_gravity_batch():
        for x in PQ:
            pin.computeGeneralizedGravity(model, data, x)

    def pin_fk_one():
        pin.framesForwardKinematics(model, data, pq)
        return data.oMf[tip].homogeneous

    rows = [
        ("fk, single call", per_call_us(lambda: robot.fk(q), 20_000), per_call_us(pin_fk_one, 20_000)),
        ("fk, batch of 10,000 (per config)", once_us(lambda: robot.fk(Q), len(Q)), once_us(pin_fk_batch, len(Q))),
        ("gravity, single call", per_call_us(lambda: robot.gravity_torques(q), 20_000),
         per_call_us(lambda: pin.computeGeneralizedGravity(model, data, pq), 20_000)),
        ("gravity, batch of 10,000 (per config)", once_us(lambda: robot.gravity_torques(Q), len(Q)),
         once_us(pin_gravity_batch, len(Q))),
    ]
    print(f"\n{name} (Pinocchio {pin.__version__}; Pinocchio has no batch call: a Python loop)")
    print(table(rows, "weldcpp", "Pinocchio"))


def main() -> None:
    rng = np.random.default_rng(0)
    for name in weldcpp.robots.names():
        bench_robot(name, rng)


if __name__ == "__main__":
    main()
