"""The free-spin dynamic programming (weldcpp._core.evaluate_path, free_spin=True) against a
brute-force search over every spin sequence of a seam short enough to enumerate, and the
criterion-3 objective (spec/welding.md: for criterion 3, free spin minimises the largest
joint speed ratio among the spin sequences that keep every other rule)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import weldcpp
from oracles import pose
from test_evaluation_engine import evaluate, small_circle

RULES = weldcpp._core.RULES
JUMP_TOL = math.radians(10.0)  # evaluate_path's default jump_tol_deg
STEP = math.radians(10.0)


def drift(poses):
    """The nominal frames' accumulated turn about the wire (the DP's fixed reference)."""
    out = [0.0]
    for a, b in zip(poses[:-1], poses[1:]):
        M = a[:3, :3].T @ b[:3, :3]
        out.append(out[-1] + math.atan2(M[1, 0], M[0, 0]))
    return np.array(out)


def candidates(poses, step=STEP):
    """Per sample, (heading, spin) of every candidate: the grid of headings k * step, and
    the exact front and behind spins (spin 0 and pi from the given frames)."""
    grid = round(2 * math.pi / step)
    d = drift(poses)
    return [[(k * step, k * step - d[i]) for k in range(grid)] + [(d[i], 0.0), (d[i] + math.pi, math.pi)]
            for i in range(len(poses))]


def unwrap_near(x, ref):
    return x + 2 * math.pi * np.round((ref - x) / (2 * math.pi))


def brute_force(robot, poses, times, objective):
    """Every spin sequence (each step turns the torch by at most STEP about the wire) from
    every IK solution at the first sample, followed by the nearest solution (no jump above
    JUMP_TOL); sequences that break rules 1, 3 or 5 at a sample (no scene: no collision) are
    dropped. Returns {label: best value}: the lowest peak forward speed ratio over the whole
    seam (objective "ratio"), or whether a whole-seam sequence keeps every rule ("all")."""
    cands = candidates(poses)
    n = len(poses)
    ik = [[robot.ik(poses[i] @ pose((0, 0, 0), (0, 0, spin))) for _, spin in cands[i]] for i in range(n)]
    ok_cache = {}

    def ok(i, c, j):
        key = (i, c, j)
        if key not in ok_cache:
            q = ik[i][c].q[j]
            tau = robot.gravity_torques(q)
            ok_cache[key] = not robot.is_singular(q, margin_deg=6.0) and bool((np.abs(tau) < robot.torque_limits).all())
        return ok_cache[key]

    best = {}

    def walk(i, c, q, peak, label):
        if i == n - 1:
            best[label] = min(best.get(label, math.inf), peak)
            return
        dt = times[i + 1] - times[i]
        for c2, (h2, _) in enumerate(cands[i + 1]):
            if abs(math.remainder(h2 - cands[i][c][0], 2 * math.pi)) > STEP * (1 + 1e-9):
                continue
            sol = ik[i + 1][c2]
            if len(sol.q) == 0:
                continue
            u = np.array([unwrap_near(x, q) for x in sol.q])
            dist = np.abs(u - q).max(axis=1)
            j = int(np.argmin(dist))
            if dist[j] > JUMP_TOL or not ok(i + 1, c2, j):
                continue
            ratio = float(np.max(np.abs(u[j] - q) / dt / robot.speed_limits))
            if objective == "all" and ratio >= 1:
                continue
            walk(i + 1, c2, u[j], max(peak, ratio) if objective == "ratio" else 0.0, label)

    for c in range(len(cands[0])):
        sol = ik[0][c]
        for j in range(len(sol.q)):
            if ok(0, c, j):
                walk(0, c, sol.q[j], 0.0, sol.labels[j])
    return best


def forward_peak(robot, q, times):
    return float(np.max(np.abs(np.diff(q, axis=0)) / np.diff(times)[:, None] / robot.speed_limits))


@pytest.mark.parametrize("robot_name", ["ur_like", "puma_like"])
def test_lowest_speed_ratio_agrees_with_brute_force(robot_name):
    robot = weldcpp.robots.load(robot_name)
    poses, times = small_circle("front")
    poses, times = poses[:6], times[:6]  # 38 candidates, about 3 steps each: ~10^4 sequences
    want = brute_force(robot, poses, times, "ratio")
    assert want, "the test seam must have whole-seam sequences"
    tracks = evaluate(robot, poses, times, free_spin=True, spin_step_deg=10.0, spin_objective="lowest_speed_ratio")
    got = {t["label"]: t for t in tracks if t["interval"] == (0, len(times) - 1)}
    assert set(got) == set(want)
    for label, peak in want.items():
        assert forward_peak(robot, got[label]["q"], times) == pytest.approx(peak, rel=1e-9, abs=1e-12)


def test_longest_run_agrees_with_brute_force():
    """With every rule kept (speed included), the DP finds a whole-seam run for exactly the
    labels the brute force does."""
    robot = weldcpp.robots.load("ur_like")
    poses, times = small_circle("front")
    poses, times = poses[:6], times[:6]
    want = brute_force(robot, poses, times, "all")
    tracks = evaluate(robot, poses, times, free_spin=True, spin_step_deg=10.0)
    got = {t["label"] for t in tracks if t["feasible_fraction"] == 1.0}
    assert got == set(want)


def test_lowest_speed_ratio_beats_the_camera_in_front():
    """A seam where keeping the camera in front keeps every rule but speed (turning with a
    1 cm circle at 15 mm/s drives joint 6 over 10 rpm): the criterion-3 DP's v_max is at
    least that spin's, measured the same way (spec/welding.md criterion 3)."""
    robot = weldcpp.robots.load("ur_like")
    poses, times = small_circle("front")
    fixed = evaluate(robot, poses, times)
    others = ~np.uint8(RULES["speed"])
    kept = [t for t in fixed if not (t["rules"] & others).any()]
    assert kept and all((t["rules"] & RULES["speed"]).any() for t in kept)
    free = evaluate(robot, poses, times, free_spin=True, spin_objective="lowest_speed_ratio")
    whole = [t for t in free if not (t["rules"] & others).any()]
    assert whole
    v = 90.0  # cm/min: any travel speed, v_max scales with it
    v_max = lambda qd: v * 0.8 / float(np.max(np.abs(qd) / robot.speed_limits))
    assert max(v_max(t["qd"]) for t in whole) >= max(v_max(t["qd"]) for t in kept)
    assert min(forward_peak(robot, t["q"], times) for t in whole) <= min(forward_peak(robot, t["q"], times)
                                                                          for t in kept)


def test_exact_kept_spins_are_candidates():
    """On an arc the nominal frames turn about the wire, so the front spin is on no grid;
    the DP's candidates include it and the behind spin exactly: every chosen spin is a grid
    heading or exactly 0 or pi, and every label the front spin welds whole, the DP welds."""
    robot = weldcpp.robots.load("ur_like")
    poses, times = small_circle("front")
    slow = times * 3  # 5 mm/s: keeping the camera in front is within the speed limits
    fixed = [t for t in evaluate(robot, poses, slow) if t["feasible_fraction"] == 1.0]
    assert fixed
    step = math.radians(90.0)
    free = evaluate(robot, poses, slow, free_spin=True, spin_step_deg=90.0)
    good = [t for t in free if t["feasible_fraction"] == 1.0]
    assert {t["label"] for t in fixed} <= {t["label"] for t in good}
    d = drift(poses)
    for t in free:
        for i, spin in enumerate(t["spin"]):
            on_grid = abs(math.remainder(spin + d[i], step)) < 1e-9
            exact = min(abs(math.remainder(spin, 2 * math.pi)), abs(math.remainder(spin - math.pi, 2 * math.pi)))
            assert on_grid or exact < 1e-12


def test_bad_objective():
    robot = weldcpp.robots.load("ur_like")
    poses, times = small_circle("front", 10)
    with pytest.raises(ValueError, match="spin_objective: expected 'longest_run' or 'lowest_speed_ratio'"):
        evaluate(robot, poses, times, free_spin=True, spin_objective="fastest")
