"""The screening evaluation (``whole_seam=True``, weldcpp.closest's candidates) against the
full one on the same path: a screen follows each posture from the first sample to its first
failure of rules 1, 2, 3 or 5, solving the IK only as far as some posture gets (issue 11).
Up to that failure it must see what the full evaluation sees (the same joint angles, the
same rules), so that "some posture welds the whole seam" is the full evaluation's answer.

The paths are the cases' criterion seams at random tilts, drags and cameras, from every
base: most postures of the closest-parameter search's candidates fail at the first sample,
some far along the seam, some weld it whole."""

from __future__ import annotations

import numpy as np
import pytest
import weldcpp
from weldcpp import closest, evaluation, study
from weldcpp.evaluation import bundled_robot, scene_of

CORE = weldcpp._core
STOP = np.uint8(CORE.RULES["reach"] | CORE.RULES["collision"] | CORE.RULES["singularity"] | CORE.RULES["torque"])
SPEED = np.uint8(CORE.RULES["speed"])
REACH = np.uint8(CORE.RULES["reach"])


def _first(rules: np.ndarray) -> int | None:
    bad = np.flatnonzero(rules & STOP)
    return int(bad[0]) if bad.size else None


@pytest.mark.parametrize("threads", [1, 3])
def test_a_screen_sees_what_the_full_evaluation_sees_up_to_each_first_failure(threads):
    checked = {"whole": 0, "at 0": 0, "later": 0}
    for case_id, k in ((c, k) for c in ("case1", "case3", "case4", "case5") for k in range(12)):
        rng = np.random.default_rng([sum(map(ord, case_id)), k])
        case = study.load_case_cached(study.case_ids()[case_id])
        w = case.welding
        seam = study.criterion_seams(case)[k % len(study.criterion_seams(case))]
        base = list(case.bases.values())[k % len(case.bases)]
        robot = bundled_robot(("puma_like", "ur_like")[k % 2], "contact_tip")
        path = case.path(seam, camera=("front", "behind")[k // 2 % 2],
                         tilt_deg=float(rng.uniform(w.tilt_deg.min, w.tilt_deg.max)),
                         drag_deg=float(rng.uniform(w.drag_deg.min, w.drag_deg.max)))
        args = (robot, path.contact_tips, path.times, base.pose, scene_of(case))
        kw = {"mount": base.mounted_on, "threads": threads, "spin_objective": "lowest_speed_ratio"}
        screen = CORE.evaluate_path(*args, whole_seam=True, verdicts_only=True, **kw)
        full = CORE.evaluate_path(*args, **kw)
        reachable = np.isfinite(full[0]["q"][0]).all() if full else False
        if not reachable:  # the full evaluation seeds elsewhere: a screen has no posture then
            assert screen == []
            continue
        assert [s["label"] for s in screen] == [f["label"] for f in full]
        for s, f in zip(screen, full):
            first = _first(f["rules"])
            end = len(path.s) if first is None else first + 1
            assert _first(s["rules"]) == first, f"{case_id} seam {seam} base {base.name}: {s['label']}"
            # At a failure of rule 1 (no solution, or a jump) the screen keeps no angles.
            kept = end if first is None or not f["rules"][first] & REACH else first
            np.testing.assert_array_equal(s["q"][:kept], f["q"][:kept])
            # The rules before the failure, speed aside (a screen's speeds end at its
            # failure); at it, some of the full evaluation's (a screen checks nothing more
            # at a sample where rule 1 fails).
            np.testing.assert_array_equal(s["rules"][:kept] & ~SPEED, f["rules"][:kept] & ~SPEED)
            if first is not None:
                at = s["rules"][first] & STOP
                assert at and not at & ~f["rules"][first], (s["rules"][first], f["rules"][first])
            assert (s["rules"][end:] & STOP).all()  # every later sample flagged
            checked["whole" if first is None else "at 0" if first == 0 else "later"] += 1
    assert all(checked.values()), checked  # every kind of screen was tried


def test_starts_feasible_is_the_first_sample_of_the_full_evaluation_and_a_screens_necessary_condition():
    """weldcpp.evaluation.starts_feasible (one sample, asked before each screen by
    weldcpp.closest): with a kept camera, exactly whether some posture of the full
    evaluation keeps rules 1, 2, 3 and 5 at the first sample (its postures start there when
    it is reachable); with any camera, False only where no posture of the screen keeps
    them on the whole seam."""
    seen = {"starts": 0, "fails at once": 0, "free": 0}
    for case_id, k in ((c, k) for c in ("case1", "case3", "case4", "case5") for k in range(10)):
        rng = np.random.default_rng([sum(map(ord, case_id)), k, 7])
        case = study.load_case_cached(study.case_ids()[case_id])
        w = case.welding
        seam = study.criterion_seams(case)[k % len(study.criterion_seams(case))]
        base = list(case.bases)[k % len(case.bases)]
        robot = ("puma_like", "ur_like")[k % 2]
        camera = ("front", "behind", "free")[k % 3]
        params = {"tilt_deg": float(rng.uniform(w.tilt_deg.min, w.tilt_deg.max)),
                  "drag_deg": float(rng.uniform(w.drag_deg.min, w.drag_deg.max))}
        kw = {"threads": 1, "spin_objective": "lowest_speed_ratio"}
        starts = evaluation.starts_feasible(case, robot, base, seam, camera, **kw, **params)
        screen = evaluation.evaluate(case, robot, base, seam, camera, whole_seam=True, verdicts_only=True,
                                     **kw, **params)
        if any(not (p.rules & ~SPEED).any() for p in screen.postures):
            assert starts, f"{case_id} {robot} {base} {seam} {camera} {params}"
        if camera != "free":
            full = evaluation.evaluate(case, robot, base, seam, camera, **kw, **params)
            reachable = bool(full.postures) and np.isfinite(full.postures[0].q[0]).all()
            first_ok = reachable and any(not (p.rules[0] & ~SPEED) for p in full.postures)
            assert starts == first_ok, f"{case_id} {robot} {base} {seam} {camera} {params}"
        seen["free" if camera == "free" else "starts" if starts else "fails at once"] += 1
    assert all(seen.values()), seen


def test_the_closest_parameter_search_is_unchanged_by_its_first_sample_test(monkeypatch):
    """weldcpp.closest with starts_feasible against the same search screening every
    candidate in full: the same parameters, distance and postures, for targets of the
    default study that no default welds (cases 3, 4 and 5; the searches find drag, tilt and camera
    changes for four of them, a free spin among them, and exhaust the grid for the others)."""
    targets = [("case3", "ur_like", "D", "1", "front"), ("case3", "puma_like", "A", "1", "front"),
               ("case4", "puma_like", "A", "1.1", "front"), ("case4", "puma_like", "A", "1.2", "front"),
               ("case5", "puma_like", "A", "1", "front"), ("case5", "puma_like", "B", "1", "front"),
               ("case5", "ur_like", "C", "1", "front"), ("case3", "ur_like", "B", "1", "behind")]
    asked = []

    def answers():
        out = []
        for case_id, robot, base, seam, camera in targets:
            r = closest.closest_feasible(case_id, robot, base, seam, camera, threads=1)
            out.append(None if r is None else (r.camera, r.tilt_deg, r.drag_deg, r.speed_cm_min,
                                               r.corner_transition_m, r.distance, r.feasible_postures))
        return out

    real = closest.starts_feasible
    monkeypatch.setattr(closest, "starts_feasible", lambda *a, **k: asked.append(real(*a, **k)) or asked[-1])
    fast = answers()
    monkeypatch.setattr(closest, "starts_feasible", lambda *a, **k: True)
    plain = answers()
    assert fast == plain
    assert sum(a is not None for a in fast) >= 4  # found: front, behind and free answers among them
    assert asked.count(False) > 20 and asked.count(True) > 0, (asked.count(False), asked.count(True))
