"""The study's aggregation (weldcpp.study) against values recomputed here from the posture
records alone, by the spec's definitions (spec/welding.md "Criteria of the application
cases"): never from the study's own tables."""

from __future__ import annotations

import itertools

import pytest
import weldcpp
from weldcpp import study

KEPT, ALL = ("front", "behind"), ("front", "behind", "free")


@pytest.fixture(scope="module")
def small():
    # Case 1 (a single-seam criterion) and case 4 (quarters), the default robots (the
    # paper's three morphologies), every base, seam and camera; a coarse free spin (30 deg
    # candidates) keeps it short.
    return study.run_study(["case1", "case4"], jobs=1, spin_step_deg=30.0, relaxed=False)


def test_relative_pct_is_the_ratio_minus_one_in_percent():
    assert study.relative_pct(1.2, 1.0) == pytest.approx(20.0)
    assert study.relative_pct(0.5, 2.0) == pytest.approx(-75.0)
    assert study.relative_pct(3.0, 0.0) is None  # no ratio
    assert study.relative_pct(None, 1.0) is None


@pytest.mark.parametrize("case, seams", [("case1", ["1"]), ("case2", ["1"]), ("case3", ["1"]),
                                         ("case4", ["1.1", "1.2", "1.3", "1.4"]), ("case5", ["1", "2", "3"])])
def test_criterion_seams(case, seams):
    # spec/cases.md: case 3's criterion is at the contour (the whole trajectory "1"); case
    # 5's seams are each a pass of their own (no chained "U": the snipes interrupt it).
    assert study.criterion_seams(study.load_case_cached(str(study.resolve_case(case)))) == seams


def test_every_run_and_posture_is_recorded(small):
    expected = {(c, r, b, s, cam) for c, bases, seams in (("case1", "A", ["1"]),
                                                          ("case4", "AB", ["1.1", "1.2", "1.3", "1.4"]))
                for r in ("puma_like", "ur_like", "wrist_offset") for b in bases for s in seams for cam in ALL}
    assert {(x["case"], x["robot"], x["base"], x["seam"], x["camera"]) for x in small.runs} == expected
    # One record per posture the engine tracks, with its verdict.
    res = weldcpp.evaluate("case4", "ur_like", "B", "1.2", "behind")
    mine = [x for x in small.records if (x["case"], x["robot"], x["base"], x["seam"], x["camera"])
            == ("case4", "ur_like", "B", "1.2", "behind")]
    assert sorted((x["posture"], x["feasible"]) for x in mine) == sorted((p.label, p.feasible) for p in res.postures)
    assert sum(x["best"] for x in mine) == (1 if res.postures else 0)


def _independent_values(records):
    """Per (case, robot): the criterion value (camera kept) recomputed from the records."""
    out = {}
    for (case, robot), recs in itertools.groupby(sorted(records, key=lambda x: (x["case"], x["robot"])),
                                                 key=lambda x: (x["case"], x["robot"])):
        recs = [x for x in recs if x["camera"] in KEPT]
        if case == "case1":  # criterion 1: h of the best posture over bases and kept cameras
            out[case, robot] = max(x["criterion_value"] for x in recs)
        else:  # criterion 4: quarters with a feasible posture, from the best base
            out[case, robot] = max(len({x["seam"] for x in recs if x["base"] == b and x["feasible"]})
                                   for b in {x["base"] for x in recs})
    return out


def test_relative_pct_recomputed_from_records(small):
    values = _independent_values(small.records)
    assert small.settings["reference"] == "puma_like"
    for s in small.summary:  # each robot against the reference, the PUMA-like arm
        assert s["criterion_value"] == pytest.approx(values[s["case"], s["robot"]])
        ref, mine = values[s["case"], "puma_like"], values[s["case"], s["robot"]]
        if ref == 0:
            assert s["relative_pct"] is None
        else:
            assert s["relative_pct"] == pytest.approx(100 * (mine / ref - 1), abs=1e-5)
        # Its rank: one more than the robots with a larger value (ties share a rank).
        others = [v for (c, r), v in values.items() if c == s["case"]]
        assert s["rank"] == 1 + sum(v > values[s["case"], s["robot"]] + 1e-9 for v in others)
    for e in small.comparison:  # the winners and their margin over the runner-up
        mine = {r: v for (c, r), v in values.items() if c == e["case"]}
        top = max(mine.values())
        assert set(e["winners"]) == ({r for r, v in mine.items() if v == pytest.approx(top)} if top > 0 else set())
        below = [v for v in mine.values() if v < top - 1e-9]
        if below and max(below) > 0:
            assert e["margin_pct"] == pytest.approx(100 * (top / max(below) - 1), abs=1e-5)
    # The case-1 height is the engine's h = dz / L_arm over the longest feasible part.
    best = next(s for s in small.summary if s["case"] == "case1" and s["robot"] == "ur_like")
    res = weldcpp.evaluate("case1", "ur_like", best["best_base"], "1", best["best_camera"])
    p = next(p for p in res.postures if p.label == best["best_posture"])
    z = res.path.poses[:, 2, 3]
    assert best["criterion_value"] == pytest.approx((z[p.interval[1]] - z[p.interval[0]]) / 0.735, abs=1e-5)


def _fake(case_id, runs):
    """Runs and records for aggregate(): {(base, seam, camera): [feasible labels]} with
    two postures per run."""
    rr, recs = [], []
    for (base, seam, cam), feasible in runs.items():
        rr.append({"case": case_id, "robot": "ur_like", "base": base, "seam": seam, "camera": cam,
                   "criterion": "", "value": float(bool(feasible)), "unit": "feasible", "similar": 0,
                   "best_posture": "P1"})
        for label in ("P1", "P2"):
            recs.append({"base": base, "seam": seam, "camera": cam, "posture": label, "feasible": label in feasible,
                         "best": label == "P1", "tau_mean_pct": 1.0, "qd_mean_pct": 1.0})
    return rr, recs


def test_case5_one_base_or_the_fewest_bases():
    case = study.load_case_cached(str(study.resolve_case("case5")))
    # A does seams 1 and 2 (2 is done only with the camera behind), B does 3 only with a
    # free spin, C nothing.
    runs = {(b, s, c): [] for b in "ABC" for s in ("1", "2", "3") for c in ALL}
    runs["A", "1", "front"] = ["P1", "P2"]
    runs["A", "2", "behind"] = ["P2"]
    runs["B", "3", "free"] = ["P1"]
    runs["B", "3", "front"] = []
    bases, summary = study.aggregate(case, "ur_like", *_fake("case5", runs))
    by = {e["base"]: e for e in bases}
    assert by["A"]["kept"]["postures_per_seam"] == {"1": 2, "2": 1, "3": 0}
    assert by["B"]["kept"]["postures_per_seam"] == {"1": 0, "2": 0, "3": 0}
    assert by["B"]["free"]["postures_per_seam"] == {"1": 0, "2": 0, "3": 1}
    assert summary["best_base"] == "A" and summary["criterion_value"] == 3.0
    assert summary["one_base_does_all_kept"] == [] and summary["fewest_bases_kept"] is None
    assert summary["fewest_bases_free"] == ["A", "B"]


def test_case4_quarters_with_and_without_the_camera():
    case = study.load_case_cached(str(study.resolve_case("case4")))
    runs = {(b, s, c): [] for b in "AB" for s in ("1.1", "1.2", "1.3", "1.4") for c in ALL}
    runs["A", "1.1", "front"] = ["P1"]
    runs["A", "1.2", "free"] = ["P2"]
    runs["B", "1.2", "behind"] = ["P1"]
    runs["B", "1.4", "behind"] = ["P2"]
    bases, summary = study.aggregate(case, "ur_like", *_fake("case4", runs))
    by = {e["base"]: e for e in bases}
    assert (by["A"]["kept"]["value"], by["A"]["free"]["value"]) == (1.0, 2.0)
    assert (by["B"]["kept"]["value"], by["B"]["free"]["value"]) == (2.0, 2.0)
    assert summary["best_base"] == "B" and summary["criterion_value"] == 2.0
    assert summary["criterion_value_free"] == 2.0


def test_bad_names_raise_one_line():
    for kw in ({"cases": ["case9"]}, {"robots": ["scara"]}, {"cases": ["case1"], "bases": ["Z"]},
               {"cases": ["case1"], "seams": ["9"]}, {"cameras": ["above"]}):
        with pytest.raises(study.StudyError) as e:
            study.plan(**kw)
        assert "\n" not in str(e.value) and "unknown" in str(e.value)


def test_closest_parameters_and_relaxed_counts_where_the_defaults_fail(small, monkeypatch):
    import copy
    from types import SimpleNamespace

    from weldcpp import tables
    from weldcpp.study import relaxed

    s = copy.deepcopy(small)
    # Criterion 1 measures the longest feasible part: no search. Criterion 4: every base's
    # quarters that no posture welds with a kept camera, recounted from the records.
    expected, done = set(), {}
    for robot, base in itertools.product(("puma_like", "ur_like", "wrist_offset"), "AB"):
        done[robot, base] = {r["seam"] for r in s.records if (r["case"], r["robot"], r["base"]) == ("case4", robot, base)
                             and r["feasible"] and r["camera"] in KEPT}
        expected |= {("case4", robot, base, q) for q in ("1.1", "1.2", "1.3", "1.4") if q not in done[robot, base]}
    assert {(case, robot, base, seam) for _, case, robot, _, base, seam in relaxed.targets(s)} == expected

    def fake(case, robot, base, seam, camera, threads=0):  # 1.1 is welded by two postures, behind
        if seam != "1.1":
            return None
        return SimpleNamespace(camera="behind", tilt_deg=42.5, drag_deg=7.0, speed_cm_min=90.0, corner_transition_m=0.2,
                               end_transition_m=0.2,
                               changed=("camera", "tilt_deg"), distance=0.25, feasible_postures=["S+E-W+", "S-E+W-"],
                               result=SimpleNamespace(criterion=SimpleNamespace(value=1.0)))
    monkeypatch.setattr(relaxed, "closest_feasible", fake)
    found = relaxed.add_relaxed(s)
    study.compare(s.summary, s.settings["reference"])
    assert len(found) == len(expected) == len(s.closest)
    rows = tables.closest_table(s.to_json()).rows
    assert sorted((r[1], r[2], r[3], r[4]) for r in rows) == sorted((rb, b, q, q == "1.1") for _, rb, b, q in expected)
    # Columns: tables.CLOSEST_COLUMNS (end_transition_m after corner_transition_m).
    assert all(r[6] == 42.5 and r[11] == ["camera", "tilt_deg"] for r in rows if r[4])
    # Relaxed quarters: those done with the defaults, plus 1.1 wherever it was missing.
    for e in s.bases:
        if e["case"] != "case4":
            continue
        want = done[e["robot"], e["base"]] | {"1.1"}
        assert set(e["relaxed"]["seams_done"]) == want and e["relaxed"]["value"] == len(want)
    for summ in (x for x in s.summary if x["case"] == "case4"):
        assert summ["compared_on"] == "defaults"
        assert summ["criterion_value_relaxed"] == max(len(done[summ["robot"], b] | {"1.1"}) for b in "AB")



def test_progress_reaches_the_number_of_runs():
    # Issue 28: run_study zips the plan with the results, so a progress call placed after
    # the yield is never made for the last run and the bar stopped at N-1/N. Case 1 has one
    # base and one seam: with two cameras, one robot, that is 2 runs.
    calls = []
    study.run_study(["case1"], ["ur_like"], cameras=["front", "behind"], spin_step_deg=30.0, relaxed=False,
                    progress=calls.append)
    assert sum(calls) == 2
