"""A general arm (spec/robots.md "Every 6R arm") in the feasibility engine: the paper's third
morphology, urdf/wrist_offset.urdf, tracked along a seam by the same evaluate_path as the
closed-form arms, with its singularity family against an independent Jacobian."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import weldcpp
from weldcpp import _core

ROOT = Path(__file__).resolve().parents[1]
URDF = ROOT / "urdf" / "wrist_offset.urdf"


def robot():
    r = weldcpp.Robot.from_urdf(URDF)
    r.l_arm = 0.793  # spec/robots.md: the PUMA-like's
    return r


def angle_diff(a, b):
    return np.abs(np.remainder(np.asarray(a) - np.asarray(b) + np.pi, 2 * np.pi) - np.pi)


def line_path(r, q0, direction, length=0.12, step=0.002, speed=0.015):
    """Tool poses along a straight line from FK(q0), the orientation kept."""
    X0 = r.fk(q0)
    n = round(length / step) + 1
    poses = np.repeat(X0[None], n, axis=0)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    poses[:, :3, 3] += np.outer(np.arange(n) * step, d)
    return poses, np.arange(n) * step / speed


def test_ik_method_and_labels():
    r = robot()
    assert r.ik_family == "general" and r.ik_method == "search_1d_joint4"
    q = np.array([0.4, -0.7, 1.1, 0.6, -1.0, 0.3])
    sol = r.ik(r.fk(q))
    assert sol.labels == [f"P{k}" for k in range(len(sol))]
    # Canonical order: the joint vectors sorted lexicographically.
    assert [tuple(x) for x in sol.q] == sorted(tuple(x) for x in sol.q)
    Q, valid = r.ik_batch(r.fk(q)[None])
    assert Q.shape == (1, 16, 6) and valid.sum() == len(sol)
    np.testing.assert_array_equal(Q[0, : len(sol)], sol.q)


def test_fixed_spin_tracks_start_at_each_solution_and_follow_the_path():
    r = robot()
    q0 = np.array([0.3, -0.9, 1.2, 0.5, -1.1, 0.2])
    poses, times = line_path(r, q0, (0.0, 1.0, 0.3))
    tracks = _core.evaluate_path(r, poses, times, np.eye(4))
    start = r.ik(poses[0])
    assert sorted(t["label"] for t in tracks) == sorted(start.labels)
    reach = _core.RULES["reach"]
    for t in tracks:
        k = start.labels.index(t["label"])
        np.testing.assert_allclose(angle_diff(t["q"][0], start.q[k]), 0, atol=1e-12)
        ok = (t["rules"] & reach) == 0
        assert ok[0]
        for i in np.flatnonzero(ok):
            np.testing.assert_allclose(r.fk(t["q"][i]), poses[i], atol=1e-9)
            if i > 0 and ok[i - 1]:
                # Followed by continuity: the unwrapped angles move by less than the jump
                # tolerance (10 degrees) between samples.
                assert np.abs(t["q"][i] - t["q"][i - 1]).max() < math.radians(10)
    # The generating posture is followed the whole way (the path is far from singular).
    mine = [t for t in tracks if angle_diff(t["q"][0], q0).max() < 1e-9]
    assert len(mine) == 1 and not (mine[0]["rules"] & reach).any()


def test_free_spin_runs_on_a_general_arm():
    r = robot()
    poses, times = line_path(r, np.array([0.3, -0.9, 1.2, 0.5, -1.1, 0.2]), (0.0, 1.0, 0.3), length=0.04)
    tracks = _core.evaluate_path(r, poses, times, np.eye(4), free_spin=True, spin_step_deg=30.0)
    assert tracks
    for t in tracks:
        ok = t["rules"] == 0
        for i in np.flatnonzero(ok):
            spun = poses[i].copy()
            c, s = math.cos(t["spin"][i]), math.sin(t["spin"][i])
            spun[:3, :3] = spun[:3, :3] @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
            np.testing.assert_allclose(r.fk(t["q"][i]), spun, atol=1e-9)
    assert any((t["rules"] == 0).all() for t in tracks)


def flange_jacobian_sigma(model, data, q, length):
    """Smallest singular value of the geometric Jacobian at the flange origin, its linear
    rows divided by L_arm: Pinocchio's, not ours."""
    import pinocchio as pin

    frame = model.getFrameId("flange")
    q = np.ravel([[math.cos(x), math.sin(x)] for x in q]) if model.nq == 12 else q  # continuous joints: (cos, sin)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).copy()
    J[:3] /= length
    return np.linalg.svd(J, compute_uv=False)[-1]


def test_jacobian_family_against_pinocchio():
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    r = robot()
    rng = np.random.default_rng(3)
    qs = rng.uniform(-np.pi, np.pi, (200, 6))
    # Also configurations on the wrist family (theta_5 = 0: axes 4 and 6 aligned) and near it.
    qs[:20, 4] = np.linspace(0, math.radians(8), 20)
    d = r.singularity(qs)
    for q, deg in zip(qs, d["jacobian"]):
        sigma = flange_jacobian_sigma(model, data, q, 0.793)
        expected = min(90.0, math.degrees(math.acos(max(-1.0, 1.0 - sigma * sigma))))
        assert deg == pytest.approx(expected, abs=1e-7)
    for family in ("shoulder", "elbow", "wrist"):
        assert (d[family] == 90).all()
    # The 6-degree margin is sigma < sqrt(1 - cos 6 deg) = 0.0740.
    assert (r.is_singular(qs) == (d["jacobian"] < 6)).all()
    # At theta_5 = 0 axes 4 and 6 are parallel, 0.10 m apart (the offset): not exactly
    # singular as on the PUMA-like arm, but well within the margin.
    assert d["jacobian"][0] < 6 and r.is_singular(qs[0])
