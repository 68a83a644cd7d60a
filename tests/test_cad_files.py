"""Issue 29: `weldcpp seams` on good and bad STEP files, and the case file it writes.

Bad files get one line on stderr and exit 2, never a traceback: a truncated file, one that
is no STEP, an empty assembly, a file of surfaces only, a missing file. A single solid has
no seam (a message, exit 0). The case file written loads, its seams equal the candidates
(within the 1e-7 m its numbers are rounded to), and a placement run on it gives a verdict."""

from __future__ import annotations

import json

import numpy as np
import pytest
import weldcpp
import yaml
from cad_parts import box, t_joint
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
from OCP.gp import gp_Pln
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from weldcpp import cli
from weldcpp.cad import Part, find_seams, read_step, write_step


def run(argv, capsys):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def t_step(tmp_path):
    path = tmp_path / "t_joint.step"
    write_step(t_joint(), path)
    return path


def _one_error(code, err, *words):
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("weldcpp seams: "), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], lines[0]


def test_truncated_file(t_step, capsys):
    data = t_step.read_bytes()
    t_step.write_bytes(data[: len(data) // 2])
    _one_error(*run(["seams", str(t_step)], capsys)[::2], "truncated", str(t_step))


def test_not_a_step_file(tmp_path, capsys):
    path = tmp_path / "plate.step"
    path.write_text("solid plate\nendsolid plate\n")
    _one_error(*run(["seams", str(path)], capsys)[::2], "not a STEP file")


def test_missing_file(tmp_path, capsys):
    _one_error(*run(["seams", str(tmp_path / "none.step")], capsys)[::2], "cannot read", "none.step")


def test_garbled_body(t_step, capsys):
    # The header and the end line intact, the entities replaced by nonsense.
    text = t_step.read_text()
    head, _, _ = text.partition("DATA;")
    t_step.write_text(head + "DATA;\n#1 = NOT_AN_ENTITY(((;\nENDSEC;\nEND-ISO-10303-21;\n")
    code, _, err = run(["seams", str(t_step)], capsys)
    _one_error(code, err, str(t_step))


def _empty_assembly(path):
    # An assembly with no component, written by OCCT's own XCAF writer.
    from OCP.STEPCAFControl import STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_AsIs
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFApp import XCAFApp_Application
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(doc)
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    label = tool.NewShape()
    TDataStd_Name.Set_s(label, TCollection_ExtendedString("empty"))
    writer = STEPCAFControl_Writer()
    writer.Transfer(doc, STEPControl_AsIs)
    writer.Write(str(path))


def test_empty_assembly(tmp_path, capsys):
    path = tmp_path / "empty.step"
    _empty_assembly(path)
    if not path.exists():  # OCCT refused to write it: nothing to test on this version
        pytest.skip("OCCT wrote no file for an empty assembly")
    _one_error(*run(["seams", str(path)], capsys)[::2], "no solid")


def test_surfaces_only(tmp_path, capsys):
    path = tmp_path / "sheet.step"
    face = BRepBuilderAPI_MakeFace(gp_Pln(), -0.1, 0.1, -0.1, 0.1).Face()
    write_step([Part("sheet", face)], path)
    _one_error(*run(["seams", str(path)], capsys)[::2], "no solid")


def test_a_single_solid_has_no_seam(tmp_path, capsys):
    path = tmp_path / "plate.step"
    write_step([Part("plate", box((0, 0.4), (0, 0.3), (0, 0.01)))], path)
    code, out, err = run(["seams", str(path)], capsys)
    assert code == 0 and err == ""
    assert "1 part(s) (plate)" in out and "no seam" in out and "a single part" in out
    code, _, err = run(["seams", str(path), "--out", str(tmp_path / "plate.yaml")], capsys)
    _one_error(code, err, "no seam to write")
    assert not (tmp_path / "plate.yaml").exists()


@pytest.mark.parametrize("argv, words", [
    (["--min-length", "-1"], ["--min-length"]),
    (["--deflection-mm", "0"], ["--deflection-mm"]),
    (["--pick", "S9"], ["--pick", "S9", "S1"]),
    (["--out", "X.yaml", "--mount", "table"], ["--mount", "table", "base_plate"]),
])
def test_bad_options(t_step, tmp_path, capsys, argv, words):
    argv = [a.replace("X.yaml", str(tmp_path / "x.yaml")) for a in argv]
    _one_error(*run(["seams", str(t_step), *argv], capsys)[::2], *words)
    assert not (tmp_path / "x.yaml").exists()


def test_the_table(t_step, capsys):
    code, out, _ = run(["seams", str(t_step)], capsys)
    assert code == 0
    assert "2 part(s) (base_plate, upright)" in out and "2 seam(s) of at least 0.02 m" in out
    rows = [line.split() for line in out.splitlines() if line.strip().startswith("S")]
    assert [(r[0], r[1], r[3], r[4], r[5], r[6], r[7]) for r in rows] == [
        ("S1", "base_plate", "upright", "0.2500", "line", "90.0", "yes"),
        ("S2", "base_plate", "upright", "0.2500", "line", "90.0", "yes")]


def test_the_case_file_loads_and_holds_the_seams(t_step, tmp_path, capsys):
    out = tmp_path / "cell" / "t_joint.yaml"
    code, _, err = run(["seams", str(t_step), "--out", str(out)], capsys)
    assert code == 0, err
    case = weldcpp.cases.load_case(out)
    found = find_seams(read_step(t_step))
    assert list(case.seams) == [c.id for c in found]
    for c in found:
        mine, theirs = case.seam(c.id).segments, c.seam.segments
        for a, b in zip(mine, theirs):
            np.testing.assert_allclose(a.evaluate([0, a.length])[0], b.evaluate([0, b.length])[0], atol=2e-7)
            np.testing.assert_allclose(a.n1, b.n1, atol=1e-6)
            np.testing.assert_allclose(a.n2, b.n2, atol=1e-6)
    # The parts are meshes within 0.1 mm of the solids: the plate's box, and the added floor
    # under it, top at the workpiece's lowest point (z = 0).
    assert set(case.scene_objects) == {"base_plate", "upright", "floor"}
    v, _, closed = weldcpp._core.load_mesh(str(case.scene_objects["upright"].path))
    assert closed
    np.testing.assert_allclose([v.min(axis=0), v.max(axis=0)], [[0.05, 0.10, 0.012], [0.30, 0.11, 0.212]],
                               atol=1e-6)
    floor = yaml.safe_load(out.read_text())["scene"]["floor"]
    assert floor["pose"]["xyz_m"][2] + floor["size_m"][2] / 2 == pytest.approx(0.0, abs=1e-12)
    assert case.bases["A"].mounted_on == "floor"
    assert "Assumed" in out.read_text()


def test_step_to_placement_to_verdict(t_step, tmp_path, capsys):
    # End to end: STEP -> weldcpp seams -> weldcpp place on the proposed base -> a verdict.
    out = tmp_path / "cell" / "t_joint.yaml"
    assert run(["seams", str(t_step), "--out", str(out), "--pick", "S2"], capsys)[0] == 0
    place = tmp_path / "place"
    code, text, err = run(["place", str(out), "--robot", "ur_like", "--base", "A", "--span-m", "0.1",
                           "--grid-step", "0.1", "--jobs", "0", "--quiet", "--out", str(place)], capsys)
    assert code == 0, err
    (result,) = place.glob("placement_*_A.json")
    robot = json.loads(result.read_text())["robots"]["ur_like"]
    best = max(robot["cells"], key=lambda c: c["value"])
    assert best["value"] >= 1  # some placement near the proposed base welds the seam
    # The verdict, by another path: `weldcpp check` with base A moved to that cell counts
    # the same feasible postures (criterion 5 on one seam, the front camera).
    data = yaml.safe_load(out.read_text())
    data["bases"]["A"]["xyz_m"] = best["xyz_m"]
    moved = out.with_name("moved.yaml")
    moved.write_text(yaml.safe_dump(data, sort_keys=False))
    code, text, err = run(["check", str(moved), "--robot", "ur_like", "--base", "A", "--seam", "S2", "--json"], capsys)
    postures = [p for run_ in json.loads(text) for p in run_["postures"] if p["camera"] == "front"]
    assert sum(p["feasible"] for p in postures) == best["value"]


def _nested_assembly(path):
    """A cell assembly: a plate, and two 'station' sub-assemblies, each two instances of the
    product 'upright' (a box at the origin), placed by translations at both levels."""
    from OCP.gp import gp_Trsf, gp_Vec
    from OCP.STEPCAFControl import STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_AsIs
    from OCP.TDocStd import TDocStd_Document
    from OCP.TopLoc import TopLoc_Location
    from OCP.XCAFApp import XCAFApp_Application
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    def moved(x, y, z):
        t = gp_Trsf()
        t.SetTranslation(gp_Vec(x, y, z))
        return TopLoc_Location(t)

    def named(label, name):
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(name))
        return label

    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(doc)
    XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 1.0)
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    upright = named(tool.AddShape(box((0, 0.2), (0, 0.01), (0, 0.1)), False), "upright")
    plate = named(tool.AddShape(box((0, 2.0), (0, 1.0), (-0.01, 0)), False), "plate")
    station = named(tool.NewShape(), "station")
    tool.AddComponent(station, upright, moved(0.1, 0.2, 0))
    tool.AddComponent(station, upright, moved(0.1, 0.6, 0))
    cell = named(tool.NewShape(), "cell")
    tool.AddComponent(cell, plate, moved(0, 0, 0))
    tool.AddComponent(cell, station, moved(0, 0, 0))
    tool.AddComponent(cell, station, moved(1.0, 0, 0))
    tool.UpdateAssemblies()
    writer = STEPCAFControl_Writer()
    writer.SetNameMode(True)
    assert writer.Transfer(doc, STEPControl_AsIs)
    writer.Write(str(path))


def test_names_and_placements_of_a_nested_assembly(tmp_path):
    from weldcpp.cad.occ import extent

    path = tmp_path / "cell.step"
    _nested_assembly(path)
    parts = read_step(path)
    assert sorted(p.name for p in parts) == ["plate", "upright", "upright_2", "upright_3", "upright_4"]
    corners = sorted(tuple(np.round(extent(p.solid)[0], 9)) for p in parts if p.name.startswith("upright"))
    # each instance where its two translations put it (station at x 0 and 1; y 0.2 and 0.6)
    assert corners == [(0.1, 0.2, 0.0), (0.1, 0.6, 0.0), (1.1, 0.2, 0.0), (1.1, 0.6, 0.0)]
    # and the seams: each upright's two long sides on the plate
    seams = find_seams(parts)
    assert len(seams) == 8 and {c.base_part for c in seams} == {"plate"}


def test_the_proposed_base_stands_on_its_mount(tmp_path, capsys):
    # A table just larger than the T-joint's plate: 0.45 m out from the seam would be off
    # it, so base A is kept 0.12 m inside its top, on its surface (no "off its mount"
    # warning from check).
    parts = [*t_joint(), Part("table", box((-0.15, 0.55), (-0.15, 0.45), (-0.05, 0.0)))]
    path = tmp_path / "on_table.step"
    write_step(parts, path)
    out = tmp_path / "cell" / "on_table.yaml"
    assert run(["seams", str(path), "--out", str(out), "--mount", "table"], capsys)[0] == 0
    data = yaml.safe_load(out.read_text())
    assert "floor" not in data["scene"]
    x, y, z = data["bases"]["A"]["xyz_m"]
    assert -0.15 + 0.12 - 1e-9 <= x <= 0.55 - 0.12 + 1e-9 and -0.15 + 0.12 - 1e-9 <= y <= 0.45 - 0.12 + 1e-9
    assert z == pytest.approx(0.0, abs=1e-12)
    code, _, err = run(["check", str(out), "--robot", "ur_like", "--base", "A", "--seam", "S1"], capsys)
    assert code in (0, 1) and "off the surface" not in err, err
