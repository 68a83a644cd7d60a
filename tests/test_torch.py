"""Torch frames (spec/welding.md): orthonormal and right-handed; the work angle, drag and
stick-out measured back from the sampled poses by geometry written here equal the
parameters within 1e-9, on lines and arcs; the camera sets the spin."""

import math

import numpy as np
import pytest
from weldcpp.path import WeldParams, sample_path
from weldcpp.seams import Arc, Line, Seam
from weldcpp.torch import torch_frames

TOL = 1e-9


def measure(path, t, n1, e1):
    """Work angle, drag and stick-out read off the path by the definitions of
    spec/welding.md: -z = w' = cos(drag) w - sin(drag) t with w = cos(tilt) e1 + sin(tilt) n1;
    the contact tip sits stick-out back from the weld tip along z. ``t``, ``n1``, ``e1`` are
    the hand-derived travel, surface-1 normal and in-surface direction at each sample."""
    z = path.poses[:, :3, 2]
    wp = -z
    drag = np.arcsin(np.einsum("ij,ij->i", z, t))
    tilt = np.arctan2(np.einsum("ij,ij->i", wp, n1), np.einsum("ij,ij->i", wp, e1))
    d = path.poses[:, :3, 3] - path.contact_tips[:, :3, 3]
    stick = np.linalg.norm(d, axis=1)
    along = np.einsum("ij,ij->i", d, z) / stick
    return tilt, drag, stick, along


def check_measured(path, t, n1, e1, tilt_deg, drag_deg, stick_out):
    tilt, drag, stick, along = measure(path, t, n1, e1)
    assert np.abs(tilt - math.radians(tilt_deg)).max() < TOL
    assert np.abs(drag - math.radians(drag_deg)).max() < TOL
    assert np.abs(stick - stick_out).max() < TOL and np.abs(along - 1).max() < TOL
    check_frames(path.poses[:, :3, :3])


def check_frames(R):
    eye = np.einsum("nji,njk->nik", R, R)
    assert np.abs(eye - np.eye(3)).max() < 1e-12
    assert np.abs(np.linalg.det(R) - 1).max() < 1e-12


@pytest.mark.parametrize("tilt_deg,drag_deg", [(45, 7), (40, -10), (50, 15), (42.5, 0)])
@pytest.mark.parametrize("n2,e1", [
    # Square plates: surface 1 the floor (n1 = +z), surface 2 the wall x = 0 (n2 = +x);
    # e1, in the floor and away from the joint, is +x (= n2).
    ((1, 0, 0), (1, 0, 0)),
    # A wall leaning over the floor by 30 deg (n2 has a -z part): e1 is still +x.
    ((math.cos(math.radians(30)), 0, -math.sin(math.radians(30))), (1, 0, 0)),
    # The wall on the other side, leaning away: e1 is -x.
    ((-math.cos(math.radians(20)), 0, math.sin(math.radians(20))), (-1, 0, 0)),
])
def test_line_angles_measured_back(tilt_deg, drag_deg, n2, e1):
    # A seam along +y at the foot of the wall.
    seam = Seam("s", (Line((0, -0.1, 0), (0, 0.2, 0), (0, 0, 1), n2),))
    p = WeldParams(tilt_deg=tilt_deg, drag_deg=drag_deg, stick_out_m=0.017)
    path = sample_path(seam, p)
    n = len(path)
    t, n1, e1 = np.tile([0, 1, 0], (n, 1)), np.tile([0, 0, 1], (n, 1)), np.tile(e1, (n, 1))
    check_measured(path, t, n1, e1, tilt_deg, drag_deg, 0.017)


def test_bisector_at_45_on_square_plates():
    # spec/welding.md: at 45 deg, no drag, on perpendicular plates the torch stands on
    # the bisector normalize(n1 + n2), the wire pointing into the joint.
    R = torch_frames([[0, 1, 0]], [[0, 0, 1]], [[1, 0, 0]], math.radians(45), 0.0)[0]
    assert np.allclose(R[:, 2], -np.array([1, 0, 1]) / math.sqrt(2), atol=1e-15)


def test_push_points_the_wire_ahead():
    R = torch_frames([[0, 1, 0]], [[0, 0, 1]], [[1, 0, 0]], math.radians(45), math.radians(7))[0]
    assert R[1, 2] > 0  # tool z has a +y (travel) part: pushing
    R = torch_frames([[0, 1, 0]], [[0, 0, 1]], [[1, 0, 0]], math.radians(45), math.radians(-7))[0]
    assert R[1, 2] < 0  # pulling


@pytest.mark.parametrize("sweep_deg", [90, -90, 200])
@pytest.mark.parametrize("tilt_deg,drag_deg", [(45, 7), (48, -5)])
def test_arc_angles_measured_back(sweep_deg, tilt_deg, drag_deg):
    # The pipe-on-plate circle (spec/cases.md, case 4): centre 0, axis +y, radius 0.15,
    # surface 1 the tube (radial normal), surface 2 the plate y = 0 (normal -y).
    arc = Arc((0, 0, 0), (0, 1, 0), (0, 0, -0.15), math.radians(sweep_deg), (0, 0, -1), (0, -1, 0))
    path = sample_path(Seam("q", (arc,)), WeldParams(tilt_deg=tilt_deg, drag_deg=drag_deg))
    pts = path.poses[:, :3, 3]
    assert np.abs(np.linalg.norm(pts, axis=1) - 0.15).max() < 1e-12 and np.abs(pts[:, 1]).max() < 1e-12
    radial = pts / 0.15
    # Travel: the radial direction turned by +90 deg about +y (x' = z, z' = -x) for a
    # positive sweep; the other way for a negative one.
    t = math.copysign(1, sweep_deg) * np.stack([radial[:, 2], np.zeros(len(pts)), -radial[:, 0]], axis=1)
    e1 = np.tile([0, -1, 0], (len(pts), 1))  # in the tube, away from the plate
    check_measured(path, t, radial, e1, tilt_deg, drag_deg, 0.015)


def test_arc_on_circle_and_normals_rotate():
    sweep = math.radians(135)
    arc = Arc((0.1, 0.2, 0.3), (0, 1, 0), (0.1, 0.2, 0.3 - 0.15), sweep, (0, 0, -1), (0, -1, 0))
    u = np.linspace(0, arc.length, 50)
    pts, t, n1, n2 = arc.evaluate(u)
    rel = pts - [0.1, 0.2, 0.3]
    assert np.abs(np.linalg.norm(rel, axis=1) - 0.15).max() < 1e-12  # on the circle
    assert np.abs(rel[:, 1]).max() < 1e-12  # in the plane normal to the axis
    # The angle turned is u / r (right-handed about +y: from -z towards -x).
    theta = u / 0.15
    expect = 0.15 * np.stack([-np.sin(theta), np.zeros_like(theta), -np.cos(theta)], axis=1)
    assert np.abs(rel - expect).max() < 1e-12
    assert np.abs(n1 - expect / 0.15).max() < 1e-12  # the tube's normal turns with the arc
    assert np.abs(n2 - [0, -1, 0]).max() < 1e-12  # the plate's stays (it is normal to the axis)
    assert np.abs(np.einsum("ij,ij->i", t, n1)).max() < 1e-12
    assert np.allclose(pts[-1] - [0.1, 0.2, 0.3], 0.15 * np.array([-math.sin(sweep), 0, -math.cos(sweep)]))


def test_arc_frames_turn_rigidly():
    # On an arc between surfaces of revolution the rule frame is the start frame turned
    # about the axis by the swept angle (Rodrigues, written here).
    arc = Arc((0, 0, 0), (0, 1, 0), (0, 0, -0.15), math.pi / 2, (0, 0, -1), (0, -1, 0))
    path = sample_path(Seam("q", (arc,)), WeldParams())
    R0 = path.poses[0, :3, :3]
    for i in (10, len(path) // 2, len(path) - 1):
        th = path.s[i] / 0.15
        Ry = np.array([[math.cos(th), 0, math.sin(th)], [0, 1, 0], [-math.sin(th), 0, math.cos(th)]])
        assert np.abs(path.poses[i, :3, :3] - Ry @ R0).max() < 1e-12


@pytest.mark.parametrize("drag_deg", [7, -10, 15])
def test_camera_front_behind_free(drag_deg):
    seam = Seam("s", (Line((0, 0, 0), (0.3, 0, 0), (0, 0, 1), (0, -1, 0)),))
    p = WeldParams(drag_deg=drag_deg)
    front, behind, free = (sample_path(seam, p, camera=c) for c in ("front", "behind", "free"))
    t = np.array([1.0, 0, 0])
    for path, sign in ((front, 1), (behind, -1)):
        x, z = path.poses[:, :3, 0], path.poses[:, :3, 2]
        # Tool x is the projection of t on the plane normal to z: along travel (front) or
        # against it (behind); |projection| = cos(drag) since t . z = sin(drag).
        assert np.abs(x @ t - sign * math.cos(math.radians(drag_deg))).max() < TOL
        assert np.abs(np.einsum("ij,ij->i", x, z)).max() < TOL
        assert np.abs(np.linalg.det(np.stack([x, np.tile(t, (len(x), 1)), z], axis=1))).max() < TOL
        check_frames(path.poses[:, :3, :3])
    # The camera does not move the wire.
    assert np.abs(front.poses[:, :3, 2:] - behind.poses[:, :3, 2:]).max() < 1e-15
    assert free.spin_free and not front.spin_free
    assert np.array_equal(free.poses, front.poses)


def test_bad_camera():
    with pytest.raises(ValueError, match="camera: expected one of front, behind, free, got 'side'"):
        torch_frames([[0, 1, 0]], [[0, 0, 1]], [[1, 0, 0]], 0.7, 0.1, camera="side")
