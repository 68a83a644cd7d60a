"""Scene.check against an independent oracle (yourdfpy FK + coal, tests/collision_oracle.py)
on random configurations of both robots in the scene of case 1 (spec/cases.md): the same
verdict, the same offending pairs, the same minimum distance within 1e-6 m."""

import math

import coal
import numpy as np
import pytest
import trimesh
import weldcpp
from collision_oracle import MARGIN, OracleObject, OracleRobot, Placed, mesh_geometry, pair_distances, pose, transform

BASE_A = pose((0.5, -0.3, 0.0), (0, 0, math.pi))  # spec/cases.md case 1, base A on the floor


@pytest.fixture(scope="module")
def case1(tmp_path_factory):
    """Case 1: floor slab (top z = 0), plates P1 (plane y = 0) and P2 (plane x = 0) as STL meshes
    (subdivided so that the BVH has depth), each built from its extents here."""
    d = tmp_path_factory.mktemp("case1")
    scene = weldcpp.Scene()
    objects = []
    floor_T = pose((0, 0, -0.05))
    scene.add_box("floor", [3.0, 3.0, 0.1], floor_T)
    objects.append(OracleObject("floor", Placed(coal.Box(3.0, 3.0, 0.1), transform(floor_T))))
    plates = {
        "P1": ((1.0, 0.01, 1.2), (0.5, 0.005, 0.6)),
        "P2": ((0.01, 1.0, 1.2), (-0.005, -0.5, 0.6)),
    }
    for name, (extents, centre) in plates.items():
        m = trimesh.creation.box(extents=extents)
        m = m.subdivide().subdivide().subdivide()  # 768 triangles
        path = d / f"{name}.stl"
        m.export(path)
        T = pose(centre)
        scene.add_mesh(name, path, T)
        objects.append(OracleObject(name, Placed(mesh_geometry(m.vertices, m.faces), transform(T))))
    return scene, objects


def samples(rng, n):
    """Uniform joint angles, and as many close to a posture facing the corner (near misses)."""
    wide = rng.uniform(-math.pi, math.pi, (n, 6))
    near = np.array([0.0, 1.2, -1.6, 0.0, 1.0, 0.0]) + rng.normal(0.0, 0.35, (n, 6))
    return np.vstack([wide, near])


def test_same_verdict_pairs_and_min_distance(robot, robot_name, case1, rng):
    scene, objects = case1
    oracle = OracleRobot.load(weldcpp.robots.urdf_path(robot_name), robot.joint_names)
    Q = samples(rng, 100)
    batch = scene.check_batch(robot, Q, BASE_A, mount="floor")
    compared = 0
    for k, q in enumerate(Q):
        expected = pair_distances(oracle, objects, q, BASE_A, mount="floor")
        offending = {frozenset(key) for key, d in expected.items() if d < MARGIN}
        res = scene.check(robot, q, BASE_A, mount="floor", report="all", exact=True)
        assert res.ok == (not offending), (q, offending, res.pairs)
        assert batch[k] == res.ok
        assert {frozenset((p.a, p.b)) for p in res.pairs} == offending, q
        d_min = min(expected.values())
        if d_min > 0:  # separated: both give the exact distance (contact depths differ by design)
            assert res.min_distance == pytest.approx(d_min, abs=1e-6), q
            assert frozenset((res.nearest.a, res.nearest.b)) in {
                frozenset(k2) for k2, d in expected.items() if d < d_min + 1e-6
            }
            compared += 1
        else:
            assert res.min_distance <= 1e-9
        for p in res.pairs:
            d = expected.get((p.a, p.b), expected.get((p.b, p.a)))
            if d > 0:
                assert p.distance == pytest.approx(d, abs=1e-6)
    assert compared >= 20  # enough separated samples for the distance comparison to mean something
    assert (~batch).sum() >= 20 and batch.sum() >= 20  # both verdicts occur
