"""Issue 30: the case schema refuses what the engine cannot do, naming the file and the
field, before any work: a drag or tilt outside the torch frame's limits, an arc below the
smallest radius, a seam over the sample cap (with the memory it would take), and a mesh
outside the case file's folder unless the user allows it. Each is checked through
`weldcpp study` (exit 2, one line, nothing written beside --out) and `weldcpp check`.
Oracles: the limits as docs/file_formats.md states them, counts and sizes by hand."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
import yaml
from cli_run import run_cli
from weldcpp.cases import bundled, load_case

CASE1 = next(p for p in bundled() if p.name.startswith("case1_"))
CASE4 = next(p for p in bundled() if p.name.startswith("case4_"))
FAST = ["--robots", "ur_like", "--cameras", "front", "--no-relaxed", "--no-plots", "--quiet", "--jobs", "1"]


def listing(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def refused(case: Path, capsys, *expected: str) -> str:
    """`study CASE --out` and `check CASE` both exit 2 with one line holding ``expected``,
    and nothing appears beside the case file (no --out, no staging folder)."""
    root = case.parent
    before = listing(root)
    for argv in (["study", str(case), *FAST, "--out", str(root / "out")],
                 ["check", str(case), "--robot", "ur_like", "--base", "A"]):
        code, out, err = run_cli(argv, capsys)
        assert code == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err, err
        assert err.startswith(f"weldcpp {argv[0]}: {case}: "), err
        for text in expected:
            assert text in err, err
        assert listing(root) == before
    return err


def case1_with(tmp_path: Path, **welding) -> Path:
    data = yaml.safe_load(CASE1.read_text())
    data["welding"].update(welding)
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


# --- the torch's angles ----------------------------------------------------------------------

@pytest.mark.parametrize(("key", "value", "expected"), [
    # Was: passed the schema; the frame's tool x (travel projected normal to the wire, of
    # length cos 90 deg = 6e-17) was rounding noise, normalised into an arbitrary spin.
    ("drag_deg", {"default": 90, "min": 0, "max": 90},
     "welding.drag_deg: range [0.0, 90.0] must lie in [-80, 80] (beyond 80 deg the wire runs along the travel"),
    ("drag_deg", {"default": -85, "min": -85, "max": 0}, "welding.drag_deg: range [-85.0, 0.0] must lie in [-80, 80]"),
    ("tilt_deg", {"default": 2, "min": 1, "max": 50},
     "welding.tilt_deg: range [1.0, 50.0] must lie in [5, 90] (below 5 deg the wire grazes surface 1)"),
])
def test_torch_angles_outside_the_frame_limits_are_refused(tmp_path, capsys, key, value, expected):
    refused(case1_with(tmp_path, **{key: value}), capsys, "invalid case file", expected)


def test_the_limits_themselves_load(tmp_path):
    case = load_case(case1_with(tmp_path, drag_deg={"default": 0, "min": -80, "max": 80},
                                tilt_deg={"default": 45, "min": 5, "max": 90}))
    assert case.params(drag_deg=80, tilt_deg=5).drag_deg == 80


# --- arcs --------------------------------------------------------------------------------------

def test_an_arc_below_the_smallest_radius_is_refused(tmp_path, capsys):
    """Case 4's quarter 1.1 shrunk to a radius of 1e-9 m about its centre."""
    data = yaml.safe_load(CASE4.read_text())
    seg = data["seams"]["1.1"]["segments"][0]
    assert seg["kind"] == "arc"
    seg["center_m"] = [0, 0, 0.3]
    seg["start_m"] = [0, 0, 0.3 - 1e-9]
    (tmp_path / "meshes").mkdir()
    shutil.copy(CASE4.parent / "meshes" / "case4_tube.stl", tmp_path / "meshes")
    case = tmp_path / "c.yaml"
    case.write_text(yaml.safe_dump(data, sort_keys=False))
    refused(case, capsys, "seams.1.1.segments[0]: arc radius |start_m - center_m| = 1e-09 m: expected at least 0.001 m")


# --- the sample cap ----------------------------------------------------------------------------

def test_a_seam_over_the_sample_cap_is_refused_with_its_memory(tmp_path, capsys):
    """Was: case 1's 1.2 m seam at max_step_m = 1e-6 (1,200,001 samples) passed, and took
    80 s and 5.6 GB. By hand: 1.2 / 1e-6 = 1.2e6 samples at 4.7 kB: about 5.6 GB."""
    refused(case1_with(tmp_path, max_step_m=1e-6), capsys,
            "seams.1: 1.2 m at welding.max_step_m = 1e-06 m needs more than 200000 path samples (the cap; about 5.6 GB "
            "to evaluate, 4.7 kB a sample); raise welding.max_step_m or split the seam")


def test_a_seam_under_the_cap_loads(tmp_path):
    case = load_case(case1_with(tmp_path, max_step_m=1.2 / 150_000))  # 150,001 samples by hand
    assert case.seam("1").length == pytest.approx(1.2)


# --- mesh paths --------------------------------------------------------------------------------

def case4_at(folder: Path, mesh: str) -> Path:
    data = yaml.safe_load(CASE4.read_text())
    data["scene"]["tube"]["path"] = mesh
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "c.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize("where", ["absolute", "parent", "symlink"])
def test_a_mesh_outside_the_case_folder_is_refused_unless_allowed(tmp_path, capsys, monkeypatch, where):
    monkeypatch.delenv("WELDCPP_ALLOW_OUTSIDE_MESHES", raising=False)
    bundled_mesh = CASE4.parent / "meshes" / "case4_tube.stl"
    shutil.copy(bundled_mesh, tmp_path / "tube.stl")
    folder = tmp_path / "job"
    if where == "absolute":
        case = case4_at(folder, str(bundled_mesh))
    elif where == "parent":
        case = case4_at(folder, "../tube.stl")
    else:  # a link in the folder to a file outside it: resolved, it leaves
        folder.mkdir()
        os.symlink(tmp_path / "tube.stl", folder / "tube.stl")
        case = case4_at(folder, "tube.stl")
    refused(case, capsys, "scene.tube.path: mesh file", "is outside the case file's folder",
            "allow it with --allow-outside-meshes")
    # Allowed by the user: the same file loads and runs, and the switch ends with the command.
    code, _, err = run_cli(["check", str(case), "--robot", "ur_like", "--base", "A", "--seam", "1.1",
                        "--allow-outside-meshes"], capsys)
    assert code in (0, 1) and "Traceback" not in err, err
    assert "WELDCPP_ALLOW_OUTSIDE_MESHES" not in os.environ


def test_a_mesh_in_the_case_folder_or_below_loads(tmp_path, monkeypatch):
    monkeypatch.delenv("WELDCPP_ALLOW_OUTSIDE_MESHES", raising=False)
    (tmp_path / "meshes" / "deep").mkdir(parents=True)
    shutil.copy(CASE4.parent / "meshes" / "case4_tube.stl", tmp_path / "meshes" / "deep" / "tube.stl")
    case = load_case(case4_at(tmp_path, "meshes/deep/../deep/tube.stl"))
    assert case.scene_objects["tube"].path == tmp_path / "meshes" / "deep" / "tube.stl"
    for path in bundled():  # the bundled cases keep their meshes beside them
        load_case(path)
