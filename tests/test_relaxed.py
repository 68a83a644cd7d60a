"""Closest feasible parameters and relaxed counts (spec/welding.md, last paragraphs) on a
constructed seam that fails only because of the default drag angle: the PUMA-like arm,
0.4 m from a wall, welding a 0.1 m fillet between the floor and the wall, cannot push at
7 degrees with the camera in front or behind, and can at 12 with the camera behind. The
reported drag is checked against a brute-force scan of the drag range with every other
parameter at its default."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import weldcpp
import yaml
from weldcpp import study

ROBOT = "puma_like"
STEP = 2.5  # weldcpp.closest_feasible's default step_deg


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    source = next(p for p in weldcpp.cases.bundled() if p.name.startswith("case1_"))
    d = copy.deepcopy(yaml.safe_load(source.read_text()))
    d["id"], d["title"] = "dragtest", "A seam the default drag does not weld"
    d["scene"] = {"floor": d["scene"]["floor"],
                  "wall": {"kind": "box", "size_m": [0.01, 1.0, 0.6], "pose": {"xyz_m": [-0.005, -0.3, 0.3]}}}
    d["bases"] = {"A": {"xyz_m": [0.4, -0.3, 0.0], "rpy_deg": [0, 0, 180], "mounted_on": "floor"}}
    d["seams"] = {"1": {"surfaces": ["floor", "wall"], "segments": [
        {"kind": "line", "start_m": [0, -0.35, 0], "end_m": [0, -0.25, 0], "n1": [0, 0, 1], "n2": [1, 0, 0]}]}}
    d["criterion"] = {"number": 5, "name": "postures_per_seam", "description": "postures per seam"}
    out = tmp_path_factory.mktemp("dragtest") / "dragtest.yaml"
    out.write_text(yaml.safe_dump(d))
    return out


@pytest.fixture(scope="module")
def case(case_file):
    return weldcpp.load_case(case_file)


def feasible_at(case, camera="front", **params) -> int:
    return sum(p.feasible for p in weldcpp.evaluate(case, ROBOT, "A", "1", camera, **params).postures)


def test_fails_only_because_of_the_drag(case):
    assert feasible_at(case) == 0 and feasible_at(case, "behind") == 0
    assert feasible_at(case, "behind", drag_deg=12.0) > 0


def test_closest_drag_agrees_with_a_brute_force_scan(case):
    found = weldcpp.closest_feasible(case, ROBOT, "A", "1", "front")
    assert found is not None
    # Only the drag changes (and the camera side, asked in front, where behind is nearer).
    assert "drag_deg" in found.changed and set(found.changed) <= {"drag_deg", "camera"}
    assert found.camera in ("front", "behind")
    assert (found.tilt_deg, found.speed_cm_min, found.corner_transition_m) == (45.0, 90.0, 0.20)
    # Brute force: every drag of the range on a 0.5 degree scan, the camera kept.
    scan = {float(d): max(feasible_at(case, c, drag_deg=float(d)) for c in ("front", "behind"))
            for d in np.arange(-10.0, 15.0 + 1e-9, 0.5)}
    nearest = min((d for d, n in scan.items() if n), key=lambda d: abs(d - 7.0))
    # The search steps 2.5 degrees from the default: it reports the nearest feasible drag
    # of its grid, no nearer than the scan's and less than a step beyond it.
    assert abs(nearest - 7.0) <= abs(found.drag_deg - 7.0) < abs(nearest - 7.0) + STEP
    on_grid = [d for d in scan if abs((d - 7.0) / STEP - round((d - 7.0) / STEP)) < 1e-9]
    assert all(scan[d] == 0 for d in on_grid if abs(d - 7.0) < abs(found.drag_deg - 7.0))
    assert len(found.feasible_postures) == feasible_at(case, found.camera, drag_deg=found.drag_deg) > 0


def test_relaxed_counts_in_the_study(case_file, case):
    s = study.run_study([str(case_file)], robots=[ROBOT], cameras=["front", "behind"])
    (entry,) = s.bases
    assert entry["kept"]["postures_per_seam"] == {"1": 0}
    (x,) = s.closest
    assert x["found"] and "drag_deg" in x["changed"] and set(x["changed"]) <= {"drag_deg", "camera"}
    want = feasible_at(case, x["camera"], drag_deg=x["drag_deg"])
    assert entry["relaxed"]["postures_per_seam"] == {"1": want} and want > 0
    (summary,) = s.summary
    assert summary["compared_on"] == "relaxed" and summary["criterion_value_relaxed"] == want
    assert summary["fewest_bases_relaxed"] == ["A"] and summary["fewest_bases_kept"] is None
