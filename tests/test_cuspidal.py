"""Cuspidal changes (spec/robots.md, the general IK's last paragraph): where the tracked
solution has no IK solution within the jump tolerance at the next sample, the verdict is
rule reach; it is a cuspidal change (track dict ``cuspidal``, first failure what =
"cuspidal") when the previous sample is clear of every singular family and the arm may be
cuspidal. The two closed-form families are not (each posture branch is a sign of a square
root that vanishes only on a singular family): their jumps stay "branch change".

The paths are joint-space lines mapped to tool poses by FK, so the tracked solution is known
(the line itself) and so are its singular samples (theta_5 = 0 is the wrist family, by the
spec's definition of its distance)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import weldcpp
from dh_urdf import urdf_from_dh
from weldcpp import _core
from weldcpp.evaluation import _first_failure, failure_what

REACH = _core.RULES["reach"]
SINGULAR = _core.RULES["singularity"]


def joint_line(robot, q_a, q_b, n: int = 101):
    q = np.linspace(q_a, q_b, n)
    return q, robot.fk(q), np.arange(n) * 0.5


def track_of(tracks, q0):
    """The track that starts at q0 (the line's own posture)."""
    (t,) = [t for t in tracks if np.allclose(t["q"][0], q0, atol=1e-7, rtol=0)]
    return t


def test_a_ur_like_path_through_the_wrist_singularity_is_a_branch_change_and_a_singularity():
    """theta_5 from 0.5 to -0.5 rad: sample 50 is exactly singular, where IK returns one
    solution of the continuum per branch (not the line's own), so the tracked solution jumps
    there; samples within 6 deg of theta_5 = 0 (40 to 60) are singular (wrist)."""
    r = weldcpp.robots.load("ur_like")
    q_a = np.array([0.3, -1.2, 1.4, -0.6, 0.5, 0.4])
    q_b = np.array([0.5, -1.0, 1.2, -0.4, -0.5, 0.6])
    q, poses, times = joint_line(r, q_a, q_b)
    t = track_of(_core.evaluate_path(r, poses, times, np.eye(4)), q_a)
    wrist = np.abs(np.degrees(q[:, 4])) < 6.0
    np.testing.assert_array_equal((t["rules"] & SINGULAR) != 0, wrist)
    assert (t["family"][wrist] == 2).all()
    jumps = np.flatnonzero(t["rules"] & REACH)
    assert 50 in jumps and set(jumps) <= set(np.flatnonzero(wrist))
    assert not t["cuspidal"].any()
    assert {failure_what("reach", t, t["q"], int(i)) for i in jumps} == {"branch change"}
    f = _first_failure(t, np.linspace(0, 1, len(q)))
    assert (f.rule, f.what, f.sample) == ("singularity", "wrist", 40)


@pytest.mark.parametrize("name", ["ur_like", "puma_like"])
def test_a_jump_away_from_singularities_is_no_cuspidal_change_of_a_closed_form_arm(name):
    """A jump faked by a tolerance below the line's step (0.2 deg per sample against
    0.1 deg) at samples far from every singular family: rule reach at every sample after the
    first, "branch change", never "cuspidal" (closed-form arms are not cuspidal; in the
    default study 30 UR-like postures jump so, stepping over the elbow family, and they stay
    "branch change")."""
    r = weldcpp.robots.load(name)
    q_a = np.array([0.3, -1.2, 1.4, -0.6, 1.0, 0.4]) if name == "ur_like" else np.array([0.3, 0.5, -1.0, 0.4, 1.0, 0.2])
    q, poses, times = joint_line(r, q_a, q_a + math.radians(20), 101)  # every joint 0.2 deg per sample
    assert all(min(r.singularity(x).values()) > 6.0 for x in q)
    t = track_of(_core.evaluate_path(r, poses, times, np.eye(4), jump_tol_deg=0.1), q_a)
    assert (t["rules"][1:] == REACH).all() and t["rules"][0] == 0
    assert not t["cuspidal"].any()
    f = _first_failure(t, np.linspace(0, 1, len(q)))
    assert (f.rule, f.what, f.sample) == ("reach", "branch change", 1)
    # With the default tolerance the line is followed without a jump.
    assert not track_of(_core.evaluate_path(r, poses, times, np.eye(4)), q_a)["rules"].any()


def _wrist_offset_arm() -> weldcpp.Robot:
    """spec/robots.md's third morphology: the PUMA-like table with d_5 = 0.10 m, which has
    no closed-form IK here (the general solver's arm)."""
    rows = [(0.11, 0, math.pi / 2), (0, 0.42, 0), (0, 0, -math.pi / 2), (0.38, 0, math.pi / 2), (0.10, 0, -math.pi / 2),
            (0, 0, 0)]
    return weldcpp.Robot.from_urdf_string(urdf_from_dh("wrist_offset", rows), tool="tool")


def test_a_jump_away_from_singularities_is_a_cuspidal_change_of_a_general_arm():
    """The same faked jump on an arm of the general solver: "cuspidal" (the previous sample
    is clear of every singular family). Skipped while the core has no general solver."""
    r = _wrist_offset_arm()
    q_a = np.array([0.3, 0.5, -1.0, 0.4, 1.0, 0.2])
    q, poses, times = joint_line(r, q_a, q_a + math.radians(20), 101)
    try:
        r.ik(poses[0])
    except ValueError as e:
        if "no closed-form IK" not in str(e):
            raise
        pytest.skip("no general IK solver in this build: the wrist-offset arm has no IK")
    assert all(not r.is_singular(x) for x in q)
    t = track_of(_core.evaluate_path(r, poses, times, np.eye(4), jump_tol_deg=0.1), q_a)
    assert (t["rules"][1:] == REACH).all() and t["cuspidal"][1:].all() and not t["cuspidal"][0]
    f = _first_failure(t, np.linspace(0, 1, len(q)))
    assert (f.rule, f.what, f.sample) == ("reach", "cuspidal", 1)
    # The screen stops at the jump, which it flags; the free spin's runs are one sample long
    # (every step jumps), and the following out of a run flags the jump that ends it.
    s = track_of(_core.evaluate_path(r, poses, times, np.eye(4), jump_tol_deg=0.1, whole_seam=True), q_a)
    assert s["cuspidal"][1] and (s["rules"][1:] == REACH).all()
    free = _core.evaluate_path(r, poses, times, np.eye(4), jump_tol_deg=0.1, free_spin=True)
    assert any(t["cuspidal"].any() for t in free)


def test_the_reach_rule_names_a_cuspidal_change():
    """failure_what on the engine's per-sample fields: "cuspidal" wherever the verdict says
    so (also where the screen left q NaN past the jump), else "unreachable" where q is NaN
    (no IK solution), else "branch change"."""
    q = np.array([[0.1] * 6, [np.nan] * 6, [0.2] * 6, [np.nan] * 6])
    d = {"cuspidal": np.array([True, True, False, False])}
    assert [failure_what("reach", d, q, i) for i in range(4)] == ["cuspidal", "cuspidal", "branch change",
                                                                  "unreachable"]
