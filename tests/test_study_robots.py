"""A study of N robots (issue 26): every bundled robot on cases 1 and 4, ranked, its relative
figures the ratios of the criteria recomputed here from study.json's records; the reference
and the ranking do not depend on the order the robots are given in; and the paper's two arms
keep every record they had before the study took N robots.

Oracles: the criterion values recomputed from the posture records by the spec's definitions
(test_study._independent_values), competition ranks counted here, and the digests of the
paper's arms' records written by the study at commit 8d62217 (tests/data), before this change,
restricted since issue 27 to the records' identity fields (see test_the_paper_arms_records_are_unchanged)."""

from __future__ import annotations

import hashlib
import itertools
import json
from pathlib import Path

import pytest
from test_study import _independent_values
from weldcpp import robots, study

DATA = Path(__file__).resolve().parent / "data" / "paper_record_keys_8d62217.json"


@pytest.fixture(scope="module")
def everyone():
    # A coarse free spin (30 deg candidates) keeps seven robots short; the rules are the same.
    return study.run_study(["case1", "case4"], ["all"], jobs=2, spin_step_deg=30.0, relaxed=False)


def test_every_robot_is_ranked_and_compared_with_the_reference(everyone):
    assert everyone.settings["robots"] == sorted(robots.names())
    assert everyone.settings["reference"] == "puma_like"
    values = _independent_values(everyone.records)
    for s in everyone.summary:
        mine, ref = values[s["case"], s["robot"]], values[s["case"], "puma_like"]
        assert s["criterion_value"] == pytest.approx(mine)
        assert s["reference"] == "puma_like"
        assert s["relative_pct"] == (None if ref == 0 else pytest.approx(100 * (mine / ref - 1), abs=1e-5))
        assert s["rank"] == 1 + sum(v > mine + 1e-9 for (c, _), v in values.items() if c == s["case"])
    assert [e["case"] for e in everyone.comparison] == ["case1", "case4"]
    for e in everyone.comparison:
        mine = {r: v for (c, r), v in values.items() if c == e["case"]}
        assert sorted(e["ranking"]) == sorted(robots.names())
        assert [mine[r] for r in e["ranking"]] == sorted(mine.values(), reverse=True)  # best first
        top = max(mine.values())
        assert e["winners"] == sorted(r for r, v in mine.items() if v == top and top > 0)


def test_the_reference_and_the_ranking_do_not_depend_on_the_order_given(everyone):
    backwards = study.run_study(["case1", "case4"], list(reversed(robots.names())), jobs=2, spin_step_deg=30.0,
                                relaxed=False)
    assert backwards.settings["reference"] == everyone.settings["reference"]
    assert backwards.comparison == everyone.comparison
    assert backwards.summary == everyone.summary


def test_another_reference_is_each_robots_yardstick(everyone):
    import copy

    summary = copy.deepcopy(everyone.summary)
    study.compare(summary, "ur10e")
    values = _independent_values(everyone.records)
    for s in summary:
        ref, mine = values[s["case"], "ur10e"], values[s["case"], s["robot"]]
        assert s["relative_pct"] == (None if ref == 0 else pytest.approx(100 * (mine / ref - 1), abs=1e-5))
    with pytest.raises(study.StudyError, match="reference robot 'nope' is not among the study's robots"):
        study.run_study(["case1"], ["ur_like"], cameras=["front"], relaxed=False, reference="nope")


def test_without_the_paper_reference_the_first_robot_by_name_is_it():
    s = study.run_study(["case1"], ["ur10e", "ur5e"], cameras=["front"], relaxed=False, spin_step_deg=30.0)
    assert s.settings["reference"] == "ur10e"
    assert next(x for x in s.summary if x["robot"] == "ur10e")["relative_pct"] in (0.0, None)


def test_the_paper_arms_records_are_unchanged():
    # Each robot's records depend on that robot alone: the paper's two arms, run here at the
    # study's defaults, must give the records the two-robot study gave before (8d62217).
    # Issue 27 moved the arms' centres of mass into the frames of their joints (spec/robots.md
    # "Masses", corrected): the torques change, and through the torque rule the intervals,
    # criteria, speeds over the interval and best flags may too. So only the fields no mass can
    # change are compared: which records each run writes (DATA, digests of the 8d62217
    # records' identity fields, written before the change; not the new code's output). Case 3's
    # end transition (spec/welding.md "contour") changes its path past the first pose only,
    # where the postures are labelled: its records keep their identity too.
    golden = json.loads(DATA.read_text())
    expected, fields = golden["digests"], golden["fields"]
    s = study.run_study(None, ["puma_like", "ur_like"], jobs=2, relaxed=False)
    key = lambda r: (r["case"], r["robot"])
    got = {}
    for (case, robot), recs in itertools.groupby(sorted(s.records, key=key), key=key):
        recs = sorted(({f: r[f] for f in fields} for r in recs), key=lambda r: (r["base"], r["seam"], r["camera"],
                                                                               r["posture"]))
        got[f"{case} {robot}"] = {"records": len(recs),
                                  "sha256": hashlib.sha256(json.dumps(recs, sort_keys=True).encode()).hexdigest()}
    assert got == expected
