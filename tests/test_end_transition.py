"""The contour's end transition (spec/welding.md "contour"): over end_transition_m of seam
centred on the arc's middle, the torch keeps its angle above the floor and its lean
direction turns at a constant rate from side 1.1's to side 1.2's through the outside of
the rib's end. Checked on case 3's seam "1" against hand geometry: the arc of radius
r = 0.01 about (0, -0.49) between two 0.24 m sides, the floor n1 = +z, tilt 45 deg, drag
7 deg; and the torch alone placed on every pose with coal (tests/torch_alone.py)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import weldcpp
import yaml
from collision_oracle import Placed, distance, transform
from torch_alone import CASE3, torch_shapes
from weldcpp.closest import candidates

ROOT = Path(__file__).resolve().parents[1]
CASE3_FILE = ROOT / "cases" / "case3_fillet_around_end.yaml"
R_END, SIDE = 0.01, 0.24
ARC = math.pi * R_END
CENTRE = np.array([0.0, -0.49, 0.0])
MID = SIDE + ARC / 2  # the arc's middle, where the window is centred
TILT, DRAG = math.radians(45), math.radians(7)
# Side 1.1's rule torch axis by hand: w' = cos(drag) (cos(tilt) e1 + sin(tilt) n1) - sin(drag) t
# with e1 = +x, n1 = +z, t = -y: its lean (horizontal part) is +x turned towards +y, and
# its angle above the floor asin(cos(drag) sin(tilt)) (45 deg at zero drag).
LEAN_1 = math.atan2(math.sin(DRAG), math.cos(DRAG) * math.cos(TILT))
ELEVATION = math.asin(math.cos(DRAG) * math.sin(TILT))


@pytest.fixture(scope="module")
def case3():
    return weldcpp.load_case(CASE3_FILE)


@pytest.fixture(scope="module", params=["front", "behind"])
def path(request, case3):
    return case3.path("1", camera=request.param)  # the default, end_transition_m = 0.20


def axes(path):
    """(N, 3) torch axes w (from the welding point towards the torch) = -tool z."""
    return -path.poses[:, :3, 2]


def lean_azimuth(path):
    """The lean's azimuth about +z (unwrapped along the path)."""
    w = axes(path)
    return np.unwrap(np.arctan2(w[:, 1], w[:, 0]))


def hand_travel_and_normal(s):
    """Travel t and the rib face's outward normal n2 at seam arc length s (by hand)."""
    if s <= SIDE:
        return np.array([0.0, -1.0, 0.0]), np.array([1.0, 0.0, 0.0])
    if s >= SIDE + ARC:
        return np.array([0.0, 1.0, 0.0]), np.array([-1.0, 0.0, 0.0])
    theta = -(s - SIDE) / R_END  # clockwise from +x seen from above
    n2 = np.array([math.cos(theta), math.sin(theta), 0.0])
    return np.cross(n2, [0.0, 0.0, 1.0]), n2


def in_window(path):
    (w0, w1), = path.end_transitions
    return (path.s >= w0) & (path.s <= w1)


def test_the_window_is_centred_on_the_arc(path):
    (w0, w1), = path.end_transitions
    assert abs(w0 - (MID - 0.10)) < 1e-12 and abs(w1 - (MID + 0.10)) < 1e-12
    assert path.transitions == ()  # no corner: the contour is an arc
    assert np.any(np.isclose(path.s, w0, atol=1e-12)) and np.any(np.isclose(path.s, w1, atol=1e-12))


def test_lean_turns_at_pi_over_020_through_the_outside(path):
    m = in_window(path)
    idx = np.flatnonzero(m)
    assert len(idx) > 100 and np.all(np.diff(idx) == 1)
    az, s = lean_azimuth(path), path.s
    # spec/welding.md: a constant rate of pi / 0.20 rad per metre, clockwise seen from above
    # (from +x through -y, the outside of the end, to -x), instead of 1 / r = 100 rad/m.
    rate = np.diff(az[idx]) / np.diff(s[idx])
    assert np.abs(rate - (-math.pi / 0.20)).max() < 1e-6
    # From side 1.1's lean to side 1.2's (the mirror image: 180 deg round), and the rules'
    # constant lean outside the window.
    assert abs(az[idx[0]] - LEAN_1) < 1e-9 and abs(az[idx[-1]] - (LEAN_1 - math.pi)) < 1e-9
    assert np.abs(az[: idx[0]] - LEAN_1).max() < 1e-9
    assert np.abs(az[idx[-1] + 1:] - (LEAN_1 - math.pi)).max() < 1e-9
    # Never across the plate: the lean points away from the rib face the bead is on
    # (+x on 1.1, the radial normal on the arc, -x on 1.2) at every sample.
    w = axes(path)
    away = np.array([w[i] @ hand_travel_and_normal(x)[1] for i, x in enumerate(s)])
    assert away.min() > 0


def test_work_angle_to_the_floor_is_kept(path, case3):
    # The angle of the torch axis above the floor, the same inside the window as on the
    # sides (asin(cos(drag) sin(tilt)) by hand: the sides' own, so nothing jumps at the
    # window's ends); 45 deg exactly at zero drag.
    elevation = np.arcsin(axes(path)[:, 2])
    assert np.abs(elevation - ELEVATION).max() < 1e-9
    level = case3.path("1", camera=path.camera, drag_deg=0)
    assert level.end_transitions == path.end_transitions
    assert np.abs(np.degrees(np.arcsin(axes(level)[:, 2])) - 45).max() < 1e-9


def test_spin_is_the_camera_rule_on_the_seams_travel(path):
    # Tool x: the seam's travel (by hand) projected on the plane normal to tool z, in front
    # of the pool or behind it; the drag is what that gives.
    sign = -1.0 if path.camera == "behind" else 1.0
    for s, T in zip(path.s[in_window(path)], path.poses[in_window(path)]):
        t, _ = hand_travel_and_normal(s)
        z = T[:3, 2]
        x = t - (t @ z) * z
        assert np.abs(T[:3, 0] - sign * x / np.linalg.norm(x)).max() < 1e-9, s


def test_sampling_limits_through_the_window(path):
    # spec/welding.md sampling: at most 0.5 deg of torch rotation and 2 mm between samples.
    R = path.poses[:, :3, :3]
    steps = 2 * np.arcsin(np.minimum(1.0, np.linalg.norm(R[1:] - R[:-1], axis=(1, 2)) / (2 * math.sqrt(2))))
    assert np.degrees(steps).max() <= 0.5 * (1 + 1e-9)
    assert np.linalg.norm(np.diff(path.poses[:, :3, 3], axis=0), axis=1).max() <= 0.002 * (1 + 1e-9)
    # The welding point stays on the seam: on the arc at radius r about the end's axis.
    p = path.poses[:, :3, 3]
    on_arc = (path.s > SIDE) & (path.s < SIDE + ARC)
    assert np.abs(np.linalg.norm(p[on_arc] - CENTRE, axis=1) - R_END).max() < 1e-12


def test_at_zero_the_arc_turns_the_torch_at_one_over_r(case3):
    # spec/welding.md: end_transition_m = 0 is the arc's radial normal, turning at v / r
    # (1 / r per metre) on the arc and not at all on the sides (the frames themselves are
    # checked against the hand rule frames in tests/test_path.py and tests/test_contour.py).
    path = case3.path("1", end_transition_m=0)
    assert path.end_transitions == ()
    az, s = lean_azimuth(path), path.s
    arc = np.flatnonzero((s >= SIDE - 1e-12) & (s <= SIDE + ARC + 1e-12))
    assert np.abs(np.diff(az[arc]) / np.diff(s[arc]) - (-1 / R_END)).max() < 1e-6
    assert np.abs(az[s <= SIDE] - LEAN_1).max() < 1e-9
    assert np.abs(az[s >= SIDE + ARC] - (LEAN_1 - math.pi)).max() < 1e-9


def test_a_case_file_without_the_field_gets_the_default(tmp_path, case3):
    # Optional in the schema with the spec's default (0.20, range 0..0.20): a case file
    # written before it loads and turns the torch over the same window.
    data = yaml.safe_load(CASE3_FILE.read_text())
    del data["welding"]["end_transition_m"]
    old = tmp_path / "case3_old.yaml"
    old.write_text(yaml.safe_dump(data))
    w = weldcpp.load_case(old).welding.end_transition_m
    assert (w.default, w.min, w.max) == (0.20, 0, 0.20)
    assert weldcpp.load_case(old).path("1").end_transitions == case3.path("1").end_transitions
    with pytest.raises(ValueError, match=r"end_transition_m = 0.25 is outside its range \[0(\.0)?, 0.2\]"):
        case3.path("1", end_transition_m=0.25)


@pytest.mark.parametrize("robot", ["puma_like", "ur_like"])
def test_torch_never_reaches_into_the_rib(robot, path):
    # The torch's body (the URDF's "torch" link: its tube and neck) at every sampled pose
    # of the default window stays out of the rib (box and rounded end, by hand), with
    # coal's exact distances. Not by the 0.01 m margin of the collision rule: the lean
    # turning over 0.20 m brings it within 1.7 mm (PUMA-like) and 5.6 mm (UR-like) of the
    # rounded end on side 1.2 (the nozzle, which may touch the workpiece, is left out).
    (parts,) = [torch_shapes(robot)["torch"]]
    rib = {k: CASE3[k] for k in ("rib", "rib_end")}
    worst = math.inf
    for tip in path.contact_tips:
        for geom, origin in parts:
            body = Placed(geom, transform(tip @ origin))
            worst = min(worst, *(distance(body, ob) for ob in rib.values()))
    assert worst > 0
    print(f"{robot} {path.camera}: the torch comes within {worst:.4f} m of the rib")


def test_closest_feasible_varies_the_end_transition(case3):
    # spec/welding.md: the closest-feasible search varies the end transition over
    # [0, 0.20] m like the corner transition, where the seam has a contour arc.
    cands = candidates(case3, "1", "front")
    kept = [c for c in cands if c[0] == 0]
    assert np.allclose(sorted({c[6] for c in kept}), [0.0, 0.05, 0.10, 0.15, 0.20], rtol=0, atol=1e-12)
    assert {c[6] for c in cands if c[0] == 1} == {0.20}  # the free spin: the defaults only
    assert cands[0][1:] == (0.0, "front", 45.0, 7.0, 0.20, 0.20)
    # The distance by hand: |d end| / 0.20 (tilt, drag and the corner transition at their
    # defaults), and at one distance the longer window first.
    for c in kept:
        if c[3:6] == (45.0, 7.0, 0.20):
            assert abs(c[1] - abs(c[6] - 0.20) / 0.20) < 1e-12
    d = [c for c in kept if abs(c[1] - 0.25) < 1e-12]
    assert d and all(x[6] >= y[6] for x, y in zip(d, d[1:]) if x[2:5] == y[2:5])
    # A seam without a contour arc (side 1.1 alone) keeps the default.
    assert {c[6] for c in candidates(case3, "1.1", "front")} == {0.20}


def test_the_schema_keeps_the_range_within_0_and_020(tmp_path):
    # spec/welding.md "contour": end_transition_m in [0, 0.20] m; a case file's range
    # beyond it is the file's error, naming the field.
    data = yaml.safe_load(CASE3_FILE.read_text())
    data["welding"]["end_transition_m"] = {"default": 0.3, "min": 0, "max": 0.3}
    bad = tmp_path / "case3_bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(ValueError, match=r"welding.end_transition_m: range \[0(\.0)?, 0.3\] must lie in \[0, 0.2\]"):
        weldcpp.load_case(bad)
