"""Singularity distances (spec/robots.md) against the Jacobian's smallest singular value,
and IK at and near each singular family."""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracles import frames
from scipy.optimize import brentq
from test_ik import ALL, load, pose_error


def sigma_min(robot, q):
    return np.linalg.svd(robot.jacobian(q), compute_uv=False)[-1]


def shoulder_rho(name, robot, q):
    """Oracle for the shoulder family: the wrist point's (origin of DH frame 5) offset
    from the plane of axis 1 and x_1, from the spec's DH product (bundled robots)."""
    F = frames(name, q)
    return F[1][:3, 0] @ F[5][:3, 3]


BUNDLED = ["puma_like", "ur_like"]


def on_family(name, family, rng):
    """A configuration exactly on a singular family of a bundled robot."""
    q = rng.uniform(-2.5, 2.5, 6)
    q[4] = rng.choice([-1, 1]) * rng.uniform(0.5, 2.5)  # keep off the wrist family
    if family == "wrist":
        q[4] = rng.choice([0.0, math.pi])
    elif family == "elbow":
        # PUMA-like: a3 = 0, d4 on the forearm: the elbow angle theta3 - pi/2 (phi = +pi/2 with
        # alpha3 = -pi/2); UR-like: theta3 itself.
        q[2] = (math.pi / 2 if name == "puma_like" else 0.0) + rng.choice([0.0, math.pi])
        q[2] = (q[2] + math.pi) % (2 * math.pi) - math.pi
    else:  # shoulder: solve rho(q2) = 0 for joint 2 with the other joints fixed
        robot = load(name)
        grid = np.linspace(-math.pi, math.pi, 721)
        vals = [shoulder_rho(name, robot, np.r_[q[:1], g, q[2:]]) for g in grid]
        k = next(i for i in range(720) if vals[i] * vals[i + 1] < 0)
        q[1] = brentq(lambda g: shoulder_rho(name, robot, np.r_[q[:1], g, q[2:]]), grid[k], grid[k + 1], xtol=1e-15)
    return q


@pytest.mark.parametrize("name", BUNDLED)
@pytest.mark.parametrize("family", ["shoulder", "elbow", "wrist"])
def test_distance_zero_on_family_where_jacobian_loses_rank(name, family):
    robot = load(name)
    rng = np.random.default_rng(8)
    for _ in range(20):
        q = on_family(name, family, rng)
        d = robot.singularity(q)
        assert d[family] < 1e-7
        assert sigma_min(robot, q) < 1e-7
        assert robot.is_singular(q)


@pytest.mark.parametrize("name", ALL)
def test_jacobian_well_conditioned_away_from_every_family(name):
    robot = load(name)
    rng = np.random.default_rng(9)
    Q = rng.uniform(-np.pi, np.pi, (3000, 6))
    d = robot.singularity(Q)
    far = (d["shoulder"] > 10) & (d["elbow"] > 10) & (d["wrist"] > 10)
    assert far.sum() > 300
    s = np.array([sigma_min(robot, q) for q in Q])
    assert s[far].min() > 1e-3
    # And conversely: wherever the Jacobian nearly loses rank, the 6-degree margin catches it.
    near = s < 1e-4
    mins = np.minimum(np.minimum(d["shoulder"], d["elbow"]), d["wrist"])
    assert near.any() and (mins[near] < 6.0).all()
    np.testing.assert_array_equal(robot.is_singular(Q), mins < 6.0)
    np.testing.assert_array_equal(robot.is_singular(Q, margin_deg=2.0), mins < 2.0)


def test_wrist_distance_is_the_joint_angle():
    robot = load("puma_like")
    q = np.array([0.3, -0.5, 0.9, 1.0, math.radians(4.0), 0.2])
    assert robot.singularity(q)["wrist"] == pytest.approx(4.0, abs=1e-9)
    q[4] = math.pi - math.radians(7.5)
    assert robot.singularity(q)["wrist"] == pytest.approx(7.5, abs=1e-9)
    assert robot.is_singular(q, margin_deg=8.0) and not robot.is_singular(q, margin_deg=7.0)


def test_shoulder_distance_is_the_angle_from_axis_1():
    # PUMA-like (a1 = d2 = d3 = 0): the angle between axis 1 and the shoulder-to-wrist line.
    robot = load("puma_like")
    rng = np.random.default_rng(10)
    for q in rng.uniform(-np.pi, np.pi, (200, 6)):
        F = frames("puma_like", q)
        v = F[4][:3, 3] - np.array([0, 0, 0.11])
        expected = math.degrees(math.atan2(math.hypot(v[0], v[1]), abs(v[2])))
        assert robot.singularity(q)["shoulder"] == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("name", BUNDLED)
@pytest.mark.parametrize("family", ["shoulder", "elbow", "wrist"])
@pytest.mark.parametrize("delta", [0.0, 1e-9, 1e-6])
def test_ik_at_and_near_singular_poses(name, family, delta):
    robot = load(name)
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = on_family(name, family, rng)
        q = q + delta * rng.standard_normal(6)
        X = robot.fk(q)
        res = robot.ik(X)
        assert len(res) >= 1 and np.isfinite(res.q).all()
        dp, dr = pose_error(robot.fk(res.q), X[None])
        assert dp.max() < 1e-9 and dr.max() < 1e-8
        if delta == 0.0:
            assert res.singular.any()
