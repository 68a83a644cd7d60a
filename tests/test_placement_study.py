"""The study's "Robustness and best placement" section (weldcpp study --placement), and
the neighbourhood figures against hand-worked grids (spec/placement.md)."""

import copy
import json

import numpy as np
import pytest
from placement_cases import floor_seam
from weldcpp.evaluation import evaluate
from weldcpp.placement import neighbourhood as nb
from weldcpp.placement.mount import mount_of
from weldcpp.placement.report import record
from weldcpp.placement.study_section import add_placement, case_rows, ranking_table
from weldcpp.placement.sweep import sweep
from weldcpp.report import markdown, study_tables
from weldcpp.study import run_study
from weldcpp.tables import all_tables


def test_fragile_cells_by_hand():
    v = np.array([[1.0, 1.0, 1.0],
                  [1.0, 1.0, 0.75],
                  [0.0, 1.2, 1.0]])
    # (1,2): 0.75 -> 1.0 is +33 % of 0.75: fragile; its neighbours at 1.0 change by exactly
    # 25 % of theirs: not "more than"; (2,0) 0 -> 1: fragile, and its neighbours (1,0), (2,1)
    # fall to 0; (1,1) changes by 25 % at most.
    expected = np.array([[False, False, False],
                         [True, False, True],
                         [True, True, False]])
    np.testing.assert_array_equal(nb.fragile_cells(v), expected)
    assert nb.summary(v, (1, 1)) == {"at_base": 1.0, "median": 1.0, "p10": pytest.approx(0.6),
                                     "p90": pytest.approx(1.04), "fragile": False}


def test_placement_value_aggregates_as_the_study():
    r = lambda labels, value=1.0: {"value": value, "reason": None, "feasible_postures": labels}
    tasks = {("1.1", "front"): r(["a"]), ("1.1", "behind"): r(["b"]), ("1.2", "front"): r([], 0.0),
             ("1.2", "behind"): r(["a"])}
    assert nb.placement_value("feasible_quarters", tasks) == (2.0, None)
    assert nb.placement_value("postures_per_seam", tasks) == (3.0, None)  # {a, b} + {a}
    assert nb.placement_value("max_weldable_height", {("1", "front"): r([], 0.3), ("1", "behind"): r([], 0.5)}) \
        == (0.5, None)
    base = {"value": 0.0, "reason": "base", "feasible_postures": []}
    assert nb.placement_value("feasible_quarters", {("1.1", "front"): base}) == (0.0, "base")


def test_tube_grid_is_30_degrees_around():
    u, v = nb.axes("tube")
    assert len(u) == len(v) == 9 and u[-1] == pytest.approx(0.2) and v[0] == pytest.approx(-30.0)


@pytest.fixture(scope="module")
def placed(tmp_path_factory):
    path = floor_seam(tmp_path_factory.mktemp("study"))
    study = run_study([path], relaxed=False)
    plain = copy.deepcopy(study)
    add_placement(study, jobs=0, span_m=0.1, step_m=0.05)
    return path, plain, study


def test_the_default_study_has_no_placement_section(placed):
    _, plain, _ = placed
    assert "placement" not in plain.to_json()
    assert "Robustness" not in markdown_of(plain)
    assert {t.name for tabs in all_tables(plain.to_json()).values() for t in tabs}.isdisjoint(
        {"placement", "placement_verdicts", "placement_ranking"})


def markdown_of(study):
    return markdown(study, study_tables(study.to_json()), [])


def test_the_share_equals_a_direct_comparison(placed):
    # The oracle: both robots evaluated directly (weldcpp.evaluate, no tasks, no store) on the
    # same placements, the camera kept (the better of front and behind).
    path, _, study = placed
    p = study.placement
    sweep = p["sweeps"][0]
    mount = mount_of(study_case(path), "A", "puma_like")
    counts = {"win": 0, "tie": 0, "loss": 0}
    for u in sweep["u"]:
        for v in sweep["v"]:
            val = {r: max(any(x.feasible for x in evaluate(path, r, "A", "1", cam, base_pose=mount.pose(u, v)).postures)
                          for cam in ("front", "behind")) for r in ("ur_like", "puma_like")}
            counts[nb.verdict(float(val["ur_like"]), float(val["puma_like"]))] += 1
    n = len(sweep["u"]) * len(sweep["v"])
    assert sweep["reference"] == "puma_like"
    assert sweep["share"]["ur_like"] == {k: pytest.approx(c / n, abs=1e-6) for k, c in counts.items()}
    ur, = (v for v in p["verdicts"] if v["robot"] == "ur_like")
    # Every robot of the study swept and optimised, each but the reference judged against it.
    assert [(r["case"], r["robot"]) for r in p["cases"]] == [("floorseam", r) for r in study.settings["robots"]]
    assert [v["robot"] for v in p["verdicts"]] == ["ur_like", "wrist_offset"]
    rank, = p["ranking"]
    assert sorted(rank["optimum"]["ranking"]) == sorted(study.settings["robots"])
    assert ur["reference"] == "puma_like" and ur["win_share"] == pytest.approx(counts["win"] / n, abs=1e-6)
    for row in p["cases"]:
        assert row["optimum"] >= row["at_base"]
    text = markdown_of(study)
    assert "## Robustness and best placement" in text and "placement_floorseam_A" in text


def study_case(path):
    from weldcpp.cases import load_case

    return load_case(path)


# --- N robots: each against the reference, ranked (issue: real robots at their optima) --------

THREE = ("puma_like", "ur_like", "wrist_offset")


@pytest.fixture(scope="module")
def three(tmp_path_factory):
    # The base 0.3 m from the seam: every verdict occurs (some placements won, tied, lost).
    path = floor_seam(tmp_path_factory.mktemp("three"), base_x=-0.3)
    return sweep(path, "A", THREE, span_m=0.1, step_m=0.05, jobs=0, optimise=THREE, budget=8)


def test_each_robot_against_the_reference_on_its_value_grid(three):
    assert three.reference == "puma_like" and set(three.verdicts) == set(three.share) == {"ur_like", "wrist_offset"}
    ref = three.robots["puma_like"].values
    for robot in ("ur_like", "wrist_offset"):
        d = three.robots[robot].values - ref
        expected = {"win": np.mean(d > nb.TIE), "tie": np.mean(np.abs(d) <= nb.TIE), "loss": np.mean(d < -nb.TIE)}
        assert three.share[robot] == pytest.approx(expected)
        c = three.centre
        assert three.verdicts[robot]["at_base"] == nb.verdict(three.robots[robot].values[c], ref[c])
        assert three.verdicts[robot]["optimum"] == nb.verdict(three.robots[robot].optimum_rechecked,
                                                              three.robots["puma_like"].optimum_rechecked)
    assert {k for sh in three.share.values() for k, x in sh.items() if x > 0} == {"win", "tie", "loss"}


def test_the_ranking_at_the_optimum_is_that_of_the_optimum_values(three):
    rows, verdicts, ranking = case_rows("floorseam", [three], "puma_like")
    assert [r["robot"] for r in rows] == list(THREE)
    assert [(v["robot"], v["reference"]) for v in verdicts] == [("ur_like", "puma_like"), ("wrist_offset", "puma_like")]
    for what, value in (("optimum", lambda r: r.optimum_rechecked), ("at_base", lambda r: r.figures["at_base"])):
        vals = np.array([value(three.robots[r]) for r in THREE])
        expected = 1 + (vals[None, :] > vals[:, None]).sum(axis=1)  # competition ranks, higher first
        got = ranking[what]
        assert got["ranks"] == dict(zip(THREE, expected.tolist()))
        assert got["ranking"] == sorted(THREE, key=lambda r: (got["ranks"][r], r))
        assert got["winners"] == [r for r, k in zip(THREE, expected) if k == 1 and vals.max() > 0]
    t = ranking_table([ranking])
    assert t.name == "placement_ranking" and "wrist_offset_optimum" in t.columns and len(t.rows) == 1


def test_one_robot_or_an_absent_reference_has_no_verdicts(three, tmp_path):
    path = floor_seam(tmp_path)
    for robots, reference in ((("ur_like",), None), (("ur_like", "wrist_offset"), "puma_like")):
        s = sweep(path, "A", robots, reference=reference, span_m=0.0, jobs=0)
        assert s.verdicts == {} and s.share == {} and record(s)["verdicts"] is None
    s = sweep(path, "A", ("ur_like", "wrist_offset"), reference="wrist_offset", span_m=0.0, jobs=0)
    assert set(s.verdicts) == {"ur_like"} and record(s)["reference"] == "wrist_offset"


def test_place_evaluates_the_robot_asked_for_and_compare_adds_one(tmp_path, capsys):
    # Was: place evaluated both of the paper's arms whatever --robot, and printed one.
    from weldcpp.cli import main
    from weldcpp.result_store import FILENAME, ResultStore

    path = floor_seam(tmp_path)
    argv = ["place", path, "--robot", "ur_like", "--base", "A", "--span-m", "0.05", "--jobs", "0", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "one")]) == 0
    data = json.loads((tmp_path / "one" / "placement_floorseam_A.json").read_text())
    assert list(data["robots"]) == ["ur_like"] and data["verdicts"] is None
    with ResultStore(tmp_path / "one" / FILENAME) as store:
        assert len(store) == 9  # 3 x 3 placements of ur_like, one seam, one camera
    out = capsys.readouterr().out
    assert "puma_like" not in out and "9 tasks evaluated" in out
    assert main([*argv, "--compare", "puma_like", "--out", str(tmp_path / "two")]) == 0
    data = json.loads((tmp_path / "two" / "placement_floorseam_A.json").read_text())
    assert sorted(data["robots"]) == ["puma_like", "ur_like"] and data["reference"] == "puma_like"
    assert set(data["verdicts"]) == set(data["share"]) == {"ur_like"}
    out = capsys.readouterr().out
    assert "ur_like vs puma_like" in out and "| ur_like | puma_like |" in out
    assert main([*argv, "--compare", "ur_like", "--out", str(tmp_path / "self")]) == 2
    assert "--compare ur_like: is --robot itself" in capsys.readouterr().err
