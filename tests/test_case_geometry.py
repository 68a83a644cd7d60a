"""Case 5's workpiece measured on the committed mesh files with trimesh, shapely and coal
(not with weldcpp): the HEA 300's root radii, the stiffener's snipes, where the seams end,
and base C's clearance from the beam. Every expected value is written here by hand from
spec/cases.md."""

from __future__ import annotations

import math
from pathlib import Path

import coal
import numpy as np
import pytest
import trimesh
import weldcpp
import yourdfpy
from collision_oracle import Placed, distance, in_contact, mesh_geometry, pose, transform
from shapely.geometry import Point, Polygon

ROOT = Path(__file__).resolve().parents[1]
MESHES = ROOT / "cases" / "meshes"
F32 = 2e-7  # STL stores float32 coordinates: about 1e-7 m at 1 m

# spec/cases.md, case 5 (EN 10365 HEA 300): h, b, web, flanges, root radius.
H, B, TW, TF, R = 0.290, 0.300, 0.0085, 0.014, 0.027
# The root fillets' centres in the (x, z) plane: tangent to the web face x = +-TW/2 and to
# a flange's inner face z = TF or H - TF.
CENTRES = [(sx * (TW / 2 + R), z) for sx in (1, -1) for z in (TF + R, H - TF - R)]
# The stiffener: x in [0.00425, 0.150], z in [0.014, 0.276], snipes of 0.035 m legs.
X0, X1, Z0, Z1, LEG = TW / 2, 0.150, TF, H - TF, 0.035


def load(name) -> trimesh.Trimesh:
    return trimesh.load(MESHES / name, force="mesh")


@pytest.fixture(scope="module")
def beam():
    return load("case5_hea300.stl")


@pytest.fixture(scope="module")
def stiffener():
    return load("case5_stiffener.stl")


def section_xz(mesh, y=0.0) -> list:
    """The closed loops of the mesh's section by the plane y = const, as (x, z) polygons."""
    sec = mesh.section(plane_origin=[0, y, 0], plane_normal=[0, 1, 0])
    # simplify: drop the points the section adds in the middle of straight edges.
    return [Polygon(loop[:, [0, 2]]).simplify(1e-9) for loop in sec.discrete]


def test_root_radius_of_the_beam(beam):
    (profile,) = section_xz(beam)
    pts = np.array(profile.exterior.coords[:-1])
    for cx, cz in CENTRES:
        # The profile's points near a fillet centre are the fillet's: all at R from it,
        # over the full quarter from the web face to the flange face.
        d = np.hypot(pts[:, 0] - cx, pts[:, 1] - cz)
        near = pts[d < R + 1e-3]
        assert len(near) >= 10
        assert np.abs(np.hypot(near[:, 0] - cx, near[:, 1] - cz) - R).max() < F32
        web = (math.copysign(TW / 2, cx), cz)  # tangent point on the web face
        flange = (cx, TF if cz < H / 2 else H - TF)  # tangent point on the flange face
        for tp in (web, flange):
            assert np.hypot(*(near - tp).T).min() < F32
        # The facets stay within 0.1 mm of the circle: points of the true arc are that
        # close to the profile's boundary, and the corner of the square (no fillet) is
        # inside the material.
        a0 = math.atan2(flange[1] - cz, flange[0] - cx)
        a1 = math.atan2(web[1] - cz, web[0] - cx)
        if abs(a1 - a0) > math.pi:  # the quarter that does not cross the +-pi cut
            a1 += math.copysign(2 * math.pi, a0 - a1)
        for a in np.linspace(a0, a1, 37):
            q = Point(cx + R * math.cos(a), cz + R * math.sin(a))
            assert profile.exterior.distance(q) < 1e-4
        corner = Point(math.copysign(TW / 2 + 1e-3, cx), flange[1] + (1e-3 if cz < H / 2 else -1e-3))
        assert profile.contains(corner)
        assert not profile.contains(Point(cx, cz))


def test_stiffener_snipes(stiffener):
    assert stiffener.is_watertight
    assert np.abs(stiffener.bounds - [[X0, -0.005, Z0], [X1, 0.005, Z1]]).max() < F32
    # The plate less two right triangles of legs 0.035, 0.01 m thick.
    assert abs(stiffener.volume - ((X1 - X0) * (Z1 - Z0) - LEG * LEG) * 0.010) < 1e-9
    (profile,) = section_xz(stiffener)
    corners = {tuple(np.round(c, 6)) for c in profile.exterior.coords[:-1]}
    expect = {(X0, Z0 + LEG), (X0 + LEG, Z0), (X1, Z0), (X1, Z1), (X0 + LEG, Z1), (X0, Z1 - LEG)}
    assert corners == {tuple(np.round(c, 6)) for c in expect}
    # Each snipe: legs of 0.035 along the web and along the flange, cut at 45 deg.
    for web_end, flange_end, corner in (((X0, Z0 + LEG), (X0 + LEG, Z0), (X0, Z0)),
                                        ((X0, Z1 - LEG), (X0 + LEG, Z1), (X0, Z1))):
        assert math.dist(web_end, corner) == pytest.approx(LEG, abs=1e-12)
        assert math.dist(flange_end, corner) == pytest.approx(LEG, abs=1e-12)
        dx, dz = np.subtract(flange_end, web_end)
        assert abs(abs(math.degrees(math.atan2(dz, dx))) - 45) < 1e-9
        # The cut corner is not in the plate.
        assert not profile.contains(Point(corner[0] + 0.01, corner[1] + (0.01 if corner[1] < 0.1 else -0.01)))


def test_snipes_clear_the_root_radius(beam, stiffener):
    # The stiffener touches the web and the flanges (welded there) but not the root fillets:
    # its section and the beam's overlap only along the faces (zero area), and the nearest
    # fillet material lies (0.05325 - 0.04525) / sqrt(2) = 5.66 mm from the cut, at the
    # fillet's tangent points; along the corner's bisector the arc is
    # (0.05325 - 0.03407) / sqrt(2) = 13.6 mm from the cut.
    (plate,), (profile,) = section_xz(stiffener), section_xz(beam)
    assert plate.intersection(profile).area < 1e-12
    pts = np.array(profile.exterior.coords[:-1])
    for cx, cz in CENTRES[:2]:  # the +x side's fillets, where the stiffener is
        d = np.hypot(pts[:, 0] - cx, pts[:, 1] - cz)
        arc = pts[d < R + 1e-3]
        gaps = np.array([plate.exterior.distance(Point(p)) for p in arc])
        assert gaps.min() == pytest.approx(0.008 / math.sqrt(2), abs=1e-6)
        assert gaps.max() == pytest.approx((0.05325 - (TW / 2 + R + TF + R - R * math.sqrt(2))) / math.sqrt(2),
                                           abs=1e-6)
        assert gaps.max() > 0.013


# Seam end points (spec/cases.md, case 5): all on the stiffener's +y face y = 0.005.
SEAM_ENDS = {"1": ((0.150, 0.005, 0.276), (0.03925, 0.005, 0.276)),
             "2": ((0.00425, 0.005, 0.241), (0.00425, 0.005, 0.049)),
             "3": ((0.03925, 0.005, 0.014), (0.150, 0.005, 0.014))}


def test_seam_ends_on_both_meshes(beam, stiffener):
    case = weldcpp.load_case(ROOT / "cases" / "case5_beam_stiffener.yaml")
    assert set(case.seams) == set(SEAM_ENDS)  # no chained "U"
    for name, (a, b) in SEAM_ENDS.items():
        seam = case.seam(name)
        (seg,) = seam.segments
        pts = seg.evaluate(np.array([0.0, seg.length / 2, seg.length]))[0]
        assert np.abs(pts[0] - a).max() < 1e-12 and np.abs(pts[2] - b).max() < 1e-12
        # The seam is the corner between the stiffener's face and the beam: each end and
        # the middle lie on both meshes' surfaces.
        for m in (beam, stiffener):
            _, dist, _ = trimesh.proximity.closest_point(m, pts)
            assert dist.max() < F32, name
    # Both ends of every seam are corners of the stiffener's +y face (the snipes stop them).
    face = {tuple(np.round(v, 6)) for v in stiffener.vertices if abs(v[1] - 0.005) < F32}
    assert {p for ends in SEAM_ENDS.values() for p in ends} <= face


def _base_link(robot):
    """The first link of the URDF (the base) and its collision shapes, read by yourdfpy."""
    urdf = yourdfpy.URDF.load(str(ROOT / "urdf" / f"{robot}.urdf"), load_meshes=False,
                              load_collision_meshes=False)
    link = urdf.link_map[urdf.base_link]
    shapes = []
    for c in link.collisions:
        assert c.geometry.cylinder is not None  # both robots: a cylinder 0.11 m across
        g = c.geometry.cylinder
        shapes.append((coal.Cylinder(g.radius, g.length), np.eye(4) if c.origin is None else np.asarray(c.origin)))
    return urdf.base_link, shapes


@pytest.mark.parametrize("robot", ["puma_like", "ur_like"])
def test_base_c_clears_the_bottom_flange(robot, beam):
    name, shapes = _base_link(robot)
    assert name == "base_link" and shapes
    beam_geom = Placed(mesh_geometry(beam.vertices, beam.faces), transform(np.eye(4)))

    def clearance(x):
        base = pose((x, 0.25, 0.0), (0, 0, -math.pi / 2))  # base C (spec/cases.md)
        out = math.inf
        for geom, origin in shapes:
            body = Placed(geom, transform(base @ origin))
            out = min(out, 0.0 if in_contact(body, beam_geom) else distance(body, beam_geom))
        return out

    # spec/cases.md: at x = 0.22 the 0.055 m base is 0.22 - 0.055 - 0.150 = 0.015 m from the
    # flange tip, beyond the 0.01 m margin; at the paper's 0.20 it is in the flange.
    assert clearance(0.22) == pytest.approx(0.015, abs=1e-6)
    assert clearance(0.22) >= 0.01
    assert clearance(0.20) <= 0.0
