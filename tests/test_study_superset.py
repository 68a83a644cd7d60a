"""Properties of the default study (every case, robot, base, seam and camera, the free spin
at its default 10 degrees), recomputed here from the posture records (spec/welding.md,
"Posture ranking and the free spin"):
- free spin is a superset of the kept-camera options: on every (case, robot, base, seam)
  the free run's criterion and feasible fraction are at least those of front and behind;
- when no posture completes a seam, the best posture has the highest feasible fraction
  (criteria 1 and 2 measure the longest feasible part: there the criterion ranks first)."""

from __future__ import annotations

import pytest
from weldcpp import study

TOL = 1e-9


@pytest.fixture(scope="module")
def default_study():
    return study.run_study(jobs=2, relaxed=False)


def _by_run(records):
    out = {}
    for r in records:
        out.setdefault((r["case"], r["robot"], r["base"], r["seam"], r["camera"]), []).append(r)
    return out


def test_free_spin_is_never_worse_than_a_kept_camera(default_study):
    runs = {(r["case"], r["robot"], r["base"], r["seam"], r["camera"]): r for r in default_study.runs}
    records = _by_run(default_study.records)
    keys = {k[:4] for k in runs}
    assert len(keys) == 93  # 3 robots (the paper's morphologies) x (1 + 1 + 4 x 3 + 2 x 4 + 3 x 3) (case, base, seam)
    worse = []
    for k in sorted(keys):
        free, kept = runs[k + ("free",)], [runs[k + (c,)] for c in ("front", "behind")]
        if free["value"] < max(r["value"] for r in kept) - TOL:
            worse.append((k, "criterion", free["value"], [r["value"] for r in kept]))
        def fraction(cam, k=k):
            return max((r["feasible_fraction"] for r in records.get(k + (cam,), [])), default=0.0)
        if fraction("free") < max(fraction("front"), fraction("behind")) - TOL:
            worse.append((k, "feasible fraction", fraction("free"), fraction("front"), fraction("behind")))
    assert not worse


def test_best_posture_of_an_uncompleted_seam_has_the_highest_feasible_fraction(default_study):
    checked = 0
    for key, recs in _by_run(default_study.records).items():
        if any(r["feasible"] for r in recs):
            continue
        (best,) = [r for r in recs if r["best"]]
        if best["criterion"] in ("max_weldable_height", "max_weldable_length"):
            recs = [r for r in recs if abs(r["criterion_value"] - best["criterion_value"]) <= TOL]
            assert best["criterion_value"] >= max(r["criterion_value"] for r in recs) - TOL
        assert best["feasible_fraction"] == max(r["feasible_fraction"] for r in recs), key
        checked += 1
    assert checked > 20  # the default study has many seams that no posture completes
