"""Scene.check distances against values derived by hand (a probe robot carries one shape),
and the margin switching exactly at 0.01 m."""

import math

import numpy as np
import pytest
import trimesh
import weldcpp
from collision_oracle import pose
from collision_probe import probe

Q0 = np.zeros(6)
SLAB = (np.array([2.0, 2.0, 0.1]), pose((0, 0, -0.05)))  # plane-like slab, top face z = 0


def slab_scene():
    s = weldcpp.Scene()
    s.add_box("slab", *SLAB)
    return s


@pytest.mark.parametrize("tilt", [0.0, 0.3, 1.0, math.pi / 2, 2.5])
@pytest.mark.parametrize("gap", [0.004, 0.0099, 0.0101, 0.02, 0.3])
def test_cylinder_against_plane(tilt, gap):
    r, L = 0.05, 0.4
    robot = probe(f'<cylinder radius="{r}" length="{L}"/>')
    # The lowest point of a cylinder tilted by `tilt` from the vertical is L/2 |cos| + r |sin|
    # below its centre.
    h = gap + L / 2 * abs(math.cos(tilt)) + r * abs(math.sin(tilt))
    base = pose((0.1, -0.2, h), (0, tilt, 0.4))
    res = slab_scene().check(robot, Q0, base, exact=True)
    assert res.min_distance == pytest.approx(gap, abs=1e-6)
    assert res.ok == (gap >= 0.01)
    assert (res.nearest.a, res.nearest.b) == ("link6", "slab")


@pytest.mark.parametrize("depth", [0.001, 0.02])
def test_cylinder_into_plane_reports_the_depth(depth):
    robot = probe('<cylinder radius="0.05" length="0.4"/>')
    res = slab_scene().check(robot, Q0, pose((0, 0, 0.2 - depth)), exact=True)
    assert not res.ok
    assert res.pairs[0].distance == pytest.approx(-depth, abs=1e-6)


@pytest.mark.parametrize("x", [0.2, 0.25, 0.5])
def test_box_against_box_edge_on(x):
    # A 0.1 m cube turned 45 deg about z, centred at (x, 0, 0), faces a 0.2 m cube at the
    # origin: its vertical edge, 0.05 sqrt(2) from its centre, is nearest the face x = 0.1.
    robot = probe('<box size="0.1 0.1 0.1"/>')
    s = weldcpp.Scene()
    s.add_box("block", [0.2, 0.2, 0.2], np.eye(4))
    res = s.check(robot, Q0, pose((x, 0.0, 0.03), (0, 0, math.pi / 4)), exact=True)
    assert res.min_distance == pytest.approx(x - 0.1 - 0.05 * math.sqrt(2), abs=1e-6)


def test_box_against_box_corner_to_corner():
    # Axis-aligned cubes offset diagonally: the distance is between corners, |(dx, dy, dz)|.
    robot = probe('<box size="0.1 0.1 0.1"/>')
    s = weldcpp.Scene()
    s.add_box("block", [0.2, 0.2, 0.2], np.eye(4))
    gap = np.array([0.03, 0.04, 0.012])
    res = s.check(robot, Q0, pose(0.1 + 0.05 + gap), exact=True)
    assert res.min_distance == pytest.approx(np.linalg.norm(gap), abs=1e-6)


def box_point_distance(p, half):
    return float(np.linalg.norm(np.maximum(np.abs(p) - half, 0.0)))


@pytest.mark.parametrize("centre", [(0.3, 0.0, 0.0), (0.3, 0.2, 0.0), (0.25, 0.19, 0.13), (0.0, 0.0, -0.115)])
def test_sphere_against_mesh_box(tmp_path, centre):
    extents = np.array([0.4, 0.3, 0.2])
    mesh = trimesh.creation.box(extents=extents)
    path = tmp_path / "block.stl"
    mesh.export(path)
    offset = np.array([0.5, -0.1, 0.3])
    s = weldcpp.Scene()
    s.add_mesh("block", path, pose(offset))
    r = 0.03
    robot = probe(f'<sphere radius="{r}"/>')
    res = s.check(robot, Q0, pose(offset + centre), exact=True)
    expected = box_point_distance(np.array(centre), extents / 2) - r
    # A mesh surface crossed reports 0: FCL gives no reliable mesh penetration depth.
    assert res.min_distance == pytest.approx(max(expected, 0.0), abs=1e-6)
    assert res.ok == (expected >= 0.01)


def test_sphere_against_curved_mesh_matches_trimesh(tmp_path, rng):
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.2)
    path = tmp_path / "ball.ply"
    mesh.export(path)
    s = weldcpp.Scene()
    s.add_mesh("ball", path)
    r = 0.02
    robot = probe(f'<sphere radius="{r}"/>')
    for _ in range(30):
        c = rng.normal(size=3)
        c *= rng.uniform(0.23, 0.4) / np.linalg.norm(c)
        _, dist, _ = trimesh.proximity.closest_point(mesh, c[None])
        res = s.check(robot, Q0, pose(c), exact=True)
        assert res.min_distance == pytest.approx(dist[0] - r, abs=1e-6)


@pytest.mark.parametrize("delta", [-1e-9, 1e-9])
def test_margin_switches_exactly_at_one_centimetre(delta):
    # Sphere over the slab: FCL's sphere-box distance is closed-form, so the switch is sharp.
    r = 0.05
    robot = probe(f'<sphere radius="{r}"/>')
    s = slab_scene()
    res = s.check(robot, Q0, pose((0.3, 0.2, r + 0.01 + delta)), report="all")
    assert res.ok == (delta > 0)
    if delta < 0:
        assert [(p.a, p.b) for p in res.pairs] == [("link6", "slab")]
        assert res.pairs[0].distance == pytest.approx(0.01 + delta, abs=1e-12)
        assert res.min_distance == res.pairs[0].distance
    else:
        assert res.pairs == [] and res.min_distance == math.inf
    # The margin is the caller's: 2 cm flags the same pose, 0 only contact.
    assert not s.check(robot, Q0, pose((0.3, 0.2, r + 0.015)), margin=0.02).ok
    assert s.check(robot, Q0, pose((0.3, 0.2, r + 0.001)), margin=0.0).ok


@pytest.mark.parametrize("delta", [-1e-7, 1e-7])
def test_margin_switch_for_a_cylinder(delta):
    robot = probe('<cylinder radius="0.05" length="0.4"/>')
    tilt = 0.7
    h = 0.01 + delta + 0.2 * math.cos(tilt) + 0.05 * math.sin(tilt)
    assert slab_scene().check(robot, Q0, pose((0, 0, h), (tilt, 0, 0))).ok == (delta > 0)
