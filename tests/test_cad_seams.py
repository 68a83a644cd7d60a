"""Issue 29: seams found on a STEP assembly's B-rep, against the hand geometry of workpieces
built with OpenCASCADE's API (tests/cad_parts.py) and written to STEP by the test."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from cad_parts import BASE, PIPE_AXIS_XY, PIPE_R, PIPE_WALL, PLATE_TOP, UPRIGHT, pipe_on_plate, t_joint
from weldcpp.cad import find_seams, read_step, write_step
from weldcpp.seams import Arc, Line


def _round_trip(parts, tmp_path, unit="mm"):
    path = tmp_path / f"workpiece_{unit}.step"
    write_step(parts, path, unit=unit)
    return read_step(path)


def _ends(seam):
    first, last = seam.segments[0], seam.segments[-1]
    return first.evaluate(0.0)[0][0], last.evaluate(last.length)[0][0]


def test_t_joint_one_line_each_side(tmp_path):
    seams = find_seams(_round_trip(t_joint(), tmp_path))  # default: none shorter than 0.02 m
    assert len(seams) == 2
    x0, x1 = UPRIGHT["x"]
    top = BASE["z"][1]
    by_side = {int(np.sign(c.seam.segments[0].n2[1])): c for c in seams}
    assert set(by_side) == {-1, 1}
    for sign, y in ((-1, UPRIGHT["y"][0]), (1, UPRIGHT["y"][1])):
        c = by_side[sign]
        (line,) = c.seam.segments
        assert isinstance(line, Line) and c.kind == "line"
        assert (c.base_part, c.edge_part) == ("base_plate", "upright")
        assert c.length == pytest.approx(x1 - x0, abs=1e-6)
        np.testing.assert_allclose(line.n1, [0, 0, 1], atol=1e-6)        # the base plate's top
        np.testing.assert_allclose(line.n2, [0, sign, 0], atol=1e-6)     # the upright's side
        # travel n2 x n1: +y side along +x, -y side along -x (docs/cad.md)
        start, end = (x0, x1) if sign > 0 else (x1, x0)
        np.testing.assert_allclose(_ends(c.seam), [[start, y, top], [end, y, top]], atol=1e-6)
        assert c.angle_deg == pytest.approx(90.0, abs=1e-6)
        assert c.accessible
        np.testing.assert_allclose(c.side, np.array([0, sign, 1]) / math.sqrt(2), atol=1e-6)


def test_t_joint_plate_ends_are_short_seams(tmp_path):
    # The upright's two ends (its 10 mm thickness) are corners too: kept with --min-length 0.
    seams = find_seams(_round_trip(t_joint(), tmp_path), min_length_m=0.0)
    lengths = sorted(round(c.length, 6) for c in seams)
    assert lengths == [0.01, 0.01, 0.25, 0.25]


def test_inches_are_converted(tmp_path):
    # The T-joint written in a file in inches: its own length unit is a conversion-based
    # unit named INCH, and its numbers are inches (the base plate's 0.40 m is 15.748 in) ...
    path = tmp_path / "t_inch.step"
    write_step(t_joint(), path, unit="inch")
    text = path.read_text()
    assert "CONVERSION_BASED_UNIT('INCH'" in text
    xs = {round(float(x), 4) for x in re.findall(r"CARTESIAN_POINT\('',\(([-0-9.E+]+),", text)}
    assert round(BASE["x"][1] / 0.0254, 4) in xs and BASE["x"][1] not in xs
    # ... which the reader gives back in metres: the same seams as the millimetre file's.
    inches = find_seams(read_step(path))
    millimetres = find_seams(_round_trip(t_joint(), tmp_path))
    assert len(inches) == len(millimetres) == 2
    for a, b in zip(sorted(inches, key=lambda c: c.side[1]), sorted(millimetres, key=lambda c: c.side[1])):
        np.testing.assert_allclose(_ends(a.seam), _ends(b.seam), atol=1e-6)


def _circle(c):
    (arc,) = c.seam.segments
    assert isinstance(arc, Arc) and c.kind == "circle"
    return arc


def test_pipe_on_plate_outer_and_inner_circles(tmp_path):
    seams = find_seams(_round_trip(pipe_on_plate(hollow=True), tmp_path))
    assert [c.kind for c in seams] == ["circle", "circle"]
    by_radius = sorted(seams, key=lambda c: _circle(c).radius)
    inner, outer = (_circle(c) for c in by_radius)
    for arc, r in ((outer, PIPE_R), (inner, PIPE_R - PIPE_WALL)):
        assert arc.radius == pytest.approx(r, abs=1e-6)
        np.testing.assert_allclose(arc.center, [*PIPE_AXIS_XY, PLATE_TOP], atol=1e-6)
        assert abs(arc.sweep) == pytest.approx(2 * math.pi, abs=1e-9)
        np.testing.assert_allclose(np.abs(arc.axis), [0, 0, 1], atol=1e-9)
        # n1 is the plate's top all round, n2 the pipe's wall: radial out of the metal.
        u = np.linspace(0, arc.length, 7)
        p, t, n1, n2 = arc.evaluate(u)
        radial = (p - arc.center) / r
        np.testing.assert_allclose(n1, np.tile([0, 0, 1], (7, 1)), atol=1e-6)
        outward = radial if arc is outer else -radial  # the bore's wall faces the axis
        np.testing.assert_allclose(n2, outward, atol=1e-6)
        np.testing.assert_allclose(t, np.cross(n2, n1), atol=1e-6)  # travel n2 x n1
    assert all(c.accessible for c in seams)
    assert all((c.base_part, c.edge_part) == ("plate", "pipe") for c in seams)


def test_a_solid_bar_on_a_plate_is_one_circle(tmp_path):
    (c,) = find_seams(_round_trip(pipe_on_plate(hollow=False), tmp_path))
    assert _circle(c).radius == pytest.approx(PIPE_R, abs=1e-6)
    assert c.length == pytest.approx(2 * math.pi * PIPE_R, abs=1e-6)


def test_a_closed_corner_is_not_accessible(tmp_path):
    # A lid on the T-joint's upright, resting on the base plate on the +y side, closes the
    # +y corner: that seam is still found but its corner does not face free space.
    from cad_parts import box
    from weldcpp.cad import Part

    lid = box((0.0, 0.40), (UPRIGHT["y"][1], UPRIGHT["y"][1] + 0.005), (BASE["z"][1], BASE["z"][1] + 0.005))
    parts = _round_trip([*t_joint(), Part("strip", lid)], tmp_path)
    by_side = {}
    for c in find_seams(parts):
        if (c.base_part, c.edge_part) == ("base_plate", "upright"):
            by_side[int(np.sign(c.seam.segments[0].n2[1]))] = c.accessible
    assert by_side == {1: False, -1: True}


def test_an_ellipse_is_a_polyline_within_the_fit(tmp_path):
    # A bar slanted 30 deg meets the plate along an ellipse (no line, no circle): a polyline
    # whose chords' ends lie on the ellipse and whose chords stay within 0.05 mm of it.
    from cad_parts import slanted_pipe_on_plate
    from weldcpp.cad.seam_finder import FIT_M

    (c,) = find_seams(_round_trip(slanted_pipe_on_plate(30.0), tmp_path))
    assert c.kind == "polyline" and len(c.seam.segments) > 20
    a, b = PIPE_R / math.cos(math.radians(30.0)), PIPE_R  # the ellipse's semi-axes (x, y)
    x0, y0 = PIPE_AXIS_XY
    for seg in c.seam.segments:
        p, t, n1, n2 = seg.evaluate(np.linspace(0.0, seg.length, 5))
        np.testing.assert_allclose(p[:, 2], PLATE_TOP, atol=1e-7)
        ends = p[[0, -1]]
        np.testing.assert_allclose(((ends[:, 0] - x0) / a) ** 2 + ((ends[:, 1] - y0) / b) ** 2, 1.0, atol=1e-6)
        # the chord's middle: inside the ellipse by at most the fit (a chord cuts inside)
        mid = p[2]
        r_mid = math.hypot((mid[0] - x0) / a, (mid[1] - y0) / b)
        assert 1.0 - FIT_M / b - 1e-9 <= r_mid <= 1.0 + 1e-9
        np.testing.assert_allclose(n1, np.tile([0, 0, 1], (5, 1)), atol=1e-6)
        assert np.all(np.abs(np.einsum("ij,ij->i", n2, t)) < 1e-9)
    # closed: it ends where it starts, all round (2 pi r-ish: between the two circles')
    first, last = _ends(c.seam)
    np.testing.assert_allclose(first, last, atol=1e-6)
    assert 2 * math.pi * b < c.length < 2 * math.pi * a
    # the corner's angle goes from 60 to 120 deg round the ellipse (90 -+ the tilt)
    lo, hi = c.angle_range_deg
    assert lo == pytest.approx(60.0, abs=0.5) and hi == pytest.approx(120.0, abs=0.5)
    assert lo < c.angle_deg < hi


def test_a_gusset_cuts_the_seam_it_crosses(tmp_path):
    # The gusset fills the upright's +y corner over its 8 mm: that seam becomes the two
    # stretches either side of it, their ends at the gusset's faces (within 1e-6 m); the
    # -y seam stays whole. The gusset's own four seams (on the plate and on the upright)
    # are found too.
    from cad_parts import GUSSET_LEG, GUSSET_X, t_joint_with_gusset

    seams = find_seams(_round_trip(t_joint_with_gusset(), tmp_path))
    upright = [c for c in seams if (c.base_part, c.edge_part) == ("base_plate", "upright")]
    plus = sorted((c for c in upright if c.seam.segments[0].n2[1] > 0), key=lambda c: _ends(c.seam)[0][0])
    minus = [c for c in upright if c.seam.segments[0].n2[1] < 0]
    x0, x1 = UPRIGHT["x"]
    y, top = UPRIGHT["y"][1], BASE["z"][1]
    assert len(plus) == 2 and len(minus) == 1
    np.testing.assert_allclose(_ends(plus[0].seam), [[x0, y, top], [GUSSET_X[0], y, top]], atol=1e-6)
    np.testing.assert_allclose(_ends(plus[1].seam), [[GUSSET_X[1], y, top], [x1, y, top]], atol=1e-6)
    assert minus[0].length == pytest.approx(x1 - x0, abs=1e-9)
    assert all(c.accessible for c in upright)
    gusset = sorted((c.base_part, c.edge_part, round(c.length, 6)) for c in seams if "gusset" in (c.edge_part,))
    assert gusset == sorted([("base_plate", "gusset", GUSSET_LEG)] * 2 + [("upright", "gusset", GUSSET_LEG)] * 2)


@pytest.mark.parametrize("deflection_m", [1e-4, 1e-3])
def test_the_mesh_is_within_the_chordal_tolerance(tmp_path, deflection_m):
    # The round bar's mesh: every vertex on its cylinder, every facet's centre and edge
    # middles within the tolerance inside it (a chord cuts inside a convex surface).
    from weldcpp.cad import triangles

    bar = next(p for p in _round_trip(pipe_on_plate(hollow=False), tmp_path) if p.name == "pipe")
    v, f = triangles(bar.solid, deflection_m)
    r = np.hypot(v[:, 0] - PIPE_AXIS_XY[0], v[:, 1] - PIPE_AXIS_XY[1])
    on_side = (v[:, 2] > PLATE_TOP + 1e-9) & (v[:, 2] < PLATE_TOP + 0.15 - 1e-9)
    np.testing.assert_allclose(r[on_side], PIPE_R, atol=1e-9)
    tri = v[f]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    side = np.abs(normals[:, 2]) < 1e-9 * np.linalg.norm(normals, axis=1)  # the cylinder's side, not its ends
    assert side.sum() > 20
    for p in (tri.mean(axis=1), (tri[:, 0] + tri[:, 1]) / 2, (tri[:, 1] + tri[:, 2]) / 2):
        rp = np.hypot(p[:, 0] - PIPE_AXIS_XY[0], p[:, 1] - PIPE_AXIS_XY[1])
        assert np.all(rp <= PIPE_R + 1e-9)
        assert 0 < np.max(PIPE_R - rp[side]) <= deflection_m
    # closed and outward: the mesh's volume is the bar's
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6
    assert vol == pytest.approx(np.pi * PIPE_R**2 * 0.15, rel=2 * deflection_m / PIPE_R)
