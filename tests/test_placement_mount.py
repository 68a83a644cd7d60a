"""Mount surfaces (spec/placement.md "Where a base may go"): placements stay on the face,
a base off its face or overlapping another object is infeasible with the reason "base"
(never an exception), each against the case file's dimensions worked by hand."""

import math

import numpy as np
import pytest
import weldcpp
from weldcpp.evaluation import evaluate
from weldcpp.placement.mount import mount_of
from weldcpp.placement.tasks import PlacementTask, run_task
from weldcpp.study import resolve_case

R = 0.055  # both URDFs: the base link's collision cylinder (spec/robots.md: ~0.11 m actuators)


def _case(cid):
    return weldcpp.load_case(resolve_case(cid))


def _task(cid, base, u, v, seam, robot="puma_like"):
    return run_task(PlacementTask(str(resolve_case(cid)), robot, base, u, v, seam, "front"))


def test_plane_placements_slide_along_the_wall():
    # Case 2: base A on the wall x = 0, its z along world +x (pitch pi/2): base x is world -z,
    # base y world +y. Placement (0.1, -0.2) is 0.1 m lower and 0.2 m along -y, on the wall.
    m = mount_of(_case("case2"), "A", "ur_like")
    T = m.pose(0.1, -0.2)
    np.testing.assert_allclose(T[:3, 3], [0.0, -0.2, 0.7], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], m.base_pose[:3, :3], atol=1e-12)
    assert m.kind == "plane" and m.units == ("m", "m")


def test_tube_placements_roll_round_the_axis():
    # Case 4: base A on top of the tube (axis the world y axis, radius 0.15 m).
    m = mount_of(_case("case4"), "A", "puma_like")
    assert m.kind == "tube" and m.half_length == pytest.approx(0.4)
    T = m.pose(0.1, 30.0)
    p, z = T[:3, 3], T[:3, 2]
    assert math.hypot(p[0], p[2]) == pytest.approx(0.15, abs=1e-9)  # still on the surface
    np.testing.assert_allclose(z, [p[0] / 0.15, 0.0, p[2] / 0.15], atol=1e-9)  # z radial
    # v is right-handed about the tube's axis (0, s, 0): a turn s v about +y, which takes the
    # top (0, 0, r) to (r sin(s v), 0, r cos(s v)).
    assert math.degrees(math.atan2(p[0], p[2])) == pytest.approx(30.0 * np.sign(m.axis[1]), abs=1e-9)
    assert abs(p[1] - (-0.5)) == pytest.approx(0.1)


def test_the_papers_base_is_placement_zero():
    case = _case("case1")
    m = mount_of(case, "A", "ur_like")
    assert np.array_equal(m.pose(0.0, 0.0), case.bases["A"].pose)
    r = _task("case1", "A", 0.0, 0.0, "1", "ur_like")
    assert r["reason"] is None
    assert r["value"] == evaluate(case, "ur_like", "A", "1", "front").criterion.value


def test_off_the_pedestal_is_base_infeasible():
    # Case 3: the pedestal's top is 0.25 m square, centred under base A: the 0.055 m
    # footprint fits while |offset| <= 0.125 - 0.055 = 0.07 m.
    assert _task("case3", "A", 0.10, 0.0, "1")["reason"] == "base"
    assert _task("case3", "A", 0.0, -0.075, "1")["reason"] == "base"
    m = mount_of(_case("case3"), "A", "puma_like")
    assert m.on_face(0.069, 0.069) and not m.on_face(0.071, 0.0)


def test_off_the_end_of_the_tube_is_base_infeasible():
    # Case 4: the tube spans y in [-0.8, 0]; base A at y = -0.5: its footprint leaves the
    # tube when the centre passes y = -0.8 + 0.055 or y = -0.055.
    m = mount_of(_case("case4"), "A", "puma_like")
    toward_end = -np.sign(m.axis[1])  # u > 0 along the axis; this sign of u goes to y = -0.8
    assert m.on_face(toward_end * 0.24, 0.0) and not m.on_face(toward_end * 0.25, 0.0)
    assert m.on_face(-toward_end * 0.44, 0.0) and not m.on_face(-toward_end * 0.45, 0.0)
    assert _task("case4", "A", toward_end * 0.3, 0.0, "1.1")["reason"] == "base"


def test_overlapping_a_plate_is_base_infeasible():
    # Case 1: base A at (0.5, -0.3) facing -x (yaw pi): u moves it to x = 0.5 - u. Plate P2
    # ends at x = 0: the footprint's edge at 0.5 - u - 0.055 is within the 0.01 m margin
    # beyond u = 0.435.
    r = _task("case1", "A", 0.44, 0.0, "1")
    assert r["reason"] == "base" and "P2" in r["why"] and r["value"] == 0.0
    assert _task("case1", "A", 0.43, 0.0, "1")["reason"] is None


def test_the_beam_flange_is_a_mesh_face():
    # Case 5: base A on the HEA 300's top flange (a mesh): 0.300 m wide (x), 2 m long (y).
    m = mount_of(_case("case5"), "A", "puma_like")
    assert m.kind == "plane"
    assert m.on_face(0.15 - R - 0.002, 0.0) and not m.on_face(0.15 - R + 0.002, 0.0)
    assert m.on_face(0.0, 1.0 - R - 0.002) and not m.on_face(0.0, 1.0 - R + 0.002)
    assert _task("case5", "A", 0.12, 0.0, "2")["reason"] == "base"


def test_a_base_not_on_its_mount_is_a_clear_error(tmp_path):
    text = resolve_case("case1").read_text().replace("[0.5, -0.3, 0.0], rpy_deg: [0, 0, 180]",
                                                     "[0.5, -0.3, 0.2], rpy_deg: [0, 0, 180]")
    path = tmp_path / "floating.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"floating.yaml: bases.A: not on a face of its mount 'floor'"):
        mount_of(weldcpp.load_case(path), "A", "puma_like")


@pytest.mark.parametrize("extra, message", [
    (["--grid-step", "0"], "--span-m must be >= 0 and --grid-step > 0 (got 0.2 and 0.0)"),
    (["--base", "Z"], "case case1: unknown base 'Z'; bases: A"),
    (["--jobs", "-1"], "--jobs: expected 0 (in this process) or more workers, got -1"),
])
def test_bad_place_arguments_are_named(extra, message, tmp_path, capsys):
    from weldcpp.cli import main

    args = ["place", "case1", "--robot", "ur_like", "--base", "A", "--out", str(tmp_path), "--quiet", *extra]
    assert main(args) == 2
    assert message in capsys.readouterr().err
    assert not any(tmp_path.glob("placement_*"))  # nothing written
