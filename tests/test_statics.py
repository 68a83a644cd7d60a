"""Static holding torques against two independent oracles: virtual work on the spec's
point masses (tests/oracles.py) and Pinocchio's generalized gravity on the same URDF."""

import numpy as np
import pinocchio as pin
import pytest
import weldcpp
from oracles import BASES, holding_torques_virtual_work


@pytest.mark.parametrize("base_name", list(BASES))
def test_gravity_matches_virtual_work(robot, robot_name, base_name, rng):
    base = BASES[base_name]
    Q = rng.uniform(-np.pi, np.pi, (20, 6))
    tau = robot.gravity_torques(Q, base_pose=base)
    for q, t in zip(Q, tau):
        np.testing.assert_allclose(t, holding_torques_virtual_work(robot_name, q, base), atol=1e-6)


def pinocchio_q(model, q):
    """Continuous joints are (cos, sin) pairs in Pinocchio."""
    x = pin.neutral(model)
    for j, qi in enumerate(q, start=1):
        i = model.joints[j].idx_q
        x[i : i + 2] = np.cos(qi), np.sin(qi)
    return x


def pinocchio_model(robot_name: str, base: np.ndarray):
    """Pinocchio's model of a bundled URDF, with gravity as seen from a base at ``base``."""
    model = pin.buildModelFromUrdf(str(weldcpp.robots.urdf_path(robot_name)))
    model.gravity.linear = base[:3, :3].T @ np.array([0, 0, -9.81])
    return model, model.createData()


@pytest.mark.parametrize("base_name", list(BASES))
def test_gravity_matches_pinocchio(robot, robot_name, base_name, rng):
    base = BASES[base_name]
    model, data = pinocchio_model(robot_name, base)
    for q in rng.uniform(-np.pi, np.pi, (50, 6)):
        expected = pin.computeGeneralizedGravity(model, data, pinocchio_q(model, q))
        np.testing.assert_allclose(robot.gravity_torques(q, base_pose=base), expected, atol=1e-6)


def test_batch_equals_single(robot, rng):
    Q = rng.uniform(-np.pi, np.pi, (30, 6))
    base = BASES["wall"]
    batch = robot.gravity_torques(Q, base_pose=base)
    assert batch.shape == (30, 6)
    for q, t in zip(Q, batch):
        np.testing.assert_array_equal(robot.gravity_torques(q, base_pose=base), t)
