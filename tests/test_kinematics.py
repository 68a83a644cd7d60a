"""FK, link poses and Jacobian of the bundled robots against independent oracles."""

import numpy as np
import pytest
import weldcpp
from oracles import BASES, frames, weld_tip


def test_fk_matches_dh_product(robot, robot_name, rng):
    Q = rng.uniform(-np.pi, np.pi, (1000, 6))
    T = robot.fk(Q)
    assert T.shape == (1000, 4, 4)
    expected = np.array([weld_tip(robot_name, q) for q in Q])
    assert np.abs(T - expected).max() < 1e-12
    # Single calls agree with the batch.
    assert np.array_equal(robot.fk(Q[17]), T[17])


def test_wrist_position_matches_dh_product(robot, robot_name, rng):
    Q = rng.uniform(-np.pi, np.pi, (1000, 6))
    poses = robot.link_poses(Q)
    for k in (4, 6):  # DH frame 4 = link5's frame origin; DH frame 6 = the flange
        link = "link5" if k == 4 else "flange"
        expected = np.array([frames(robot_name, q)[k][:3, 3] for q in Q])
        assert np.abs(poses[link][:, :3, 3] - expected).max() < 1e-12


def test_base_pose_places_the_robot(robot, rng):
    q = rng.uniform(-np.pi, np.pi, 6)
    for base in BASES.values():
        np.testing.assert_allclose(robot.fk(q, base_pose=base), base @ robot.fk(q), atol=1e-14)
        world = robot.link_poses(q, base_pose=base)
        local = robot.link_poses(q)
        for name in robot.link_names:
            np.testing.assert_allclose(world[name], base @ local[name], atol=1e-14)


def test_link_poses_names_and_tool(robot):
    q = np.array([0.1, -0.4, 0.7, 1.2, -0.3, 0.5])
    poses = robot.link_poses(q)
    assert list(poses) == robot.link_names
    for name in ("base_link", "link1", "link6", "flange", "torch", "nozzle", "camera", "contact_tip", "weld_tip"):
        assert name in poses
    np.testing.assert_allclose(poses["weld_tip"], robot.fk(q), atol=1e-15)
    np.testing.assert_allclose(poses["base_link"], np.eye(4), atol=0)


def test_jacobian_matches_finite_differences(robot, rng):
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        J = robot.jacobian(q)
        T = robot.fk(q)
        h = 1e-6
        for j in range(6):
            e = np.zeros(6)
            e[j] = h
            Tp, Tm = robot.fk(q + e), robot.fk(q - e)
            v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
            W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T
            w = np.array([W[2, 1], W[0, 2], W[1, 0]])
            np.testing.assert_allclose(J[:3, j], v, atol=1e-8)
            np.testing.assert_allclose(J[3:, j], w, atol=1e-8)
    Q = rng.uniform(-np.pi, np.pi, (5, 6))
    assert robot.jacobian(Q).shape == (5, 6, 6)
    np.testing.assert_array_equal(robot.jacobian(Q)[3], robot.jacobian(Q[3]))


def test_limits_and_l_arm(robot, robot_name):
    rpm = 2 * np.pi / 60
    np.testing.assert_allclose(robot.speed_limits, [5 * rpm] * 3 + [10 * rpm] * 3, rtol=1e-15)
    np.testing.assert_array_equal(robot.torque_limits, [65, 65, 65, 20, 20, 20])
    assert robot.l_arm == {"puma_like": 0.793, "ur_like": 0.735}[robot_name]


def test_unknown_bundled_robot():
    with pytest.raises(ValueError, match="unknown robot 'kuka'; bundled robots: puma_like, wrist_offset, ur_like, "):
        weldcpp.robots.load("kuka")


def test_batches_split_over_threads_equal_single_calls(robot, rng):
    # Batches of more than 2,048 rows run on several threads, each with its own copy of the
    # KDL chain (KDL::Joint caches its last pose in mutable members: a shared chain races).
    Q = rng.uniform(-np.pi, np.pi, (20_000, 6))
    T, tau, J = robot.fk(Q), robot.gravity_torques(Q), robot.jacobian(Q)
    for i in range(0, len(Q), 13):
        np.testing.assert_array_equal(T[i], robot.fk(Q[i]))
        np.testing.assert_array_equal(tau[i], robot.gravity_torques(Q[i]))
        np.testing.assert_array_equal(J[i], robot.jacobian(Q[i]))
