"""The study's "Robustness and best placement" section (weldcpp study --placement), and
the neighbourhood figures against hand-worked grids (spec/placement.md)."""

import copy

import numpy as np
import pytest
from placement_cases import floor_seam
from weldcpp.evaluation import evaluate
from weldcpp.placement import neighbourhood as nb
from weldcpp.placement.mount import mount_of
from weldcpp.placement.study_section import add_placement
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
        {"placement", "placement_verdicts"})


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
    assert sweep["share_ur_vs_puma"] == {k: pytest.approx(c / n, abs=1e-6) for k, c in counts.items()}
    assert p["verdicts"][0]["ur_win_share"] == pytest.approx(counts["win"] / n, abs=1e-6)
    for row in p["cases"]:
        assert row["optimum"] >= row["at_base"]
    text = markdown_of(study)
    assert "## Robustness and best placement" in text and "placement_floorseam_A" in text


def study_case(path):
    from weldcpp.cases import load_case

    return load_case(path)
