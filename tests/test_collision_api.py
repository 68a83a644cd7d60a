"""The Python API of Scene: check and check_batch agree, bases and robots share one scene,
arrays are checked for shape, and bad arguments raise ValueError."""

import math
import threading

import numpy as np
import pytest
import trimesh
import weldcpp
from collision_oracle import pose

BASES = [pose((0.5, -0.3, 0.0), (0, 0, math.pi)), pose((0.0, 0.0, 0.8), (0, math.pi / 2, 0)), np.eye(4)]


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    path = tmp_path_factory.mktemp("api") / "plate.stl"
    path.write_bytes(trimesh.creation.box(extents=(1.0, 0.01, 1.2)).export(file_type="stl"))
    s = weldcpp.Scene()
    s.add_box("floor", [3, 3, 0.1], pose((0, 0, -0.05)))
    s.add_mesh("P1", path, pose((0.5, 0.005, 0.6)))
    s.add_cylinder("tube", 0.15, 0.8, pose((0, -0.4, 0.15), (math.pi / 2, 0, 0)))
    return s


def test_exported():
    assert {"Scene", "CheckResult", "CollisionPair", "load_mesh"} <= set(weldcpp.__all__)


def test_batch_matches_single_checks(scene, robot, rng):
    Q = rng.uniform(-math.pi, math.pi, (60, 6))
    for base in BASES:
        ok = scene.check_batch(robot, Q, base, mount="floor")
        assert ok.shape == (60,) and ok.dtype == bool
        assert list(ok) == [scene.check(robot, q, base, mount="floor").ok for q in Q]
    # One base per row.
    per_row = np.array([BASES[i % 3] for i in range(60)])
    ok = scene.check_batch(robot, Q, per_row, mount="floor")
    assert list(ok) == [scene.check(robot, q, BASES[i % 3], mount="floor").ok for i, q in enumerate(Q)]


def test_non_contiguous_input(scene, robot, rng):
    big = rng.uniform(-math.pi, math.pi, (40, 12))
    Q = big[:, ::2]
    assert not Q.flags.c_contiguous
    np.testing.assert_array_equal(scene.check_batch(robot, Q, BASES[0]), scene.check_batch(robot, Q.copy(), BASES[0]))
    base_f = np.asfortranarray(BASES[1])
    assert scene.check(robot, Q[0], base_f).ok == scene.check(robot, Q[0].copy(), BASES[1]).ok


def test_scene_reused_for_many_bases_and_robots(scene, rng):
    robots = [weldcpp.robots.load(n) for n in ("puma_like", "ur_like")]
    Q = rng.uniform(-math.pi, math.pi, (20, 6))
    first = [[scene.check_batch(r, Q, b) for b in BASES] for r in robots]
    # Interleaving robots and bases changes nothing: the scene holds no per-query state.
    for _ in range(2):
        for ri in (1, 0):
            for bi in (2, 0, 1):
                np.testing.assert_array_equal(scene.check_batch(robots[ri], Q, BASES[bi]), first[ri][bi])


def test_result_fields(scene, robot):
    res = scene.check(robot, np.zeros(6), np.eye(4), report="all", exact=True)
    assert not res.ok and not bool(res)
    names = {(p.a, p.b) for p in res.pairs}
    assert ("base_link", "floor") in names
    a, b, d = res.pairs[0]
    assert isinstance(a, str) and isinstance(b, str) and d <= 0.01
    assert res.min_distance == min(p.distance for p in res.pairs)
    assert "CollisionPair" in repr(res.pairs[0]) and "CheckResult" in repr(res)
    assert scene.object_names == ["floor", "P1", "tube"] and "tube" in scene and len(scene) == 3


def test_first_reports_one_pair(scene, robot):
    q = np.zeros(6)
    assert len(scene.check(robot, q, np.eye(4)).pairs) == 1
    assert scene.check(robot, q, np.eye(4), margin=0.01).pairs[0].a == "base_link"


def test_batch_from_two_threads(scene, robot, rng):
    # check_batch releases the GIL (py::gil_scoped_release around its loop), so two threads
    # run batches at once on one scene: both finish with the single-thread answer.
    Q = rng.uniform(-math.pi, math.pi, (300, 6))
    expected = scene.check_batch(robot, Q, BASES[0])
    out = [None, None]

    def run(i):
        out[i] = scene.check_batch(robot, Q, BASES[0])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for o in out:
        np.testing.assert_array_equal(o, expected)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda s, r: s.check(r, np.zeros(5)), r"q: expected shape \(6,\)"),
        (lambda s, r: s.check(r, np.zeros((2, 6))), "use check_batch"),
        (lambda s, r: s.check(r, [0, 0, np.nan, 0, 0, 0]), "finite"),
        (lambda s, r: s.check(r, np.zeros(6), np.eye(3)), r"base_pose: expected a \(4, 4\) pose"),
        (lambda s, r: s.check(r, np.zeros(6), 2 * np.eye(4)), "last row|rotation"),
        (lambda s, r: s.check(r, np.zeros(6), margin=-0.01), "margin"),
        (lambda s, r: s.check(r, np.zeros(6), mount="ceiling"), "mount: .*'ceiling'.*floor, P1, tube"),
        (lambda s, r: s.check(r, np.zeros(6), report="some"), "report"),
        (lambda s, r: s.check_batch(r, np.zeros(6)), r"q: expected shape \(N, 6\)"),
        (lambda s, r: s.check_batch(r, np.zeros((3, 6)), np.zeros((2, 4, 4))), "base_pose"),
        (lambda s, r: s.check_batch(r, np.full((2, 6), np.inf)), "row 0"),
    ],
)
def test_bad_query_arguments(scene, robot, call, match):
    with pytest.raises(ValueError, match=match):
        call(scene, robot)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda s: s.add_box("floor", [1, 1, 1], np.eye(4)), "already has an object named 'floor'"),
        (lambda s: s.add_box("", [1, 1, 1], np.eye(4)), "non-empty name"),
        (lambda s: s.add_box("b", [1, -1, 1], np.eye(4)), "box size"),
        (lambda s: s.add_box("b", [1, 1], np.eye(4)), r"size: expected shape \(3,\)"),
        (lambda s: s.add_cylinder("c", 0.0, 1.0, np.eye(4)), "cylinder radius"),
        (lambda s: s.add_sphere("c", math.nan, np.eye(4)), "sphere radius"),
        (lambda s: s.add_mesh("m", "x.stl", scale=-1.0), "scale"),
        (lambda s: s.add_mesh("m", "x.stl", scale=[1, 2]), "scale"),
    ],
)
def test_bad_scene_arguments(call, match):
    s = weldcpp.Scene()
    s.add_box("floor", [3, 3, 0.1], np.eye(4))
    with pytest.raises(ValueError, match=match):
        call(s)
    assert len(s) == 1
