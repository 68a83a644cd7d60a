"""Case 3's contour (spec/welding.md "contour"; spec/cases.md case 3): the torch frame along
seam "1" measured back from the sampled path with scipy and plain geometry, and the torch
alone (torch, nozzle, camera from the URDF files, no arm) placed on every pose with coal:
some spin about tool z keeps it 0.01 m clear of the workpiece. Expected values are the
spec's: v = 0.015 m/s, +15 % on the arc of radius r = 0.01 about (0, -0.49), 45 deg tilt,
7 deg drag, 0.015 m stick-out."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
import weldcpp
from collision_oracle import MARGIN, Placed, mesh_geometry, transform
from scipy.spatial.transform import Rotation
from torch_alone import CASE3, box, clearance, torch_shapes

ROOT = Path(__file__).resolve().parents[1]
V, FACTOR, R_END = 0.015, 1.15, 0.01
CENTRE = np.array([0.0, -0.49, 0.0])
SIDE = 0.24  # each flat side, y from -0.25 to -0.49
ARC = math.pi * R_END
ROBOTS = ["puma_like", "ur_like"]


@pytest.fixture(scope="module")
def case3():
    return weldcpp.load_case(ROOT / "cases" / "case3_fillet_around_end.yaml")


@pytest.fixture(scope="module", params=["front", "behind"])
def path(request, case3):
    # spec/welding.md "contour", on the arc: end_transition_m = 0 keeps the rule frames
    # turning at v / r (the default 0.20 spreads the turn: tests/test_end_transition.py).
    return case3.path("1", camera=request.param, end_transition_m=0)


def on_arc(path):
    """Samples on the arc, its two ends included (by arc length, from the hand lengths)."""
    return (path.s >= SIDE - 1e-12) & (path.s <= SIDE + ARC + 1e-12)


def test_torch_frame_is_continuous(path):
    R = Rotation.from_matrix(path.poses[:, :3, :3])
    steps = (R[:-1].inv() * R[1:]).magnitude()
    assert np.degrees(steps).max() <= 0.5 + 1e-9
    # The path goes round the end: from travel -y to travel +y, through the tip y = -0.50
    # (a sample within r (1 - cos(0.25 deg)) = 1e-7 m of it: samples are 0.5 deg apart).
    p = path.poses[:, :3, 3]
    assert -0.50 - 1e-12 <= p[:, 1].min() < -0.50 + 1e-6
    assert path.transitions == ()


def test_torch_turns_about_the_vertical_at_v_over_r(path):
    m = on_arc(path)
    idx = np.flatnonzero(m)
    assert len(idx) > 10 and np.all(np.diff(idx) == 1)
    R = Rotation.from_matrix(path.poses[idx, :3, :3])
    rel = R[1:] * R[:-1].inv()  # world-frame rotation from one sample to the next
    rotvec = rel.as_rotvec()
    angle = np.linalg.norm(rotvec, axis=1)
    axis = rotvec / angle[:, None]
    # About the world vertical: clockwise seen from above (+x, -y, -x: the sweep is -180 deg).
    assert np.abs(axis - [0, 0, -1]).max() < 1e-6
    dt = np.diff(path.times[idx])
    assert np.abs(angle / dt - V * FACTOR / R_END).max() < 1e-6  # 1.725 rad/s
    assert abs(V * FACTOR / R_END - 1.725) < 1e-12
    # In all the torch turns 180 deg on the arc.
    assert abs(angle.sum() - math.pi) < 1e-9


def test_tilt_drag_and_stick_out_on_the_arc(path):
    m = on_arc(path)
    p = path.poses[m, :3, 3]
    z = path.poses[m, :3, 2]
    # The rule's inputs, by hand: n1 = +z (floor), n2 radial in the horizontal plane (the
    # rounded end), t the clockwise tangent.
    radial = p - CENTRE
    assert np.abs(np.linalg.norm(radial, axis=1) - R_END).max() < 1e-12 and np.abs(p[:, 2]).max() == 0
    n2 = radial / np.linalg.norm(radial, axis=1, keepdims=True)
    n1 = np.array([0.0, 0.0, 1.0])
    t = np.cross(n2, n1)
    # spec/welding.md: w' = -tool z = cos(beta) w - sin(beta) t, w = cos(alpha) e1 + sin(alpha) n1
    # with e1 = n2 (perpendicular plates).
    wp = -z
    drag = np.degrees(np.arcsin(-(wp * t).sum(axis=1)))
    w = wp + (wp * t).sum(axis=1)[:, None] * t
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    tilt = np.degrees(np.arctan2(w @ n1, (w * n2).sum(axis=1)))
    assert np.abs(tilt - 45).max() < 1e-9
    assert np.abs(drag - 7).max() < 1e-9
    # Stick-out: the contact tip is 0.015 m back from the weld point along tool z.
    d = p - path.contact_tips[m, :3, 3]
    assert np.abs((d * z).sum(axis=1) - 0.015).max() < 1e-9
    assert np.abs(np.cross(d, z)).max() < 1e-12


# --- the torch alone (tests/torch_alone.py) ----------------------------------------------

@pytest.mark.parametrize("robot", ROBOTS)
def test_torch_alone_clears_the_rib_around_its_end(robot, case3):
    shapes = torch_shapes(robot)
    # On the arc (end_transition_m = 0, as the frames above). With the default 0.20 m the
    # torch's own body comes within the margin of the rib's end on side 1.2, though never
    # into it (tests/test_end_transition.py).
    path = case3.path("1", camera="front", end_transition_m=0)
    keep = on_arc(path) | (np.arange(len(path)) % 3 == 0)
    keep[-1] = True
    worst = (math.inf, None, None)
    for i in np.flatnonzero(keep):
        per_spin = clearance(shapes, CASE3, path.contact_tips[i])
        d, who = max(per_spin, key=lambda x: x[0])
        assert d >= MARGIN, f"sample {i} (s = {path.s[i]:.4f}): best spin leaves {d:.4f} m, closest {who}"
        if d < worst[0]:
            worst = (d, who, path.s[i])
    print(f"{robot}: case 3 seam 1, smallest best-spin clearance {worst[0]:.4f} m at s = {worst[2]:.4f} ({worst[1]})")


def _mesh(name):
    m = trimesh.load(ROOT / "cases" / "meshes" / name, force="mesh")
    return Placed(mesh_geometry(m.vertices, m.faces), transform(np.eye(4)))


@pytest.mark.parametrize("robot", ROBOTS)
def test_torch_alone_clears_the_beam_at_the_seam_ends(robot):
    case5 = weldcpp.load_case(ROOT / "cases" / "case5_beam_stiffener.yaml")
    objects = {"beam": _mesh("case5_hea300.stl"), "stiffener": _mesh("case5_stiffener.stl"),
               "floor": box((-1.5, -1.5, -0.02), (1.5, 1.5, 0))}
    shapes = torch_shapes(robot)
    for seam in ("1", "2", "3"):
        path = case5.path(seam, camera="front")
        for i in (0, len(path) - 1):
            d, who = max(clearance(shapes, objects, path.contact_tips[i]), key=lambda x: x[0])
            print(f"{robot}: case 5 seam {seam} sample {i}: best-spin clearance {d:.4f} m ({who})")
            assert d >= MARGIN, f"seam {seam} sample {i}: best spin leaves {d:.4f} m, closest {who}"
