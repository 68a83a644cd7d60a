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
from weldcpp import study
from weldcpp.evaluation import _bundled_robot, _scene_of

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
        case = study._load(study.case_ids()[case_id])
        w = case.welding
        seam = study.criterion_seams(case)[k % len(study.criterion_seams(case))]
        base = list(case.bases.values())[k % len(case.bases)]
        robot = _bundled_robot(("puma_like", "ur_like")[k % 2], "contact_tip")
        path = case.path(seam, camera=("front", "behind")[k // 2 % 2],
                         tilt_deg=float(rng.uniform(w.tilt_deg.min, w.tilt_deg.max)),
                         drag_deg=float(rng.uniform(w.drag_deg.min, w.drag_deg.max)))
        args = (robot, path.contact_tips, path.times, base.pose, _scene_of(case))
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
