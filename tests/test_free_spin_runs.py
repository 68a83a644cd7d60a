"""The free-spin dynamic programming (weldcpp._core.evaluate_path, free_spin=True;
cpp/src/evaluation/evaluation_free_spin.cpp) against an exhaustive enumeration of every run, on
random tiny seams (5 to 7 samples, spins every 45 to 90 degrees) among obstacles.

test_free_spin.py's brute force follows runs over the whole seam from the first sample,
without a scene. The DP now optimises more: runs that start and end at any sample (the
longest wins), collisions, and bound-and-prune passes over the starts. So the oracle here
starts a run at every feasible state of every sample and follows every spin sequence
(each step turns the torch by at most one grid step, as in test_free_spin.py), judging
each state with the public API only: robot.is_singular (6 degrees), robot.gravity_torques
against the limits and Scene.check with the 1 cm margin. Per start label it keeps the
longest runs, then ranks them by the request's objective: the least joint motion
(longest_run, every step under the speed limits), or the lowest peak step speed ratio,
then the least joint motion (lowest_speed_ratio).

The draws put a slab under the seam and small obstacles beside the torch, so that some
spins and postures collide in the middle of the seam, and some seams run out of reach:
runs are whole, partial (starting late, ending early) or absent, and each kind is counted
so that the comparison cannot pass vacuously. reference_collisions=True (the plain DP, no
bound-and-prune) must give the same tracks.

This oracle found two disagreements with the DP. The reported interval was not always the
DP's run (test_reported_interval_is_the_dp_run: the samples followed outside the run
flagged its ends by their speed differences, and the following went on past a jump onto
another posture); evaluation_free_spin.cpp was fixed (the run is a piece of its own, a
jump ends the following). lowest_speed_ratio does not always find the least joint motion
among the runs of the lowest peak: a known limit of the DP, kept as a strict xfail
(test_lowest_speed_ratio_ties_then_least_motion).

The comparison was checked to fail (each oracle change reverted): with runs starting at
the first sample only, test_dp_runs_are_brute_force_optima fails on both objectives (140
labels: the longest run of 22 starts later, 118 have none from the first sample); with
the collision check left out of the oracle, it fails on 1266 labels.
"""

from __future__ import annotations

import functools
import math
from collections import Counter
from dataclasses import dataclass

import numpy as np
import pytest
import weldcpp
from oracles import pose
from test_free_spin import JUMP_TOL, candidates, forward_peak, unwrap_near

CORE = weldcpp._core
RULES = CORE.RULES
NAMES = [CORE.posture_name(k) for k in range(8)]
OBJECTIVES = ["longest_run", "lowest_speed_ratio"]
SEEDS = range(200)  # ~15 ms of enumeration per draw and objective
TOL = 1e-9
# The rules the search keeps as a yes or no per state (speed is a step's, not a state's).
STATE_RULES = RULES["collision"] | RULES["singularity"] | RULES["torque"]


@dataclass
class Draw:
    seed: int
    robot: weldcpp.Robot
    poses: np.ndarray
    times: np.ndarray
    base: np.ndarray
    scene: weldcpp.Scene
    step_deg: float


def draw(seed: int) -> Draw:
    """A short line or arc with the wire roughly down, somewhere in or just beyond the
    arm's reach, a slab just under it (a workpiece: the nozzle may touch it) and up to two
    obstacles near the torch (not workpieces)."""
    rng = np.random.default_rng(seed)
    robot = weldcpp.robots.load(["ur_like", "puma_like"][int(rng.integers(2))])
    n = int(rng.integers(5, 8))
    base = np.eye(4)
    if rng.random() < 0.3:  # wall and ceiling placements: other torques, other reach
        base = pose((0, 0, 0), rng.uniform(-math.pi, math.pi, 3))
    r, a, z = rng.uniform(0.3, 0.95), rng.uniform(-math.pi, math.pi), rng.uniform(-0.1, 0.5)
    start = np.array([r * math.cos(a), r * math.sin(a), z])
    wire = np.array([rng.normal() * 0.4, rng.normal() * 0.4, -1.0])
    wire /= np.linalg.norm(wire)
    u = np.cross(wire, rng.normal(size=3))
    u /= np.linalg.norm(u)
    length = rng.uniform(0.02, 0.3)
    turn = rng.uniform(-1.5, 1.5) if rng.random() < 0.5 else 0.0  # an arc: the nominal frames drift
    local = np.tile(np.eye(4), (n, 1, 1))
    p = start
    for i in range(n):
        w = turn * (i / (n - 1) - 0.5)
        x = math.cos(w) * u + math.sin(w) * np.cross(wire, u)  # u turned by w about the wire
        local[i, :3, :3] = np.stack([x, np.cross(wire, x), wire], 1)
        local[i, :3, 3] = p
        p = p + x * length / (n - 1)
    poses = base @ local  # the seam is drawn in the base frame
    times = np.arange(n) * rng.uniform(0.3, 1.5)
    scene = weldcpp.Scene()
    if rng.random() < 0.6:
        mid = poses[n // 2, :3, 3]
        top = poses[:, 2, 3].min() - rng.uniform(0.0, 0.02)
        scene.add_box("slab", [0.4, 0.4, 0.02], pose((mid[0], mid[1], top - 0.01), (0, 0, 0)))
    for k in range(int(rng.integers(0, 3))):
        centre = poses[int(rng.integers(n)), :3, 3] + rng.uniform(-0.12, 0.12, 3) + np.array([0, 0, 0.08])
        if rng.random() < 0.5:
            scene.add_box(f"box{k}", rng.uniform(0.01, 0.08, 3), pose(centre, rng.uniform(-1, 1, 3)), workpiece=False)
        else:
            scene.add_sphere(f"ball{k}", rng.uniform(0.01, 0.04), pose(centre, (0, 0, 0)), workpiece=False)
    return Draw(seed, robot, poses, times, base, scene, float(rng.choice([45.0, 60.0, 90.0])))


@dataclass
class Run:
    start: int
    peak: float  # the largest step speed ratio (0 for longest_run, which does not rank by it)
    motion: float  # sum over steps of ||dq||
    states: tuple  # ((candidate, solution), ...) from the start


class BruteForce:
    """Every run of a draw: from every feasible state of every sample, every spin
    sequence the transitions allow (scene=False: without the collision rule)."""

    def __init__(self, d: Draw, objective: str, scene=True):
        robot, n = d.robot, len(d.poses)
        self.step = math.radians(d.step_deg)
        self.cands = candidates(d.poses, self.step)
        local = np.linalg.inv(d.base) @ d.poses
        self.ik = [[robot.ik(local[i] @ pose((0, 0, 0), (0, 0, spin))) for _, spin in self.cands[i]] for i in range(n)]
        self.d, self.objective, self.scene = d, objective, d.scene if scene else weldcpp.Scene()
        self._ok, self._edges = {}, {}
        self.first = {}  # label -> its first (sample, candidate, solution), as the DP orders states
        for i in range(n):
            for c, sol in enumerate(self.ik[i]):
                for j, label in enumerate(sol.labels):
                    self.first.setdefault(label, (i, c, j))
        self.longest = {}  # label -> the runs of the largest length
        for i in range(n):
            for c, sol in enumerate(self.ik[i]):
                for j, label in enumerate(sol.labels):
                    if self.ok(i, c, j):
                        self._walk(i, c, j, self.longest.setdefault(label, []))

    def ok(self, i, c, j) -> bool:
        """Rules 3, 5 and 2 at a state (cheapest first; the collision query needs the scene)."""
        key = (i, c, j)
        if key not in self._ok:
            robot, q = self.d.robot, self.ik[i][c].q[j]
            self._ok[key] = (not robot.is_singular(q, margin_deg=6.0)
                             and bool((np.abs(robot.gravity_torques(q, self.d.base)) < robot.torque_limits).all())
                             and self.scene.check(robot, q, self.d.base, 0.01).ok)
        return self._ok[key]

    def edges(self, i, c, j) -> list:
        """The steps from state (i, c, j): the next spin within one grid step, the nearest IK
        solution by unwrapped max-norm, no jump above JUMP_TOL, under the speed limits for
        longest_run, a feasible state. A step's dq does not depend on which multiple of 2 pi
        the run's q has reached (unwrap_near), so the steps of a state are computed once;
        the runs through it are still enumerated one by one."""
        key = (i, c, j)
        if key in self._edges:
            return self._edges[key]
        out = []
        if i + 1 < len(self.d.poses):
            q, dt = self.ik[i][c].q[j], self.d.times[i + 1] - self.d.times[i]
            for c2, (h2, _) in enumerate(self.cands[i + 1]):
                sol = self.ik[i + 1][c2]
                if abs(math.remainder(h2 - self.cands[i][c][0], 2 * math.pi)) > self.step * (1 + 1e-9) or not len(sol):
                    continue
                u = np.array([unwrap_near(x, q) for x in sol.q])
                jump = np.abs(u - q).max(axis=1)
                j2 = int(np.argmin(jump))
                dq = u[j2] - q
                ratio = float(np.max(np.abs(dq) / dt / self.d.robot.speed_limits))
                if jump[j2] > JUMP_TOL or (self.objective == "longest_run" and ratio >= 1) or not self.ok(i + 1, c2, j2):
                    continue
                out.append((c2, j2, dq, ratio))
        self._edges[key] = out
        return out

    def _walk(self, i0, c0, j0, best: list):
        lowest = self.objective == "lowest_speed_ratio"
        stack = [(i0, c0, j0, 0.0, 0.0, ((c0, j0),))]
        while stack:
            i, c, j, peak, motion, states = stack.pop()
            if best and len(states) > len(best[0].states):
                best.clear()
            if not best or len(states) == len(best[0].states):
                best.append(Run(i0, peak, motion, states))
            for c2, j2, dq, ratio in self.edges(i, c, j):
                stack.append((i + 1, c2, j2, max(peak, ratio) if lowest else 0.0, motion + float(np.linalg.norm(dq)),
                              states + ((c2, j2),)))

    def q(self, run: Run) -> np.ndarray:
        """The run's unwrapped joint angles, as the DP reports them: from the start's IK
        solution, each next one unwrapped near the previous."""
        c, j = run.states[0]
        out = [self.ik[run.start][c].q[j]]
        for k, (c, j) in enumerate(run.states[1:], start=run.start + 1):
            out.append(unwrap_near(self.ik[k][c].q[j], out[-1]))
        return np.array(out)

    def optima(self, label: str) -> list:
        """The label's best runs: the longest, then (up to TOL, so that rounding does not
        decide) the lowest peak, then the least motion."""
        runs = self.longest[label]
        peak = min(r.peak for r in runs)
        runs = [r for r in runs if r.peak <= peak + TOL]
        motion = min(r.motion for r in runs)
        return [r for r in runs if r.motion <= motion + TOL]


def evaluate(d: Draw, objective: str, **kw) -> list:
    return CORE.evaluate_path(d.robot, d.poses, d.times, d.base, d.scene, free_spin=True, spin_step_deg=d.step_deg,
                              spin_objective=objective, threads=1, **kw)


@functools.cache
def solved(seed: int, objective: str) -> tuple:
    """(draw, brute force, DP tracks), shared by the tests."""
    d = draw(seed)
    return d, BruteForce(d, objective), evaluate(d, objective)


def objective_values(robot, q, times) -> tuple:
    """(peak step speed ratio, joint motion) of a run's q."""
    if len(q) < 2:
        return 0.0, 0.0
    return forward_peak(robot, q, times), float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum())


def dp_run(bf: BruteForce, track: dict, length: int) -> tuple:
    """The DP's run in its track, located as a window of the brute force's best length
    whose q is one of the brute force's runs of that length (the reported interval does
    not delimit it: see test_reported_interval_is_the_dp_run). Returns (run, its q, whether
    it is optimal), or (None, None, False) when the track holds no such run."""
    optimal = {id(r) for r in bf.optima(track["label"])}
    found = (None, None, False)
    for r in bf.longest[track["label"]]:
        q = bf.q(r)
        if np.allclose(track["q"][r.start:r.start + length + 1], q, atol=TOL, rtol=0):
            found = (r, q, id(r) in optimal)
            if found[2]:
                break
    return found


@dataclass
class Problem:
    seed: int
    kind: str  # "labels", "no run", "missing", "peak" or "motion"
    text: str

    def __str__(self):
        return f"seed {self.seed}: {self.text}"


def compare(d: Draw, objective: str, bf: BruteForce, tracks: list, kinds: Counter) -> list:
    """What the DP's tracks and the brute force disagree on, as Problems (none: they
    agree); counts the kinds of label in `kinds`."""
    n, problems = len(d.times), []
    got, want = [t["label"] for t in tracks], sorted(bf.first, key=NAMES.index)
    if got != want:
        return [Problem(d.seed, "labels", f"labels {got}, brute force {want}")]
    for t in tracks:
        label = t["label"]
        if not bf.longest.get(label):
            # No feasible state at all: the track is followed from the label's first state,
            # which is flagged.
            kinds["none"] += 1
            i, c, j = bf.first[label]
            if (not np.allclose(t["q"][i], bf.ik[i][c].q[j], atol=TOL, rtol=0) or not (t["rules"][i] & STATE_RULES)
                    or abs(math.remainder(t["spin"][i] - bf.cands[i][c][1], 2 * math.pi)) > TOL):
                problems.append(Problem(d.seed, "no run", f"{label}: no run, but sample {i} is not its first state "
                                        f"flagged infeasible (rules {t['rules'].tolist()})"))
            continue
        optima = bf.optima(label)
        length = len(optima[0].states) - 1
        if length == n - 1:
            kinds["whole"] += 1
        else:
            kinds["partial"] += 1
            kinds["partial, late start"] += any(r.start > 0 for r in optima)
            kinds["partial, early end"] += any(r.start + length < n - 1 for r in optima)
        kinds["unique optimum"] += all(r.start == optima[0].start and np.allclose(bf.q(r), bf.q(optima[0]), atol=TOL)
                                       for r in optima)
        kinds["turning the torch"] += any(len({bf.cands[r.start + k][c][0] for k, (c, _) in enumerate(r.states)}) > 1
                                          for r in optima)
        run, q, optimal = dp_run(bf, t, length)
        if run is None:
            problems.append(Problem(d.seed, "missing", f"{label}: the DP's track holds none of the brute force's "
                                    f"runs of length {length}"))
            continue
        # The DP's values recomputed from its own q and times.
        peak, motion = objective_values(d.robot, q, d.times[run.start:run.start + length + 1])
        best = optima[0]
        worse_peak = objective == "lowest_speed_ratio" and abs(peak - best.peak) > TOL
        if not optimal or worse_peak or abs(motion - best.motion) > TOL:
            problems.append(Problem(d.seed, "peak" if worse_peak else "motion",
                                    f"{label}: the DP's run from sample {run.start} has peak {peak!r}, motion "
                                    f"{motion!r}; the brute force's best, from sample {best.start}, peak "
                                    f"{best.peak!r}, motion {best.motion!r}"))
    return problems


def collision_limited(d: Draw, objective: str, bf: BruteForce) -> int:
    """Labels whose longest run the scene shortens or removes: the obstacles matter."""
    free = BruteForce(d, objective, scene=False)
    count = 0
    for label in bf.first:
        runs, without = bf.longest.get(label), free.longest.get(label)
        count += bool(without) and (not runs or len(runs[0].states) < len(without[0].states))
    return count


def out_of_reach(d: Draw, bf: BruteForce) -> bool:
    """An end of the seam that no spin reaches."""
    return any(not any(len(s) for s in bf.ik[i]) for i in (0, len(d.times) - 1))


# Draws where the lowest_speed_ratio DP's run ties the optimum's length and peak but moves
# the joints more (test_lowest_speed_ratio_ties_then_least_motion): a disagreement, not
# an oracle error, exempted from test_dp_runs_are_brute_force_optima only for them.
KNOWN_TIES = (147, 158, 180)


@pytest.mark.parametrize("objective", OBJECTIVES)
def test_dp_runs_are_brute_force_optima(objective):
    """Per start label, the DP's run is one of the brute force's optima: the same length,
    peak ratio and joint motion (within 1e-9), the same q where the optimum is unique; a
    label with no feasible state is followed from its first state, flagged there. The
    reference collision path (the plain DP, without bound-and-prune) gives the same tracks."""
    kinds, problems = Counter(), []
    limited = unreachable = 0
    for seed in SEEDS:
        d, bf, tracks = solved(seed, objective)
        problems += [p for p in compare(d, objective, bf, tracks, kinds)
                     if not (objective == "lowest_speed_ratio" and p.kind == "motion" and seed in KNOWN_TIES)]
        if seed % 5 == 0:  # slower (every pair by FCL's distance): every fifth draw
            ref = evaluate(d, objective, reference_collisions=True)
            assert [t["label"] for t in ref] == [t["label"] for t in tracks], seed
            for a, b in zip(tracks, ref):
                for key in ("q", "rules", "spin"):
                    np.testing.assert_array_equal(a[key], b[key], err_msg=f"seed {seed} {a['label']} {key}")
                assert a["interval"] == b["interval"], (seed, a["label"])
        if seed % 4 == 0:  # a second enumeration, without the scene
            limited += collision_limited(d, objective, bf)
        unreachable += out_of_reach(d, bf)
    assert not problems, "\n".join(map(str, problems))
    # Not vacuous: whole runs, partial ones (starting after the first sample, ending before
    # the last), none, runs that turn the torch, runs the obstacles cut or remove, seams
    # that leave the reach.
    # (On these draws, per objective: 402 whole, 469 partial, 439 none, 259 partial runs
    # starting late, 350 ending early, ~100 turning, 64 labels the obstacles cut over every
    # fourth draw, 29 seams out of reach at an end.)
    assert kinds["whole"] >= 200 and kinds["partial"] >= 200 and kinds["none"] >= 200, kinds
    assert kinds["partial, late start"] >= 100 and kinds["partial, early end"] >= 100, kinds
    assert kinds["turning the torch"] >= 50 and kinds["unique optimum"] >= 300, kinds
    assert limited >= 30 and unreachable >= 15, (limited, unreachable)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "DISAGREEMENT: lowest_speed_ratio keeps, per state, the run of the lowest peak so far; "
    "a later, larger step can make the peaks equal, and then a dropped run (higher peak so "
    "far, less joint motion) is the better one"))
def test_lowest_speed_ratio_ties_then_least_motion():
    """KNOWN_TIES: the DP's run has the optimum's length and peak, and more joint motion.
    Seed 180 (ur_like, 6 samples, 90 degrees), label S+E-W+, runs from sample 0: the DP's
    (headings 180, 180, 180, then behind) and the best (180, then behind) meet at sample 3
    with peaks 0.1821 and 0.1860 so far; the DP keeps the first, but the step 3 -> 4
    (0.2033) is the peak of both, and the second moves the joints 0.6662 rad against
    0.7084. Seeds 147 and 158: the same, 0.2726 against 0.2791 and 0.6324 against 0.6327."""
    problems = []
    for seed in KNOWN_TIES:
        d, bf, tracks = solved(seed, "lowest_speed_ratio")
        problems += compare(d, "lowest_speed_ratio", bf, tracks, Counter())
    assert not problems, "\n".join(map(str, problems))


def stretch(ok: np.ndarray):
    """The longest contiguous stretch of True (the first of equal ones), as finish_track's
    interval, or None."""
    best, begin = None, None
    for i, v in enumerate(ok):
        begin = (i if begin is None else begin) if v else None
        if v and (best is None or i - begin > best[1] - best[0]):
            best = (begin, i)
    return best


@pytest.mark.parametrize("objective", OBJECTIVES)
def test_reported_interval_is_the_dp_run(objective):
    """The track's feasible interval is the DP's run: its length is the brute force's best
    length, and a label with no feasible state has none. For lowest_speed_ratio, speed is
    not a failure of the search: the interval is then the longest stretch of samples that
    break no other rule."""
    problems = []
    for seed in SEEDS:
        _, bf, tracks = solved(seed, objective)
        for t in tracks:
            runs = bf.longest.get(t["label"])
            want = len(runs[0].states) - 1 if runs else None
            if objective == "longest_run":
                interval = t["interval"]
            else:
                interval = stretch((t["rules"] & ~np.uint8(RULES["speed"])) == 0)
            got = None if interval is None else interval[1] - interval[0]
            if got != want:
                problems.append(f"seed {seed} {t['label']}: interval {interval}, brute force's longest run {want}, "
                                f"rules {t['rules'].tolist()}")
    assert not problems, f"{len(problems)} labels:\n" + "\n".join(problems)
