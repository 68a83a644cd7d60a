"""The oracles of the general IK (issue 25) checked where the answer is known today: the
test chains' URDFs against their DH tables and Pinocchio, the brute force and ik-geo against
the closed forms of the paper's arms, and Robot.ik_numeric (KDL LMA) likewise."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
import weldcpp
from dh_chains import CLOSED_FORM, GENERAL, ROWS, chain, random_rows
from ik_geo_peer import SOLVERS, IkGeo, covers
from ik_oracle import angle_diff, brute_force, fk_error, jacobian, merge, pose_and_jacobian, sigma_min, wrap

ALL = CLOSED_FORM + GENERAL


def pin_model(urdf: str):
    model = pin.buildModelFromXML(urdf)
    return model, model.createData(), model.getFrameId("weld_tip")


def pin_q(model, q) -> np.ndarray:
    """Pinocchio's configuration of joint angles q: (cos, sin) for a continuous joint."""
    parts = []
    for j, qi in zip(model.joints[1:], q):
        parts.append([math.cos(qi), math.sin(qi)] if j.nq == 2 else [qi])
    return np.concatenate(parts)


@pytest.mark.parametrize("name", ALL)
def test_urdf_fk_equals_dh_fk_and_pinocchio(name):
    c = chain(name)
    model, data, frame = pin_model(c.urdf())
    assert model.nv == 6 and model.nq == 12  # six continuous joints
    Q = np.random.default_rng(11).uniform(-2 * np.pi, 2 * np.pi, (200, 6))
    T, J = pose_and_jacobian(c, Q)
    np.testing.assert_allclose(T, c.fk(Q), atol=1e-14)  # the oracle's FK = the 4x4 products
    for q, Tq, Jq in zip(Q, T, J):
        x = pin_q(model, q)
        pin.framesForwardKinematics(model, data, x)
        np.testing.assert_allclose(data.oMf[frame].homogeneous, Tq, atol=1e-13)
        Jp = pin.computeFrameJacobian(model, data, x, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(Jp, Jq, atol=1e-13)


def test_urdf_limits_make_revolute_joints():
    limits = np.array([[-3.0, 3.0], [-2.0, 2.5], [-1.0, 4.0], [-3.1, 3.1], [-2.0, 2.0], [-4.0, 4.0]])
    c = chain("crx10ial", limits=limits)
    model, data, frame = pin_model(c.urdf())
    np.testing.assert_allclose(model.lowerPositionLimit, limits[:, 0])
    np.testing.assert_allclose(model.upperPositionLimit, limits[:, 1])
    q = np.array([0.3, -1.0, 2.0, 0.5, -0.7, 1.9])
    pin.framesForwardKinematics(model, data, q)
    np.testing.assert_allclose(data.oMf[frame].homogeneous, c.fk(q), atol=1e-13)


def test_weldcpp_reads_the_test_urdfs():
    # The URDFs load in weldcpp, whose FK of weld_tip agrees with the DH table; the paper's
    # chains are the bundled robots (so the oracles apply to them).
    Q = np.random.default_rng(12).uniform(-np.pi, np.pi, (100, 6))
    for name in ALL:
        c = chain(name)
        robot = weldcpp.Robot.from_urdf_string(c.urdf(), tool="weld_tip")
        np.testing.assert_allclose(robot.fk(Q), c.fk(Q), atol=1e-13)
    for name in CLOSED_FORM:
        np.testing.assert_allclose(weldcpp.robots.load(name).fk(Q), chain(name).fk(Q), atol=1e-13)


def axis_lines(name):
    """Joint axes at q = 0 as (point, unit direction)."""
    F = chain(name).frames(np.zeros(6))[0]
    return [(F[i, :3, 3], F[i, :3, 2]) for i in range(6)]


def line_distance(l1, l2):
    (p1, u1), (p2, u2) = l1, l2
    n = np.cross(u1, u2)
    if np.linalg.norm(n) < 1e-12:
        return np.linalg.norm(np.cross(p2 - p1, u1))
    return abs((p2 - p1) @ n) / np.linalg.norm(n)


def test_axis_patterns():
    # The arms are what they are said to be (dh_chains, ../shared/reference/cobots.md):
    # which consecutive axes intersect (distance 0) or are parallel.
    def pattern(name):
        lines = axis_lines(name)
        inter = [line_distance(lines[i], lines[i + 1]) < 1e-12 for i in range(5)]
        par = [abs(abs(lines[i][1] @ lines[i + 1][1]) - 1) < 1e-12 for i in range(5)]
        return inter, par

    assert pattern("wrist_offset") == ([True, False, True, True, True], [False, True, False, False, False])
    assert pattern("crx10ial") == ([True, False, True, True, True], [False, True, False, False, False])
    assert pattern("gofa") == ([True, False, False, True, False], [False, True, False, False, False])
    assert pattern("random6r") == ([False] * 5, [False] * 5)
    lines = axis_lines("random6r")
    for i in range(5):
        assert line_distance(lines[i], lines[i + 1]) > 0.05
        sin = np.linalg.norm(np.cross(lines[i][1], lines[i + 1][1]))
        assert min(sin, abs(lines[i][1] @ lines[i + 1][1])) > math.sin(math.radians(20))
    # The wrist offset is the spec's: axes 5 and 6 meet 0.10 m from where 4 and 5 meet.
    assert ROWS["wrist_offset"][4][0] == 0.10
    np.testing.assert_array_equal(random_rows(25), ROWS["random6r"])  # seeded: the same arm every run


def test_oracle_helpers():
    assert wrap(np.pi) == np.pi and wrap(-np.pi) == np.pi and abs(wrap(3 * np.pi) - np.pi) < 1e-15
    q = np.array([[0.1, 0, 0, 0, 0, np.pi], [0.1, 0, 0, 0, 0, -np.pi + 1e-8], [0.2, 0, 0, 0, 0, 0]])
    reps, counts = merge(q)
    assert len(reps) == 2 and sorted(counts) == [1, 2]
    assert angle_diff(np.pi - 1e-9, -np.pi + 1e-9) < 1e-8
    c = chain("random6r")
    q0 = np.random.default_rng(1).uniform(-3, 3, 6)
    h, J = 1e-6, np.zeros((6, 6))
    for j in range(6):  # the Jacobian is the derivative of the pose (central differences)
        dq = np.zeros(6)
        dq[j] = h
        Tp, Tm = c.fk(q0 + dq), c.fk(q0 - dq)
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ c.fk(q0)[:3, :3].T
        J[3:, j] = W[2, 1], W[0, 2], W[1, 0]
    np.testing.assert_allclose(jacobian(c, q0)[0], J, atol=1e-8)
    assert sigma_min(c, q0)[0] > 0


@pytest.mark.parametrize("name", CLOSED_FORM)
def test_brute_force_finds_exactly_the_closed_form_solutions(name):
    # On generic poses of the paper's arms the multi-start search converges to the closed
    # form's solutions (8 for the PUMA-like; up to 8 for the UR-like), all of them, and to
    # nothing else: it is complete and strict where the answer is known.
    c, robot = chain(name), weldcpp.robots.load(name)
    rng = np.random.default_rng(13)
    X = c.fk(rng.uniform(-np.pi, np.pi, (30, 6)))
    counts = []
    for x, found in zip(X, brute_force(c, X, rng=rng)):
        closed = robot.ik(x).q
        assert covers(found.q, closed).all(), "the brute force missed a closed-form solution"
        assert covers(closed, found.q).all(), "the brute force found a solution the closed form has not"
        dp, dr = fk_error(c, found.q, x[None])
        assert dp.max() < 1e-10 and dr.max() < 1e-10
        assert found.hits.min() >= 20  # no solution hangs on a handful of seeds here
        counts.append(len(found))
    if name == "puma_like":
        assert set(counts) == {8}
    else:
        assert max(counts) == 8


@pytest.mark.parametrize("name", CLOSED_FORM)
def test_ik_geo_closed_forms_equal_the_closed_form(name):
    c, robot = chain(name), weldcpp.robots.load(name)
    X = c.fk(np.random.default_rng(14).uniform(-np.pi, np.pi, (200, 6)))
    for solver in SOLVERS[name]:
        peer = IkGeo(c, solver)
        for x in X:
            ans = peer.solve(x)
            closed = robot.ik(x).q
            assert not ans.panic
            exact = ans.raw[~ans.least_squares]
            assert (ans.raw_error[~ans.least_squares] < 1e-12).all()
            assert covers(exact, closed).all() and covers(closed, exact).all(), solver


@pytest.mark.parametrize("name", ALL)
def test_ik_geo_poe_is_the_dh_chain(name):
    c = chain(name)
    Q = np.random.default_rng(15).uniform(-np.pi, np.pi, (50, 6))
    for solver in SOLVERS[name]:
        peer = IkGeo(c, solver)
        for q in Q:
            np.testing.assert_allclose(peer.fk(q), c.fk(q), atol=1e-13)


def test_ik_numeric_finds_every_closed_form_solution():
    robot = weldcpp.robots.load("puma_like")
    rng = np.random.default_rng(16)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        x = robot.fk(q)
        closed = robot.ik(x).q
        numeric = robot.ik_numeric(x, rng.uniform(-np.pi, np.pi, (256, 6)))
        assert numeric.shape[1] == 6 and (numeric > -np.pi).all() and (numeric <= np.pi).all()
        assert covers(numeric, closed).all() and covers(closed, numeric).all()
        dp, dr = fk_error(chain("puma_like"), numeric, x[None])
        assert dp.max() <= 1e-9 and dr.max() <= 1e-9


def test_ik_numeric_arguments():
    robot = weldcpp.robots.load("ur_like")
    x = robot.fk(np.full(6, 0.4))
    seeds = np.asfortranarray(np.random.default_rng(17).uniform(-np.pi, np.pi, (6, 64)).T)[:, :]
    assert not seeds.flags.c_contiguous
    found = robot.ik_numeric(x, seeds[::2])  # a strided (non-contiguous) array
    np.testing.assert_array_equal(found, robot.ik_numeric(x, np.ascontiguousarray(seeds[::2])))
    assert len(found) >= 1
    assert robot.ik_numeric(x, np.zeros((0, 6))).shape == (0, 6)
    far = np.eye(4)
    far[:3, 3] = (5, 0, 0)
    assert robot.ik_numeric(far, seeds).shape == (0, 6)
    with pytest.raises(ValueError, match=r"seeds: expected shape \(S, 6\)"):
        robot.ik_numeric(x, np.zeros(6))
    with pytest.raises(ValueError, match="seeds: expected finite"):
        robot.ik_numeric(x, np.full((2, 6), np.nan))
    with pytest.raises(ValueError, match=r"pose: expected a \(4, 4\) pose"):
        robot.ik_numeric(np.eye(3), seeds)
    with pytest.raises(ValueError, match="max_iterations"):
        robot.ik_numeric(x, seeds, max_iterations=0)
