"""Issue 28's checks of a case's geometry (weldcpp.case_checks), each against hand values:
a seam off the surfaces it names is an error naming file, seam, segment and distance; a
base off its mount and a scene typed in mm are one-line warnings that check and study
print; `weldcpp check` exits 1 when no posture is feasible."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
import weldcpp
from weldcpp import cli
from weldcpp.case_checks import surface_distance
from weldcpp.cases import CaseError, SceneObject, placement

CASE1 = weldcpp.cases.bundled()[0]


def case1_with(tmp_path, old, new):
    """Case 1's file with one piece of text replaced (it must occur once)."""
    text = CASE1.read_text()
    assert text.count(old) == 1, old
    f = tmp_path / "case1_changed.yaml"
    f.write_text(text.replace(old, new))
    return f


def test_box_and_cylinder_distances_by_hand():
    # A 2 x 4 x 6 box centred at (1, 0, 0), turned 90 deg about z: its x half size 1 lies
    # along world y, its y half size 2 along world x.
    box = SceneObject("b", "box", placement([1, 0, 0], [0, 0, math.pi / 2]), size=(2.0, 4.0, 6.0))
    points = [[1 + 2.5, 0, 0],      # 0.5 beyond the face at world x = 3
              [1, 0.25, 0],         # inside, 0.75 from the faces at world y = +-1
              [1 + 3, 2, 4],        # beyond an edge and a corner: (1, 1, 1) off
              [1, 0, 3]]            # on the top face
    np.testing.assert_allclose(surface_distance(box, points), [0.5, 0.75, math.sqrt(3), 0.0], atol=1e-12)
    # A cylinder of radius 0.1, length 0.4 along world x (its z turned by 90 deg about y).
    cyl = SceneObject("c", "cylinder", placement([0, 0, 1], [0, math.pi / 2, 0]), radius=0.1, length=0.4)
    points = [[0, 0.3, 1],          # 0.2 beyond the side
              [0.1, 0, 1.05],       # inside, 0.05 from the side
              [0.5, 0, 1],          # 0.3 beyond the end cap
              [0.3, 0.2, 1]]        # beyond the rim: (0.1, 0.1) off
    np.testing.assert_allclose(surface_distance(cyl, points), [0.2, 0.05, 0.3, math.sqrt(0.02)], atol=1e-12)


def test_mesh_distance_is_the_box_distance_for_a_box_mesh(tmp_path):
    # trimesh writes a box as an STL; the nearest point of its triangles is the box's own
    # (exact) surface distance, inside and out, to the STL's float32 vertices.
    pose = placement([0.2, -0.1, 0.3], [0.3, -0.2, 0.7])
    trimesh.creation.box(extents=(0.3, 0.5, 0.2)).export(tmp_path / "box.stl")
    mesh = SceneObject("m", "mesh", pose, path=tmp_path / "box.stl")
    box = SceneObject("b", "box", pose, size=(0.3, 0.5, 0.2))
    points = np.random.default_rng(5).uniform(-0.4, 0.8, (200, 3))
    np.testing.assert_allclose(surface_distance(mesh, points), surface_distance(box, points), rtol=0, atol=1e-7)


def test_a_seam_a_centimetre_off_its_surface_is_an_error(tmp_path):
    # Case 1's seam is the corner x = 0, y = 0 of P2 (x in [-0.01, 0]) and P1 (y >= 0):
    # moved to x = 0.01 it still lies on P1's face but 10 mm off P2.
    f = case1_with(tmp_path, "start_m: [0, 0, 0], end_m: [0, 0, plate_height_m]",
                   "start_m: [0.01, 0, 0], end_m: [0.01, 0, plate_height_m]")
    with pytest.raises(CaseError) as e:
        weldcpp.load_case(f)
    msg = str(e.value)
    assert msg.startswith(f"{f}: seams.1.segments[0]: 10 mm off the surface of 'P2'") and "\n" not in msg
    # Half a millimetre off is within the tolerance (positions given to the millimetre).
    f = case1_with(tmp_path, "start_m: [0, 0, 0], end_m: [0, 0, plate_height_m]",
                   "start_m: [0.0005, 0, 0], end_m: [0.0005, 0, plate_height_m]")
    assert weldcpp.load_case(f).seams == ("1",)


def test_every_bundled_case_is_on_its_surfaces_and_silent():
    for f in weldcpp.cases.bundled():
        assert weldcpp.load_case(f).warnings == ()


FLOATING = ("A: {xyz_m: [0.5, -0.3, 0.0]", "A: {xyz_m: [0.5, -0.3, 0.05]")
BASE_A = ["--robot", "ur_like", "--base", "A", "--seam", "1"]


def test_a_floating_base_warns_by_how_much(tmp_path, capsys):
    f = case1_with(tmp_path, *FLOATING)  # 0.05 m above the floor's top face
    (line,) = weldcpp.load_case(f).warnings
    assert line.startswith(f"{f}: bases.A: its origin is 0.05 m off the surface of its mount 'floor'")
    cli.main(["check", str(f), *BASE_A])
    err = capsys.readouterr().err
    assert err.splitlines() == [f"weldcpp check: warning: {line}"]


def test_study_prints_the_warning(tmp_path, capsys):
    f = case1_with(tmp_path, *FLOATING)
    code = cli.main(["study", str(f), "--robots", "ur_like", "--cameras", "front", "--spin-step-deg", "30",
                     "--no-plots", "--no-relaxed", "--quiet", "--out", str(tmp_path / "out")])
    assert code == 0
    err = capsys.readouterr().err
    assert f"weldcpp study: warning: {f}: bases.A: its origin is 0.05 m off" in err


def test_a_scene_in_millimetres_warns_units(tmp_path):
    f = case1_with(tmp_path, "size_m: [3.0, 3.0, 0.02]", "size_m: [800, 800, 0.02]")  # an 800 m floor
    (line,) = weldcpp.load_case(f).warnings
    assert line.startswith(f"{f}: scene: 800 m across (scene.floor: 800 m), over 50 m: units?")


@pytest.mark.parametrize("run, feasible", [(("case1", "puma_like", "A", "1", "behind"), False),
                                           (("case3", "ur_like", "C", "1.2", "front"), True)])
def test_check_exits_1_when_no_posture_is_feasible(run, feasible, capsys):
    # As check_seam: 0 when a posture is feasible, 1 when none is (weldcpp.evaluate says
    # which runs have one).
    case, robot, base, seam, camera = run
    assert any(p.feasible for p in weldcpp.evaluate(*run).postures) == feasible
    for extra in ([], ["--json"]):
        code = cli.main(["check", case, "--robot", robot, "--base", base, "--seam", seam, "--camera", camera, *extra])
        assert code == (0 if feasible else 1)
    capsys.readouterr()
