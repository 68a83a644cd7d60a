"""The feasibility engine (weldcpp._core.evaluate_path) on constructed paths, against
independent oracles: reach and singularity limits from the spec's geometry, joint speed
from the path's kinematics, torques from robot.gravity_torques, the wrist angle from DH
frames, and the v_max scaling law (spec/welding.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import weldcpp
from oracles import flange_to_weld_tip, frames, pose

RULES = weldcpp._core.RULES


def evaluate(robot, poses, times, base=None, **kw):
    return weldcpp._core.evaluate_path(robot, poses, times, np.eye(4) if base is None else base, None, **kw)


def line_poses(p0, direction, R, n, step):
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = R
    T[:, :3, 3] = p0 + np.outer(np.arange(n) * step, direction)
    return T


def test_straight_seam_ends_at_the_elbow_margin_or_reach():
    """PUMA-like (a1 = d2 = d3 = 0): the wrist centre's distance r from the shoulder fixes
    the elbow angle, r^2 = a2^2 + d4^2 + 2 a2 d4 cos(beta); the arm is within 6 degrees of
    stretched when r > r6 and out of reach when r > a2 + d4."""
    robot = weldcpp.robots.load("puma_like")
    a2, d4, shoulder = 0.42, 0.38, np.array([0, 0, 0.11])
    r6 = math.sqrt(a2**2 + d4**2 + 2 * a2 * d4 * math.cos(math.radians(6)))
    R = pose((0, 0, 0), (math.pi, 0.3, 0.2))[:3, :3]  # wire roughly down
    tip_to_flange = np.linalg.inv(flange_to_weld_tip("puma_like"))  # flange = wrist centre (d6 = 0)
    # The wrist centre rises from beside the shoulder: the arm stretches upwards, where the
    # holding torques stay far from their limits.
    wc0 = np.array([0.3, 0.1, 0.3])
    step, n = 0.002, 320
    p0 = wc0 - R @ tip_to_flange[:3, 3]
    poses = line_poses(p0, np.array([0, 0, 1.0]), R, n, step)
    times = np.arange(n) * step / 0.003  # slow (3 mm/s): joint speeds stay under the limits
    wc = (poses @ tip_to_flange)[:, :3, 3]
    r = np.linalg.norm(wc - shoulder, axis=1)
    assert r[0] < r6 < a2 + d4 < r[-1]
    expected_end = int(np.flatnonzero(r < r6)[-1])
    tracks = evaluate(robot, poses, times)
    assert len(tracks) == 8
    ends = [t["interval"][1] for t in tracks if t["interval"] and t["interval"][0] == 0]
    assert ends and max(ends) == expected_end
    for t in tracks:
        if t["interval"] and t["interval"][0] == 0 and t["interval"][1] == expected_end:
            after = t["rules"][expected_end + 1]
            assert after & RULES["singularity"] and t["family"][expected_end + 1] == 1  # elbow
            assert (t["rules"][r > a2 + d4] & RULES["reach"]).all()


def test_joint_1_rotation_speed_is_v_over_r():
    robot = weldcpp.robots.load("ur_like")
    q0 = np.array([0.2, -1.0, 1.4, -0.9, 1.2, 0.3])
    X0 = robot.fk(q0)
    r = math.hypot(X0[0, 3], X0[1, 3])  # the tool point's distance from axis 1
    v, n = 0.015, 200
    phi = v * np.arange(n) * 0.13 / r
    times = np.arange(n) * 0.13
    poses = np.array([pose((0, 0, 0), (0, 0, a)) @ X0 for a in phi])
    tracks = evaluate(robot, poses, times)
    start = [t for t in tracks if np.abs(t["q"][0] - q0).max() < 1e-9]
    assert len(start) == 1
    t = start[0]
    np.testing.assert_allclose(t["qd"][:, 0], v / r, rtol=1e-9)
    np.testing.assert_allclose(t["qd"][:, 1:], 0, atol=1e-9)
    np.testing.assert_allclose(t["q"][:, 0], q0[0] + phi, atol=1e-9)


def test_torques_equal_gravity_torques_at_tracked_q():
    robot = weldcpp.robots.load("ur_like")
    base = pose((0, 0, 0.8), (0, math.pi / 2, 0))  # a wall mount
    q = np.linspace([0.1, -1.2, 1.3, -0.5, 1.0, 0.2], [0.6, -0.8, 1.0, -0.2, 1.3, 0.5], 120)
    poses = robot.fk(q, base_pose=base)
    tracks = evaluate(robot, poses, np.arange(120) * 0.5, base)
    for t in tracks:
        ok = np.isfinite(t["q"]).all(axis=1)
        np.testing.assert_allclose(t["tau"][ok], robot.gravity_torques(t["q"][ok], base_pose=base), atol=1e-12)
        over = (np.abs(t["tau"][ok]) >= robot.torque_limits).any(axis=1)
        np.testing.assert_array_equal((t["rules"][ok] & RULES["torque"]) != 0, over)


def wrist_angle_deg(robot_name, q):
    """Angle between axes 4 and 6 (z of DH frames 3 and 5), to 0 or 180 degrees."""
    F = frames(robot_name, q)
    c = abs(float(F[3][:3, 2] @ F[5][:3, 2]))
    return math.degrees(math.acos(min(1.0, c)))


@pytest.mark.parametrize("name", ["puma_like", "ur_like"])
def test_seam_crossing_the_wrist_singularity(name):
    robot = weldcpp.robots.load(name)
    n = 201
    q = np.tile([0.3, -0.9, 1.2, 0.4, 0.0, 0.2], (n, 1))
    q[:, 4] = np.linspace(math.radians(25), math.radians(-25.1), n)  # avoid landing on 6.000 exactly
    poses = robot.fk(q)
    times = np.arange(n) * 0.2
    tracks = evaluate(robot, poses, times)
    t = next(t for t in tracks if np.abs(t["q"][0] - q[0]).max() < 1e-9)
    angle = np.array([wrist_angle_deg(name, qi) for qi in t["q"]])
    singular = (t["rules"] & RULES["singularity"]) != 0
    np.testing.assert_array_equal(singular, angle < 6.0)
    assert singular.any() and not singular.all()
    assert (t["family"][singular] == 2).all()


def test_v_max_scaling_gives_80_percent():
    robot = weldcpp.robots.load("ur_like")
    q = np.linspace([0.1, -1.2, 1.3, -0.5, 1.0, 0.2], [0.9, -0.7, 0.9, 0.1, 1.5, 1.1], 150)
    poses = robot.fk(q)
    times = np.arange(150) * 0.05
    t = evaluate(robot, poses, times)[0]
    ratio = np.max(np.abs(t["qd"]) / robot.speed_limits)
    factor = 0.8 / ratio  # v_max / v (spec/welding.md criterion 3)
    t2 = evaluate(robot, poses, times / factor)[0]
    assert np.max(np.abs(t2["qd"]) / robot.speed_limits) == pytest.approx(0.8, abs=1e-6)
    # The engine flags speed exactly where a ratio reaches 1.
    over = (np.abs(t["qd"]) / robot.speed_limits >= 1).any(axis=1)
    np.testing.assert_array_equal((t["rules"] & RULES["speed"]) != 0, over)


def small_circle(camera: str, n: int = 64):
    """A 0.01 m circle traversed at 15 mm/s: keeping the camera in line turns the torch about
    the wire at v / r = 1.5 rad/s, over joint 6's 10 rpm (1.047 rad/s)."""
    radius, v = 0.01, 0.015
    centre = np.array([0.45, 0.1, 0.05])
    wire = np.array([0.3, 0.0, -1.0])
    wire /= np.linalg.norm(wire)
    ang = np.linspace(0, 2 * math.pi, n)
    pts = centre + radius * np.stack([np.cos(ang), np.sin(ang), np.zeros(n)], 1)
    tangent = np.stack([-np.sin(ang), np.cos(ang), np.zeros(n)], 1)
    T = np.tile(np.eye(4), (n, 1, 1))
    for i in range(n):
        x = tangent[i] - (tangent[i] @ wire) * wire
        x /= np.linalg.norm(x)
        if camera == "behind":
            x = -x
        T[i, :3, :3] = np.stack([x, np.cross(wire, x), wire], 1)
        T[i, :3, 3] = pts[i]
    times = np.arange(n) * (2 * math.pi * radius / (n - 1)) / v
    return T, times


def test_free_spin_succeeds_where_both_camera_options_fail():
    robot = weldcpp.robots.load("ur_like")
    for camera in ("front", "behind"):
        poses, times = small_circle(camera)
        tracks = evaluate(robot, poses, times)
        assert tracks and not any(t["feasible_fraction"] == 1.0 for t in tracks)
        assert any((t["rules"] & RULES["speed"]).any() for t in tracks)
    poses, times = small_circle("front")
    free = evaluate(robot, poses, times, free_spin=True, spin_step_deg=10.0)
    good = [t for t in free if t["feasible_fraction"] == 1.0]
    assert good
    for t in good:
        assert t["spin"] is not None and np.isfinite(t["spin"]).all()
        # Continuous joint path: no joint moves more than its speed limit allows per step.
        dq = np.abs(np.diff(t["q"], axis=0))
        assert (dq / np.diff(times)[:, None] < robot.speed_limits).all()
        # The chosen poses are the given ones turned about the wire by `spin`.
        T = robot.fk(t["q"])
        for i in (0, len(times) // 2, len(times) - 1):
            turned = poses[i] @ pose((0, 0, 0), (0, 0, t["spin"][i]))
            np.testing.assert_allclose(T[i], turned, atol=1e-9)


def test_deterministic():
    robot = weldcpp.robots.load("puma_like")
    poses, times = small_circle("front")
    a = evaluate(robot, poses, times, free_spin=True)
    b = evaluate(robot, poses, times, free_spin=True)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        for k in ("q", "qd", "tau", "rules", "spin"):
            np.testing.assert_array_equal(x[k], y[k])


def test_bad_input():
    robot = weldcpp.robots.load("ur_like")
    poses, times = small_circle("front", 10)
    with pytest.raises(ValueError, match="times: expected 10 values"):
        evaluate(robot, poses, times[:5])
    with pytest.raises(ValueError, match="strictly increasing"):
        evaluate(robot, poses, np.zeros(10))
    with pytest.raises(ValueError, match=r"poses: expected shape \(N, 4, 4\)"):
        evaluate(robot, poses[:, :3], times)
