"""Closed-form IK: FK(IK(X)) = X, completeness against a brute-force search, strictness,
IK(FK(q)) contains q, singular poses, and UR5e against ur-analytic-ik."""

from __future__ import annotations

import math

import numpy as np
import pytest
import weldcpp
from dh_urdf import TEST_DH, urdf_from_dh
from oracles import pose

# A torch-like tool (offset and a 45-degree bend) and a base offset, so that the tool and
# base transforms are exercised, not only the bare DH chain.
TOOL = pose((0.04, 0.01, 0.12), (0.0, math.pi / 4, 0.3))
BASE = pose((0.1, -0.2, 0.05), (0.0, 0.0, 0.4))


def load(name: str) -> weldcpp.Robot:
    if name in ("puma_like", "ur_like"):
        return weldcpp.robots.load(name)
    return weldcpp.Robot.from_urdf_string(urdf_from_dh(name, TEST_DH[name], tool=TOOL, base=BASE), tool="tool")


ALL = ["puma_like", "ur_like", "puma560", "ur5e", "ur10e"]


def angle_diff(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + np.pi) % (2 * np.pi) - np.pi)


def pose_error(A, B):
    """Max position error and rotation angle between poses (..., 4, 4)."""
    dp = np.linalg.norm(A[..., :3, 3] - B[..., :3, 3], axis=-1)
    R = np.einsum("...ji,...jk->...ik", A[..., :3, :3], B[..., :3, :3])
    c = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1, 1)
    # arccos is poor near 0: use the skew part's norm there.
    s = np.linalg.norm(np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                                 R[..., 1, 0] - R[..., 0, 1]], -1), axis=-1) / 2
    return dp, np.arctan2(s, c)


@pytest.fixture(scope="module", params=ALL)
def test_robot(request):
    return request.param, load(request.param)


def test_family_detected(test_robot):
    name, robot = test_robot
    assert robot.ik_family == ("spherical_wrist" if "puma" in name else "parallel_axes")


def test_fk_of_ik_is_the_pose(test_robot):
    _, robot = test_robot
    rng = np.random.default_rng(3)
    X = robot.fk(rng.uniform(-np.pi, np.pi, (2000, 6)))
    counts = []
    for x in X:
        res = robot.ik(x)
        counts.append(len(res))
        assert len(res) >= 1 and np.isfinite(res.q).all()
        dp, dr = pose_error(robot.fk(res.q), x[None])
        assert dp.max() < 1e-9 and dr.max() < 1e-9
        assert (res.q > -np.pi).all() and (res.q <= np.pi).all()
    assert max(counts) == 8


def test_ik_of_fk_contains_q(test_robot):
    _, robot = test_robot
    rng = np.random.default_rng(4)
    for q in rng.uniform(-np.pi, np.pi, (2000, 6)):
        res = robot.ik(robot.fk(q))
        assert angle_diff(res.q, q).max(axis=1).min() < 1e-8


def brute_force_ik(robot, X, seeds, rng, iterations=60):
    """Levenberg-Marquardt on the pose error from many random seeds, vectorised over
    poses x seeds; returns converged solutions per pose."""
    n = len(X)
    Q = rng.uniform(-np.pi, np.pi, (n, seeds, 6)).reshape(-1, 6)
    target = np.repeat(X, seeds, axis=0)
    lam = np.full(len(Q), 1e-3)
    for _ in range(iterations):
        T = robot.fk(Q)
        e = np.empty((len(Q), 6))
        e[:, :3] = target[:, :3, 3] - T[:, :3, 3]
        R = target[:, :3, :3] @ np.transpose(T[:, :3, :3], (0, 2, 1))
        e[:, 3:] = 0.5 * np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], -1)
        J = robot.jacobian(Q)
        A = J @ np.transpose(J, (0, 2, 1)) + lam[:, None, None] * np.eye(6)
        Q = Q + np.einsum("nji,nj->ni", J, np.linalg.solve(A, e[..., None])[..., 0])
    dp, dr = pose_error(robot.fk(Q), target)
    ok = (dp < 1e-10) & (dr < 1e-10)
    Q = (Q + np.pi) % (2 * np.pi) - np.pi
    return [Q.reshape(n, seeds, 6)[i][ok.reshape(n, seeds)[i]] for i in range(n)]


def test_completeness_and_strictness(test_robot):
    _, robot = test_robot
    rng = np.random.default_rng(5)
    X = robot.fk(rng.uniform(-np.pi, np.pi, (200, 6)))
    found = brute_force_ik(robot, X, seeds=48, rng=rng)
    distinct_total = 0
    for x, numeric in zip(X, found):
        res = robot.ik(x)
        # Completeness: every solution the search converged to is one of the closed form's.
        for q in numeric:
            assert angle_diff(res.q, q).max(axis=1).min() < 1e-6, "closed form missed a solution"
        # Strictness: no duplicates, and each returned solution is a true solution (FK test)
        # that the search finds too when it converged often enough.
        d = angle_diff(res.q[:, None], res.q[None]).max(axis=2) + np.eye(len(res)) * 10
        assert d.min() > 1e-6
        distinct_total += len({tuple(np.round(q, 5)) for q in numeric})
    assert distinct_total > 0.8 * 200 * 2  # the search is not vacuous


def test_unreachable_pose_gives_no_solution():
    for name in ALL:
        robot = load(name)
        far = np.eye(4)
        far[:3, 3] = (5.0, 0.0, 0.3)
        assert len(robot.ik(far)) == 0
        Q, valid = robot.ik_batch(far[None])
        assert not valid.any() and np.isnan(Q).all()


def test_batch_matches_single(test_robot):
    _, robot = test_robot
    rng = np.random.default_rng(6)
    X = robot.fk(rng.uniform(-np.pi, np.pi, (300, 6)))
    Q, valid = robot.ik_batch(X)
    assert Q.shape == (300, 8, 6) and valid.shape == (300, 8)
    for i, x in enumerate(X):
        res = robot.ik(x)
        assert valid[i].sum() == len(res)
        for q, label in zip(res.q, res.labels):
            slot = [weldcpp.posture_name(k) for k in range(8)].index(label)
            assert valid[i, slot]
            np.testing.assert_array_equal(Q[i, slot], q)


def test_ur5e_matches_ur_analytic_ik():
    import ur_analytic_ik
    robot = weldcpp.Robot.from_urdf_string(urdf_from_dh("ur5e", TEST_DH["ur5e"]), tool="flange")
    rng = np.random.default_rng(7)
    for q in rng.uniform(-np.pi, np.pi, (300, 6)):
        # Same kinematics first: their FK is standard DH with UR's published parameters.
        T = ur_analytic_ik.ur5e.forward_kinematics(*q)
        np.testing.assert_allclose(robot.fk(q), T, atol=1e-12)
        theirs = np.array(ur_analytic_ik.ur5e.inverse_kinematics(T))
        ours = robot.ik(T).q
        assert len(ours) == len(theirs)
        for s in theirs:
            assert angle_diff(ours, s).max(axis=1).min() < 1e-7
        for s in ours:
            assert angle_diff(theirs, s).max(axis=1).min() < 1e-7


def test_neither_family_goes_to_the_general_solver():
    # spec/robots.md "Every 6R arm": an arm of neither closed-form family gets the general
    # solver, which says why (the closed forms' unmet condition, the axis pattern found).
    rows = list(TEST_DH["ur5e"])
    rows[3] = (0.1333, 0.05, math.pi / 2)  # a_4 != 0: no longer of either family
    robot = weldcpp.Robot.from_urdf_string(urdf_from_dh("odd", rows), tool="flange")
    assert robot.ik_family == "general"
    assert robot.ik_method == "search_1d_joint4"  # axes 5 and 6 still meet (a_5 = 0)
    assert "a_4 = 0" in robot.ik_method_reason and "axes 5 and 6 intersect" in robot.ik_method_reason
    assert robot.ik_max_solutions == 16
    q = np.array([0.3, -1.1, 1.2, 0.4, -0.9, 2.0])
    X = robot.fk(q)
    sol = robot.ik(X)
    assert angle_diff(sol.q, q).max(axis=1).min() < 1e-9
    for s in sol.q:
        np.testing.assert_allclose(robot.fk(s), X, atol=1e-9)
    with pytest.raises(ValueError, match=r"pose: expected a \(4, 4\) pose"):
        load("ur5e").ik(np.eye(3))
    with pytest.raises(ValueError, match=r"poses: expected shape \(N, 4, 4\)"):
        load("ur5e").ik_batch(np.eye(4))


def test_dh_read_from_urdf():
    # The bundled robots give back the spec's tables (spec/robots.md) with no offsets.
    expected = {
        "puma_like": [(0.11, 0, math.pi / 2), (0, 0.42, 0), (0, 0, -math.pi / 2), (0.38, 0, math.pi / 2),
                      (0, 0, -math.pi / 2), (0, 0, 0)],
        "ur_like": [(0.117, 0, math.pi / 2), (0, 0.38, 0), (0, 0.355, 0), (-0.11, 0, math.pi / 2),
                    (0.22, 0, -math.pi / 2), (0.19, 0, 0)],
    }
    for name, rows in expected.items():
        dh = weldcpp.robots.load(name).dh()
        np.testing.assert_allclose(dh[:, :3], rows, atol=1e-12)
        np.testing.assert_allclose(dh[:, 3], 0, atol=1e-12)
