"""The margin check's fast path (capsule bounds, box gaps, grown-shape tests, the free spin's
verdict-only queries; cpp/src/collision/collision_bounds.cpp, issue 11) against the plain reference
path (``reference_collisions=True``: every pair queried by FCL's distance at every sample,
nothing skipped), on random seams and bases over the five cases' scenes: the same verdicts,
first failures, pairs and figures.

The random seams are windows of the cases' torch paths moved by a random rigid motion
(up to 0.06 m and 25 degrees), seen from the case's bases moved by up to 0.15 m along their
mount: near the workpieces, where the bounds have work to do."""

import math
import re

import numpy as np
import pytest
import weldcpp
from weldcpp import cases
from weldcpp.evaluation import SPIN_OBJECTIVE

CORE = weldcpp._core
# Rule 5, and the rules named before it at a sample (weldcpp.evaluation._first_failure).
TORQUE_RULE = np.uint8(CORE.RULES["torque"])
EARLIER_RULES = np.uint8(CORE.RULES["reach"] | CORE.RULES["collision"] | CORE.RULES["singularity"])
SEAMS_PER_CASE = 40  # 200 over the five cases
SAMPLES = 10


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def _random_runs(case, rng):
    """(robot, base pose, mount, poses, times) for SEAMS_PER_CASE random seams of a case."""
    robots = {n: weldcpp.robots.load(n) for n in ("puma_like", "ur_like")}
    paths = [case.path(s) for s in case.seams]
    for k in range(SEAMS_PER_CASE):
        path = paths[k % len(paths)]
        n = len(path.poses)
        take = min(SAMPLES, n)
        first = int(rng.integers(0, n - take + 1))
        idx = np.linspace(first, min(n - 1, first + int(rng.integers(take, 6 * take + 1))), take).round().astype(int)
        motion = np.eye(4)
        motion[:3, :3] = _rotation(rng.normal(size=3), rng.uniform(-1, 1) * math.radians(25))
        motion[:3, 3] = rng.uniform(-0.06, 0.06, 3)
        # About the window's middle, so that the seam stays near the workpiece.
        centre = path.poses[idx[len(idx) // 2], :3, 3]
        to_centre, back = np.eye(4), np.eye(4)
        to_centre[:3, 3], back[:3, 3] = -centre, centre
        poses = np.einsum("ij,njk->nik", back @ motion @ to_centre, path.poses[idx])
        times = np.arange(take) * 0.4  # slow: collisions decide, not speed
        base = list(case.bases.values())[k % len(case.bases)]
        shift = np.eye(4)
        shift[:2, 3] = rng.uniform(-0.15, 0.15, 2)
        robot = list(robots.values())[k % 2]
        yield robot, base.pose @ shift, base.mounted_on, poses, times


def _same(fast: list, ref: list, where: str):
    assert [t["label"] for t in fast] == [t["label"] for t in ref], where
    for a, b in zip(fast, ref):
        w = f"{where} {a['label']}"
        np.testing.assert_array_equal(a["rules"], b["rules"], err_msg=w)
        np.testing.assert_array_equal(a["q"], b["q"], err_msg=w)
        assert list(a["pair_a"]) == list(b["pair_a"]) and list(a["pair_b"]) == list(b["pair_b"]), w
        np.testing.assert_allclose(a["pair_distance"], b["pair_distance"], atol=1e-6, rtol=0, err_msg=w)
        assert a["interval"] == b["interval"] and a["feasible_fraction"] == b["feasible_fraction"], w
        if a["spin"] is not None:
            np.testing.assert_array_equal(a["spin"], b["spin"], err_msg=w)


@pytest.mark.parametrize("case_id", ["case1", "case2", "case3", "case4", "case5"])
def test_fast_margin_check_equals_the_reference_path(case_id):
    case = cases.load_case(next(f for f in cases.bundled() if f.name.startswith(case_id + "_")))
    scene = case.scene()
    rng = np.random.default_rng(1100 + int(case_id[-1]))
    flagged = clear = 0
    for k, (robot, base, mount, poses, times) in enumerate(_random_runs(case, rng)):
        common = {"mount": mount, "threads": 1}
        # Every 4th seam with the free spin (coarse, 45 degrees): its search asks the
        # verdict-only queries.
        extra = {"free_spin": True, "spin_step_deg": 45.0} if k % 4 == 0 else {}
        fast = CORE.evaluate_path(robot, poses, times, base, scene, **common, **extra)
        ref = CORE.evaluate_path(robot, poses, times, base, scene, **common, **extra, reference_collisions=True)
        _same(fast, ref, f"{case_id} seam {k}")
        for t in ref:
            hit = (t["rules"] & CORE.RULES["collision"]) != 0
            flagged += int(hit.sum())
            clear += int((~hit & np.isfinite(t["q"]).all(axis=1)).sum())
    # The draws must exercise both verdicts.
    assert flagged > 20 and clear > 20, (flagged, clear)


def _free_spin_on_the_cases_seams(robots: list[tuple[int, str, weldcpp.Robot]], **extra):
    """Per case, robot and base (robots: (index, name, Robot)): the free spin on 40 samples
    of one of the case's own seams, fast and on the reference path, checked equal; yields
    the reference's tracks. ``extra``: more arguments of evaluate_path (free_spin=False: a fixed spin)."""
    for f in cases.bundled():
        case = cases.load_case(f)
        scene = case.scene()
        objective = SPIN_OBJECTIVE.get(case.criterion.name, "longest_run")
        for k, robot_name, robot in robots:
            for b, base in enumerate(case.bases.values()):
                seam = case.seams[(k + b) % len(case.seams)]
                path = case.path(seam, "free")
                idx = np.linspace(0, len(path.poses) - 1, min(40, len(path.poses))).round().astype(int)
                poses, times = path.contact_tips[idx], path.times[idx]
                common = {"mount": base.mounted_on, "threads": 1, "free_spin": True, "spin_step_deg": 30.0,
                          "spin_objective": objective, **extra}
                fast = CORE.evaluate_path(robot, poses, times, base.pose, scene, **common)
                ref = CORE.evaluate_path(robot, poses, times, base.pose, scene, **common, reference_collisions=True)
                _same(fast, ref, f"{case.id} {robot_name} {base.name} {seam}")
                yield from ref


def test_pruned_free_spin_search_equals_the_plain_dp():
    """The free spin's bound-and-prune passes (cpp/src/evaluation/evaluation_free_spin.cpp: starts only
    up to n-1-lb, lb halved until a run of length >= lb is found) against the plain DP of the
    reference path, which admits every start in one pass. The cases' own seams, where the
    longest runs are whole, partial (cases 1 and 2: seams longer than the reach) or absent
    (labels that collide at every spin), so every branch of the passes is taken."""
    whole = partial = none = 0
    bundled = [(k, name, weldcpp.robots.load(name)) for k, name in enumerate(("puma_like", "ur_like"))]
    for t in _free_spin_on_the_cases_seams(bundled):
        ok = t["rules"] == 0
        whole += int(ok.all())
        partial += int(ok.any() and not ok.all())
        none += int(not ok.any())
    assert whole > 5 and partial > 5 and none > 5, (whole, partial, none)


def _with_torque_limits(name: str, scale: float, folder) -> weldcpp.Robot:
    """A bundled robot with every joint's effort limit times ``scale`` (its URDF rewritten
    into ``folder``: the bundled robots' collision shapes are primitives, no mesh paths)."""
    text = weldcpp.robots.urdf_path(name).read_text()
    text, n = re.subn(r'effort="([0-9.eE+-]+)"', lambda m: f'effort="{float(m.group(1)) * scale!r}"', text)
    assert n == 6, n
    path = folder / f"{name}_torque_{scale:g}.urdf"
    path.write_text(text)
    return weldcpp.Robot.from_urdf(path)


def test_free_spin_torque_memo_equals_rne_at_every_state(tmp_path):
    """The free spin's search proves holding torques within the limits from the last ones
    computed at the same spin and posture label (TorqueMemo, gravity_torque_lipschitz)
    instead of running KDL's RNE; the reference path runs RNE at every state. With the
    torque limits lowered to 45 % and 75 %, rule 5 decides a good share of the cases' own
    seams (at the real limits it flags none of them) and the torques cross the limits
    along runs: the same postures, runs, spins and rules. (A memo that forgets the bound's
    joint steps changes 8 and 3 postures at these limits; at 60 % it happens to change none.)"""
    lowered = [(k, name, _with_torque_limits(name, scale, tmp_path))
               for k, name in enumerate(("puma_like", "ur_like")) for scale in (0.45, 0.75)]
    torque = total = 0
    for t in _free_spin_on_the_cases_seams(lowered):
        torque += int(((t["rules"] & TORQUE_RULE) != 0).sum())
        total += len(t["rules"])
    assert torque > 0.1 * total, (torque, total)


def test_singularity_memos_equal_the_distances_at_every_state():
    """The free spin's search (one SingularityMemo per spin and posture label) and the
    fixed-spin tracks (the checker's own) prove states clear of the singular families from
    distances computed nearby (IkSolver::wrist_point_levers); the reference path computes
    them at every state. With a 25-degree margin, rule 3 decides a good share of the cases'
    own seams: the same postures, runs, spins and rules, free and fixed."""
    bundled = [(k, name, weldcpp.robots.load(name)) for k, name in enumerate(("puma_like", "ur_like"))]
    singular = total = 0
    for fixed in (False, True):
        extra = {"singularity_margin_deg": 25.0} | ({"free_spin": False} if fixed else {})
        for t in _free_spin_on_the_cases_seams(bundled, **extra):
            singular += int(((t["rules"] & CORE.RULES["singularity"]) != 0).sum())
            total += len(t["rules"])
    assert singular > 0.05 * total, (singular, total)


@pytest.mark.parametrize("case_id", ["case1", "case4", "case5"])
def test_verdicts_only_keeps_every_verdict(case_id):
    """EvaluationRequest::verdicts_only (placement sweeps) against the full evaluation on the
    random seams near the workpieces: the same q, feasibility, intervals and speeds; the
    same rules, except that rule 5 is not judged where rules 1-3 already fail (its torque
    is NaN there, and computed everywhere when nothing is feasible); only the pairs'
    distances may be bounds and the dynamic torques are left out. And the criterion, the
    best posture, each posture's figures and first failure of the case's own seams, through
    weldcpp.evaluate."""
    case = cases.load_case(next(f for f in cases.bundled() if f.name.startswith(case_id + "_")))
    scene = case.scene()
    rng = np.random.default_rng(1200 + int(case_id[-1]))
    flagged = lazy = 0
    for k, (robot, base, mount, poses, times) in enumerate(_random_runs(case, rng)):
        extra = {"free_spin": True, "spin_step_deg": 45.0} if k % 4 == 0 else {}
        full = CORE.evaluate_path(robot, poses, times, base, scene, mount=mount, threads=1, **extra)
        lean = CORE.evaluate_path(robot, poses, times, base, scene, mount=mount, threads=1, verdicts_only=True, **extra)
        assert [t["label"] for t in lean] == [t["label"] for t in full]
        for a, b in zip(lean, full):
            for field in ("q", "qd"):
                np.testing.assert_array_equal(a[field], b[field], err_msg=f"{case_id} seam {k} {field}")
            earlier = b["rules"] & EARLIER_RULES
            judged = earlier == 0 if (b["rules"] == 0).any() else np.ones(len(earlier), bool)
            np.testing.assert_array_equal(a["rules"][judged], b["rules"][judged], err_msg=f"{case_id} seam {k}")
            np.testing.assert_array_equal(a["rules"] & ~TORQUE_RULE, b["rules"] & ~TORQUE_RULE)
            np.testing.assert_array_equal(a["tau"][judged], b["tau"][judged], err_msg=f"{case_id} seam {k} tau")
            assert np.isnan(a["tau"][~judged]).all()
            lazy += int((~judged & np.isfinite(b["q"]).all(axis=1)).sum())
            assert a["interval"] == b["interval"] and a["feasible_fraction"] == b["feasible_fraction"]
            for figure in ("tau_mean_pct", "tau_max_pct", "tau_max_joint", "qd_mean_pct", "qd_max_pct"):
                assert a[figure] == b[figure], (case_id, k, figure)
            assert np.isnan(a["tau_dyn"]).all() and np.isfinite(b["tau_dyn"][np.isfinite(b["q"]).all(axis=1)]).all()
            flagged += int(((b["rules"] & CORE.RULES["collision"]) != 0).sum())
    assert flagged > 20, flagged  # collisions occur, so the verdict-only queries are asked
    assert lazy > 20, lazy  # and torques are left out
    for seam in case.seams[:2]:
        for camera in ("front", "free"):
            want = weldcpp.evaluate(case, "ur_like", next(iter(case.bases)), seam, camera)
            got = weldcpp.evaluate(case, "ur_like", next(iter(case.bases)), seam, camera, verdicts_only=True)
            assert got.criterion == want.criterion
            assert (got.best and got.best.label) == (want.best and want.best.label)
            # (The colliding pair named may differ: verdict-only queries ask the last
            # offending pair first, CollisionData::witness.)
            for g, w in zip(got.postures, want.postures):
                failure = [(f.rule, f.sample) if f else None for f in (g.first_failure, w.first_failure)]
                assert (g.label, failure[0], g.tau_mean_pct, g.tau_max_pct) == \
                       (w.label, failure[1], w.tau_mean_pct, w.tau_max_pct)
