"""Cuspidal change on the FANUC CRX-10iA/L chain (issue 25, spec/robots.md "Every 6R arm:
the general IK", last paragraph), judged by the brute force (tests/ik_oracle.py), not by
weldcpp's IK.

The path is a straight tool line at constant orientation, 16 samples 30 mm apart, from
FK(Q0) along D. Posture P4 (the one at Q0) approaches a fold of the arm's singular set
along the fold's normal in task space (D is the linear part of the Jacobian's left null
vector there; benchmarks/find_cuspidal_path.py found it). The fold lies 236 mm from the
start, between samples 7 (26 mm before it) and 8 (4 mm past it): past the fold, P4 and its
partner solution no longer exist, and the nearest remaining solution is ~155 degrees away.
Sample 7 is 8.1 degrees from the singular set (weldcpp's Jacobian distance), outside the
6-degree margin, so the engine calls the jump at sample 8 cuspidal.

Physically this is no singularity-free posture change: the step passes over a fold between
two samples. Sampled finely (the test's last part), the same segment goes through the
6-degree margin before the solution vanishes, and the jump is a plain branch change. The
coarse step is needed: near a fold sigma grows as the square root of the distance to it,
and on this arm the 6-degree margin (sigma < sqrt(1 - cos 6 deg) = 0.0740, the linear rows
divided by L_arm = 1.25 m) ends ~16-20 mm before a fold along its normal on the folds
searched (16 mm here); with a step of a few mm a sample falls inside the margin first
(random 4 mm lines reach at most 2.3 degrees there).
"""

from __future__ import annotations

import math

import numpy as np
import weldcpp
from dh_chains import chain
from ik_oracle import angle_diff, brute_force, fk_error, jacobian
from weldcpp import _core
from weldcpp.evaluation import _first_failure, failure_what

REACH = _core.RULES["reach"]
SINGULAR = _core.RULES["singularity"]
JUMP_TOL = math.radians(10.0)  # evaluate_path's default jump_tol_deg
MARGIN_SIGMA = math.sqrt(1 - math.cos(math.radians(6.0)))  # acos(1 - sigma^2) = 6 deg (docs/ik.md), 0.0740

CRX = chain("crx10ial")
# benchmarks/find_cuspidal_path.py --seed 2 --k 8 --n 16: the start of the line and its
# direction (unit, in the base frame).
Q0 = np.array([0.426147, -2.214569, -1.080115, 0.117135, -2.369152, -2.197948])
D = np.array([-0.388676, 0.446269, -0.806086])
STEP = 0.030  # m
N = 16
K = 8  # the sample where the posture's solution is gone
SPEED = 0.010  # m/s


def crx() -> weldcpp.Robot:
    return weldcpp.Robot.from_urdf_string(CRX.urdf(), tool="weld_tip")


def line(start: np.ndarray, step: float, n: int):
    """Tool poses from `start` along D (orientation kept), and their times."""
    poses = np.repeat(start[None], n, axis=0)
    poses[:, :3, 3] += np.outer(np.arange(n) * step, D / np.linalg.norm(D))
    return poses, np.arange(n) * step / SPEED


def track_from(tracks, q0):
    (t,) = [t for t in tracks if angle_diff(t["q"][0], q0).max() < 1e-7]
    return t


def flange_sigma(q) -> float:
    """Smallest singular value of the flange Jacobian with its linear rows divided by L_arm
    (|a_2| + |d_4|, spec/robots.md), from the numpy chain (docs/ik.md's definition)."""
    flange = chain("crx10ial", tool=np.eye(4))
    J = jacobian(flange, q)[0]
    J[:3] /= abs(CRX.rows[1, 1]) + abs(CRX.rows[3, 0])
    return float(np.linalg.svd(J, compute_uv=False)[-1])


def test_a_crx_posture_that_loses_its_solution_clear_of_the_margin_is_a_cuspidal_change():
    robot = crx()
    poses, times = line(CRX.fk(Q0), STEP, N)
    t = track_from(_core.evaluate_path(robot, poses, times, np.eye(4)), Q0)
    q_prev = t["q"][K - 1]

    # The brute force's judgement: at sample K-1 the tracked q is a solution (it reaches the
    # pose, and the brute force finds it), and at sample K the pose is reachable but no
    # solution is within the jump tolerance of q[K-1].
    prev, at_k = brute_force(CRX, poses[[K - 1, K]], rng=np.random.default_rng(25))
    dp, dr = fk_error(CRX, q_prev, poses[K - 1])
    assert dp.max() < 1e-9 and dr.max() < 1e-9
    assert angle_diff(prev.q, q_prev).max(axis=1).min() < 1e-6
    assert len(at_k) >= 2
    nearest = angle_diff(at_k.q, q_prev).max(axis=1).min()
    assert nearest > JUMP_TOL, math.degrees(nearest)  # ~155 degrees
    # Every sample up to K-1 is followed within the tolerance (no jump before K).
    assert (np.abs(np.diff(t["q"][:K], axis=0)).max(axis=1) < JUMP_TOL).all()
    # ... and sample K-1 is clear of the singularity margin, by the numpy Jacobian and by
    # weldcpp's families.
    assert flange_sigma(q_prev) > MARGIN_SIGMA
    assert not robot.is_singular(q_prev, 6.0)
    assert robot.singularity(q_prev)["jacobian"] > 7.0  # 8.1: two degrees beyond the margin

    # weldcpp's verdict: feasible up to K-1, rule reach at K flagged cuspidal (its first),
    # and the posture's first failure is that cuspidal change.
    assert not t["rules"][:K].any()
    assert t["rules"][K] & REACH
    assert np.flatnonzero(t["cuspidal"])[0] == K
    assert failure_what("reach", t, t["q"], K) == "cuspidal"
    f = _first_failure(t, np.arange(N) * STEP)
    assert (f.rule, f.what, f.sample) == ("reach", "cuspidal", K)


    # Honesty: sampled finely (1 mm from sample K-1), the same segment enters the 6-degree
    # margin (rule singularity) before the solution vanishes at the fold, and the jump there
    # is a branch change, not a cuspidal one: the 30 mm step skips over a fold.
    fine, fine_times = line(poses[K - 1], 0.001, 31)
    t = track_from(_core.evaluate_path(robot, fine, fine_times, np.eye(4)), q_prev)
    jump = int(np.flatnonzero(t["rules"] & REACH)[0])
    assert 20 < jump < 30  # the fold is 26 mm past sample K-1
    singular = np.flatnonzero(t["rules"][:jump] & SINGULAR)
    assert len(singular) and singular[-1] == jump - 1 and (np.diff(singular) == 1).all()
    assert not t["cuspidal"].any()
    assert failure_what("reach", t, t["q"], jump) == "branch change"
