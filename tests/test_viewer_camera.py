"""The viewer's default camera shows the seam and the robot (issue 13): checked against an
oracle of its own, not the camera module's model. Sight lines from the camera to the seam
samples are cast (trimesh) against the triangles the viewer draws, the scene's and the
robot's collision shapes at five poses of the run, and the robot's shapes are projected
with a pinhole camera at the page camera into the live viewer's canvas (the window of
tests/browser.py less the docked panel)."""

from __future__ import annotations

import browser
import numpy as np
import pytest
import trimesh
from trimesh.ray.ray_triangle import RayMeshIntersector
from weldcpp.viewer.camera import camera_view
from weldcpp.viewer.geometry import link_meshes, scene_object_mesh
from weldcpp.viewer.run import build_run

CANVAS_PX = (636, 680)  # the live viewer's canvas in a 1024 x 680 window, beside its panel
FOV_Y = np.radians(75.0)
SHORT_OF_SEAM_M = 0.01  # a sight line stops 1 cm short of the seam: it lies on the surfaces
SEEN_AT_LEAST = 0.85  # of the seam samples, at each pose checked
RUNS = [("case4", "A", "1.2"),  # the run: the seam at the tube behind the arm
        ("case1", "A", "1"), ("case3", "B", "1.1")]


def world_meshes(run, i: int, robot: bool = True) -> trimesh.Trimesh:
    parts = [scene_object_mesh(o) for o in run.case.scene_objects.values()]
    if robot:
        for link, m in link_meshes(run.model).items():
            m = m.copy()
            m.apply_transform(run.link_poses[link][i])
            parts.append(m)
    return trimesh.util.concatenate(parts)


def seen(mesh, eye, points, short_m: float) -> np.ndarray:
    """Whether the sight line from eye to each point reaches within short_m of it."""
    d = points - eye
    dist = np.linalg.norm(d, axis=1)
    locs, ray, _ = RayMeshIntersector(mesh).intersects_location(np.repeat(eye[None], len(points), 0),
                                                                d / dist[:, None], multiple_hits=True)
    out = np.ones(len(points), bool)
    if len(ray):
        out[np.unique(ray[np.linalg.norm(locs - eye, axis=1) < dist[ray] - short_m])] = False
    return out


@pytest.fixture(scope="module", params=RUNS, ids=["-".join(r) for r in RUNS])
def view(request):
    case, base, seam = request.param
    run = build_run(case, "ur_like", base, seam, "front")
    return run, *camera_view(run)


def upper_arm_in_link(run) -> np.ndarray:
    shapes = run.model.collision_geometry["link2"]
    return np.append(np.mean([np.asarray(s["origin"])[:3, 3] for s in shapes], axis=0), 1.0)


def poses(run) -> list[int]:
    n = run.samples
    return [0, n // 4, n // 2, 3 * n // 4, n - 1]


def test_the_seam_is_in_sight_as_the_robot_moves(view):
    run, eye, _ = view
    for i in poses(run):
        share = seen(world_meshes(run, i), eye, run.seam_points, SHORT_OF_SEAM_M).mean()
        assert share >= SEEN_AT_LEAST, f"{run.case.id}: at sample {i + 1} {share:.0%} of the seam is in sight"


def test_the_robot_is_in_the_picture_and_not_behind_the_scene(view):
    run, eye, target = view
    w, h = CANVAS_PX
    for i in poses(run):
        centres = np.array([run.link_poses[link][i][:3, 3] for link in link_meshes(run.model)])
        uv = browser.project(centres, eye, target, (0, 0, 1), FOV_Y, w, h)
        assert ((uv >= 0) & (uv < [w, h])).all(), f"{run.case.id}: at sample {i + 1} a link is off the picture"
        # The upper arm's middle, where the browser tests look for its colour.
        upper_arm = (run.link_poses["link2"][i] @ upper_arm_in_link(run))[:3]
        assert seen(world_meshes(run, i, robot=False), eye, upper_arm[None], 0.0).all(), \
            f"{run.case.id}: at sample {i + 1} the scene hides the upper arm"
    seam = browser.project(run.seam_points, eye, target, (0, 0, 1), FOV_Y, w, h)
    assert ((seam >= 0) & (seam < [w, h])).all(), f"{run.case.id}: the seam is not all in the picture"


# --- the camera's own geometry, against brute force --------------------------------------------

def test_segment_distance_against_dense_sampling():
    from weldcpp.viewer.camera import segment_distance

    rng = np.random.default_rng(13)
    t = np.linspace(0.0, 1.0, 401)[:, None]
    for k in range(60):
        p0, p1, q0, q1 = rng.normal(size=(4, 3))
        if k % 10 == 0:
            q1 = q0  # a point (a ball's capsule)
        if k % 10 == 1:
            q1 = q0 + 1e-3 * (p1 - p0)  # nearly parallel and short
        brute = np.linalg.norm((p0 + t * (p1 - p0))[:, None] - (q0 + t * (q1 - q0))[None], axis=2).min()
        got = float(segment_distance(p0, p1, q0, q1))
        assert got <= brute + 1e-12 and got == pytest.approx(brute, abs=5e-3), k


def test_blocked_against_trimesh():
    import weldcpp
    from weldcpp.viewer.camera import blocked, scene_triangles

    case = weldcpp.load_case(weldcpp.cases.bundled()[3])  # case 4: boxes and the tube mesh
    mesh = world_meshes(build_run(case, "ur_like", "A", "1.2", "front"), 0, robot=False)
    rng = np.random.default_rng(4)
    origin = np.array([-0.8, -0.9, 0.7])
    ends = rng.uniform([-0.4, -0.9, -0.3], [0.4, 0.1, 0.4], size=(300, 3))
    expected = ~seen(mesh, origin, ends, 0.0)
    assert 30 < expected.sum() < 270, "the segments should both cross the scene and miss it"
    assert (blocked(origin, ends, scene_triangles(case)) == expected).all()
