"""Parametric case files (issue 27, spec "Uncertain parameters": a case's guessed
dimensions are named parameters, used by the scene, the seams and the bases through
arithmetic expressions, so that changing one keeps the case consistent).

Oracles: geometry written out by hand from the case files' comments and spec/cases.md,
never read back from weldcpp's own parsing."""

from __future__ import annotations

import math

import numpy as np
import pytest
import weldcpp
import yaml
from test_case_errors import write
from weldcpp.cases import CaseError, declared_parameters

CASES = {p.name.split("_")[0]: p for p in weldcpp.cases.bundled()}
CASE3 = CASES["case3"]


def seam_points(case, name):
    """The torch path's weld tip positions (the points on the seam), front camera."""
    return case.path(name).poses[:, :3, 3]


# --- the rib's thickness moves its faces, its rounded end and its seam together ------------

def test_rib_thickness_moves_faces_rounded_end_and_seam_together():
    t = 0.03  # not the nominal 0.02
    case = weldcpp.load_case(CASE3, parameters={"rib_t_m": t})
    assert case.parameter_values == {"rib_t_m": t, "seam_start_y_m": -0.25}
    rib, end = case.scene_objects["rib"], case.scene_objects["rib_end"]
    # Hand geometry (spec/cases.md case 3, thickness t): the straight part is a box
    # x in [-t/2, t/2], y in [-0.49, 0], z in [0, 0.25]; the rounded end a cylinder of
    # radius t/2 about the vertical through (0, -0.49), 0.25 long, centred at z = 0.125.
    np.testing.assert_allclose(rib.size, [t, 0.49, 0.25], atol=1e-15)
    np.testing.assert_allclose(rib.pose[:3, 3], [0, -0.245, 0.125], atol=1e-15)
    assert end.radius == pytest.approx(t / 2, abs=1e-15) and end.length == 0.25
    np.testing.assert_allclose(end.pose[:3, 3], [0, -0.49, 0.125], atol=1e-15)
    # The seam: side 1.1 on the face x = +t/2 from y = -0.25 to -0.49, the arc of radius t/2
    # about (0, -0.49) through the tip (0, -0.49 - t/2), side 1.2 back on x = -t/2.
    side1, arc, side2 = case.seam("1").segments
    np.testing.assert_allclose([side1.start, side1.end], [[t / 2, -0.25, 0], [t / 2, -0.49, 0]], atol=1e-15)
    np.testing.assert_allclose([side2.start, side2.end], [[-t / 2, -0.49, 0], [-t / 2, -0.25, 0]], atol=1e-15)
    assert arc.radius == pytest.approx(t / 2, abs=1e-15)
    tip, *_ = arc.evaluate(arc.length / 2)  # half way round the arc (u is the arc length)
    np.testing.assert_allclose(tip[0], [0, -0.49 - t / 2, 0], atol=1e-12)
    # Every sampled point of the whole seam is on the rib's foot outline: |x| = t/2 on the
    # sides (y >= -0.49), distance t/2 from the end's axis on the rounded end (y < -0.49).
    p = seam_points(case, "1")
    sides, around = p[:, 1] >= -0.49, p[:, 1] < -0.49
    assert sides.sum() > 200 and around.sum() > 5
    np.testing.assert_allclose(np.abs(p[sides, 0]), t / 2, atol=1e-12)
    np.testing.assert_allclose(np.hypot(p[around, 0], p[around, 1] + 0.49), t / 2, atol=1e-12)
    assert p[:, 1].min() == pytest.approx(-0.49 - t / 2, abs=1e-6)  # the tip is reached
    np.testing.assert_allclose(p[:, 2], 0, atol=1e-12)
    # The seam's surfaces touch the new faces: the bead is in the corner of the floor and
    # the rib's face, at x = t/2, which the box's face is (its centre x 0 plus half its size).
    assert rib.pose[0, 3] + rib.size[0] / 2 == pytest.approx(t / 2)


def test_seam_start_moves_both_sides():
    case = weldcpp.load_case(CASE3, parameters={"seam_start_y_m": -0.35})
    side1, _, side2 = case.seam("1").segments
    assert side1.start[1] == pytest.approx(-0.35) and side2.end[1] == pytest.approx(-0.35)
    # spec: the sides run to y = -0.49 whatever the start: 0.14 m each, plus the half turn.
    assert case.seam("1").length == pytest.approx(2 * 0.14 + math.pi * 0.01, abs=1e-12)


def test_case4_quarter_angles_by_hand():
    b, s = 6.0, 10.0  # degrees: 1.1 starts 6 deg right of the bottom, ends 10 deg above the left
    case = weldcpp.load_case(CASES["case4"], parameters={"bottom_start_deg": b, "side_split_deg": s})
    r = 0.15
    q11, q12, q13 = (case.seam(n).segments[0] for n in ("1.1", "1.2", "1.3"))
    np.testing.assert_allclose(q11.start, [r * math.sin(math.radians(b)), 0, -r * math.cos(math.radians(b))],
                               atol=1e-15)
    np.testing.assert_allclose(q13.start, [-r * math.sin(math.radians(b)), 0, -r * math.cos(math.radians(b))],
                               atol=1e-15)
    assert math.degrees(q11.sweep) == pytest.approx(90 + s + b)
    # 1.1 ends where 1.2 starts: 10 deg above the horizontal on the left (-x).
    end11, *_ = q11.evaluate(q11.length)
    left = [-r * math.cos(math.radians(s)), 0, r * math.sin(math.radians(s))]
    np.testing.assert_allclose(end11[0], left, atol=1e-12)
    np.testing.assert_allclose(q12.start, left, atol=1e-15)
    end12, *_ = q12.evaluate(q12.length)
    np.testing.assert_allclose(end12[0], [0, 0, r], atol=1e-12)  # the top


# --- overrides: out of range, unknown ------------------------------------------------------

@pytest.mark.parametrize("overrides, expected", [
    ({"rib_t_m": 0.05}, r"case3_fillet_around_end.yaml: parameters.rib_t_m = 0.05 is outside its range \[0.01, 0.04\]"),
    ({"rib_t_m": 0.005}, r"parameters.rib_t_m = 0.005 is outside its range"),
    ({"rib_width": 0.02}, r"case3_fillet_around_end.yaml: no parameter 'rib_width' \(parameters: rib_t_m, seam_start_y_m\)"),
    ({"rib_t_m": float("nan")}, r"parameters.rib_t_m: expected a finite number"),
    ({"rib_t_m": True}, r"parameters.rib_t_m: expected a finite number"),
])
def test_bad_overrides_name_file_and_parameter(overrides, expected):
    with pytest.raises(CaseError, match=expected):
        weldcpp.load_case(CASE3, parameters=overrides)


def test_declared_parameters_without_building():
    got = declared_parameters(CASE3)
    assert list(got) == ["rib_t_m", "seam_start_y_m"]
    p = got["rib_t_m"]
    assert (p.name, p.nominal, p.low, p.high) == ("rib_t_m", 0.02, 0.01, 0.04) and p.reason


# --- expressions: errors and hostile input -------------------------------------------------

def case_with(tmp_path, expression, field=("scene", "rib", "size_m", 0)):
    data = yaml.safe_load(CASE3.read_text())
    node = data
    for key in field[:-1]:
        node = node[key]
    node[field[-1]] = expression
    return write(tmp_path, data)


def one_line_error(file) -> str:
    with pytest.raises(CaseError) as info:
        weldcpp.load_case(file)
    msg = str(info.value)
    assert "\n" not in msg and len(msg) < 600, msg
    assert str(file) in msg
    return msg


def test_unknown_name_names_file_field_and_name(tmp_path):
    msg = one_line_error(case_with(tmp_path, "rib_thickness / 2"))
    assert "scene.rib.size_m[0]" in msg and "unknown name 'rib_thickness'" in msg
    assert "rib_t_m, seam_start_y_m" in msg  # what it could have been


@pytest.mark.parametrize("expression", [
    "__import__('os').system('true')",
    "__import__('os')",
    "().__class__.__bases__",
    "rib_t_m.__class__",
    "9**9**9",
    "10.0**400",
    "'a'*10**9",
    "1e308 * 10",
    "1 / 0",
    "rib_t_m if 1 else 2",
    "[1] * 10**9",
    "sqrt(-1)",
    "x" * 100_000,
    "(" * 300 + "1" + ")" * 300,  # deeper than Python's parser allows, and too long
    "1; 2",
])
def test_hostile_expressions_are_refused_on_one_line(tmp_path, expression):
    msg = one_line_error(case_with(tmp_path, expression))
    assert "scene.rib.size_m[0]" in msg


def test_an_expression_must_be_a_valid_value_for_its_field(tmp_path):
    # Evaluated first, then validated as the number it gave: a negative size is refused by
    # the schema (sizes are positive), naming the field.
    with pytest.raises(CaseError, match=r"scene.rib.size_m\[0\]: Input should be greater than 0"):
        weldcpp.load_case(case_with(tmp_path, "rib_t_m - 0.05"))


def test_parameters_block_is_validated(tmp_path):
    data = yaml.safe_load(CASE3.read_text())
    data["parameters"]["rib_t_m"]["nominal"] = 0.05  # outside [0.01, 0.04]
    with pytest.raises(CaseError, match=r"parameters.rib_t_m: expected min <= nominal <= max"):
        weldcpp.load_case(write(tmp_path, data))
    data = yaml.safe_load(CASE3.read_text())
    del data["parameters"]["rib_t_m"]["reason"]
    with pytest.raises(CaseError, match=r"parameters.rib_t_m.reason: missing field"):
        weldcpp.load_case(write(tmp_path, data))
    for bad in ("2t", "sqrt", "class"):  # not an identifier; a function; a keyword
        data = yaml.safe_load(CASE3.read_text())
        data["parameters"][bad] = {"nominal": 1, "min": 0, "max": 2, "reason": "x"}
        with pytest.raises(CaseError, match=f"parameter name '{bad}'"):
            weldcpp.load_case(write(tmp_path, data))


# --- nominal: today's geometry -------------------------------------------------------------

def geometry(case):
    objects = {n: (o.kind, o.pose, o.size, o.radius, o.length, o.path) for n, o in case.scene_objects.items()}
    bases = {n: b.pose for n, b in case.bases.items()}
    paths = {n: seam_points(case, n) for n in case.seams}
    return objects, bases, paths


@pytest.mark.parametrize("name", sorted(CASES))
def test_nominal_overrides_give_the_same_case(name):
    plain = weldcpp.load_case(CASES[name])
    assert plain.parameters, f"{name} declares the dimensions it guessed"
    nominal = weldcpp.load_case(CASES[name], parameters={n: p.nominal for n, p in plain.parameters.items()})
    (o1, b1, p1), (o2, b2, p2) = geometry(plain), geometry(nominal)
    assert o1.keys() == o2.keys() and b1.keys() == b2.keys() and p1.keys() == p2.keys()
    for n in o1:
        kind, pose, size, radius, length, path = o1[n]
        assert (kind, size, radius, length, path) == o2[n][:1] + o2[n][2:]
        assert np.array_equal(pose, o2[n][1])
    assert all(np.array_equal(b1[n], b2[n]) for n in b1)
    assert all(np.array_equal(p1[n], p2[n]) for n in p1)


# Independent numbers from the case files' comments (spec/cases.md): one or two objects and
# a seam per case, which the nominal values must give exactly (the expressions are exact:
# "0.00425 + 0.035" is the float 0.03925).
def test_nominal_geometry_is_todays():
    c1 = weldcpp.load_case(CASES["case1"])
    assert c1.scene_objects["P1"].size == (1.0, 0.01, 1.2)
    assert c1.scene_objects["P2"].pose[2, 3] == 0.6 and list(c1.seam("1").segments[0].end) == [0, 0, 1.2]
    c2 = weldcpp.load_case(CASES["case2"])
    assert c2.scene_objects["H"].size == (0.40, 3.0, 0.01)
    assert list(c2.scene_objects["H"].pose[:3, 3]) == [0.20, 0.0, 0.395]
    assert list(c2.seam("1").segments[0].start) == [0, -1.5, 0.40]
    c3 = weldcpp.load_case(CASE3)
    assert c3.scene_objects["rib"].size == (0.02, 0.49, 0.25) and c3.scene_objects["rib_end"].radius == 0.01
    assert list(c3.seam("1.1").segments[0].start) == [0.01, -0.25, 0]
    c4 = weldcpp.load_case(CASES["case4"])
    assert c4.scene_objects["plate"].size == (1.2, 0.02, 1.4) and c4.scene_objects["plate"].pose[2, 3] == 0.1
    assert c4.scene_objects["floor"].pose[2, 3] == -0.61
    q = c4.seam("1.1").segments[0]
    assert list(q.start) == [0, 0, -0.15] and math.degrees(q.sweep) == 90
    assert math.copysign(1, q.start[0]) == 1  # not -0.0 (sin of 0 times -0.15)
    c5 = weldcpp.load_case(CASES["case5"])
    assert list(c5.seam("1").segments[0].end) == [0.03925, 0.005, 0.276]
    assert list(c5.seam("2").segments[0].start) == [0.00425, 0.005, 0.241]


def test_case5_stiffener_mesh_is_make_meshes_file_at_nominal():
    # The extrusion at the nominals has the triangles cases/make_meshes.py wrote (trimesh,
    # earcut) into meshes/case5_stiffener.stl, which tests/test_case_geometry.py checks by hand.
    c5 = weldcpp.load_case(CASES["case5"])
    new = weldcpp.load_mesh(str(c5.scene_objects["stiffener"].path), 1.0)
    old = weldcpp.load_mesh(str(CASES["case5"].parent / "meshes" / "case5_stiffener.stl"), 1.0)

    def triangles(mesh):
        v, t, _ = mesh
        return sorted(tuple(sorted(map(tuple, v[tri]))) for tri in t)

    assert triangles(new) == triangles(old)


def test_case5_stiffener_moves_with_its_parameters():
    c = weldcpp.load_case(CASES["case5"], parameters={"stiff_t_m": 0.012, "snipe_m": 0.04, "stiff_tip_x_m": 0.14})
    v, t, _ = weldcpp.load_mesh(str(c.scene_objects["stiffener"].path), 1.0)
    # Hand numbers: x in [0.00425, 0.14], y in [-0.006, 0.006], z in [0.014, 0.276], and
    # the volume is (the rectangle less two 0.04 x 0.04 / 2 snipes) x 0.012 (float32 STL).
    np.testing.assert_allclose(v.min(axis=0), [0.00425, -0.006, 0.014], atol=1e-7)
    np.testing.assert_allclose(v.max(axis=0), [0.14, 0.006, 0.276], atol=1e-7)
    tri = v[t]
    volume = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6
    assert volume == pytest.approx(((0.14 - 0.00425) * 0.262 - 0.04 ** 2) * 0.012, rel=1e-5)
    assert list(c.seam("1").segments[0].end) == pytest.approx([0.04425, 0.006, 0.276])
    assert list(c.seam("2").segments[0].start) == pytest.approx([0.00425, 0.006, 0.236])
    assert list(c.seam("3").segments[0].end) == pytest.approx([0.14, 0.006, 0.014])


def test_a_file_without_parameters_loads_as_before(tmp_path, good):
    # The good fixture is case 4 at its nominals with no parameters block: plain numbers.
    case = weldcpp.load_case(write(tmp_path, good))
    assert case.parameters == {} and case.parameter_values == {}
    assert case.scene_objects["floor"].pose[2, 3] == -0.61
    # ... and a string there is not a number (no expressions without parameters).
    good["scene"]["plate"]["size_m"][0] = "1.2"
    with pytest.raises(CaseError, match=r"scene.plate.size_m\[0\]: Input should be a valid number"):
        weldcpp.load_case(write(tmp_path, good))
    good["scene"]["plate"]["size_m"][0] = 1.2
    with pytest.raises(CaseError, match=r"no parameter 'x' \(parameters: the case declares none\)"):
        weldcpp.load_case(write(tmp_path, good), parameters={"x": 1})
