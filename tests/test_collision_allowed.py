"""The allowed-collision list of spec/robots.md: each entry excludes what it says (the pair is
really within the margin by the oracle, yet not reported) and nothing else is excluded; and
the self-collision the paper reports (link 2 against link 4 when the arm folds) is found."""

import itertools
import math

import coal
import numpy as np
import pytest
import weldcpp
from collision_oracle import MARGIN, OracleRobot, Placed, distance, in_contact, pose, transform

# The arm folded at the elbow so that the forearm's far end comes back onto the upper arm.
FOLDED = {"puma_like": (0.0, 0.0, 1.05, 0.0, 0.0, 0.0), "ur_like": (0.0, math.pi / 2, 3.0, 0.0, 0.0, 0.0)}


@pytest.fixture
def oracle(robot, robot_name):
    return OracleRobot.load(weldcpp.robots.urdf_path(robot_name), robot.joint_names)


def raw_link_distance(oracle, q, a, b):
    """Oracle distance between two links of the robot, no exclusion applied (<= 0: contact)."""
    placed = list(oracle.placed(q, np.eye(4)))
    best = math.inf
    for (s1, o1), (s2, o2) in itertools.product(placed, placed):
        if s1.link == a and s2.link == b:
            best = min(best, 0.0 if in_contact(o1, o2) else distance(o1, o2))
    return best


def floor_scene(**kw):
    s = weldcpp.Scene()
    s.add_box("floor", [3.0, 3.0, 0.1], pose((0, 0, -0.05)), **kw)
    return s


def test_folded_arm_link2_meets_link4(robot, robot_name, oracle):
    q = np.array(FOLDED[robot_name])
    assert raw_link_distance(oracle, q, "link2", "link4") < MARGIN
    res = weldcpp.Scene().check(robot, q, report="all")
    assert not res.ok
    assert ("link2", "link4") in {(p.a, p.b) for p in res.pairs}
    assert all(p.self_collision for p in res.pairs)


def test_adjacent_links_are_excluded(robot, oracle):
    # At the zero posture every joint's actuator sits inside both links it joins: each
    # adjacent pair is within the margin, and none is reported.
    q = np.zeros(6)
    chain = ["base_link", "link1", "link2", "link3", "link4", "link5"]
    close = [(a, b) for a, b in zip(chain, chain[1:]) if raw_link_distance(oracle, q, a, b) < MARGIN]
    assert len(close) >= 4, close
    assert weldcpp.Scene().check(robot, q, report="all").ok


def test_links_fixed_together_are_one_body(robot, oracle):
    # Torch, nozzle and camera touch by construction; link5 carries the last actuator that
    # drives link6 and the torch (adjacent through joint 6).
    q = np.zeros(6)
    assert raw_link_distance(oracle, q, "torch", "nozzle") < MARGIN
    assert raw_link_distance(oracle, q, "torch", "camera") < MARGIN
    assert weldcpp.Scene().check(robot, q).ok


# Postures clear of the floor and of the robot itself.
UPRIGHT = {"puma_like": np.zeros(6), "ur_like": np.array([0.0, math.pi / 2, 0.0, 0.0, 0.0, 0.0])}


def test_base_against_its_mount_only(robot, robot_name):
    q = UPRIGHT[robot_name]
    scene = floor_scene()
    scene.add_box("wall", [0.02, 2.0, 2.0], pose((-1.0, 0, 1.0)))
    # The base stands on the floor: reported unless the floor is named as its mount.
    res = scene.check(robot, q, report="all")
    assert [(p.a, p.b) for p in res.pairs] == [("base_link", "floor")]
    assert scene.check(robot, q, mount="floor").ok
    # Mounted on the wall, the base still may not touch the floor.
    assert [(p.a, p.b) for p in scene.check(robot, q, mount="wall", report="all").pairs] == [("base_link", "floor")]
    # The mount excuses the base only: the arm bent down into the floor is reported.
    down = np.array([0.0, -0.8, 0.0, 0.0, 0.0, 0.0]) if robot.name == "puma_like" else np.array([0, -1.2, 0, 0, 0, 0.0])
    on_floor = [p.a for p in scene.check(robot, down, mount="floor", report="all").pairs if p.b == "floor"]
    assert on_floor and "base_link" not in on_floor


def nozzle_tip_box(robot, q, along):
    """A small box centred `along` metres back from the contact tip on the wire axis."""
    tip = robot.link_poses(q)["contact_tip"]
    T = tip.copy()
    T[:3, 3] = tip[:3, 3] - along * tip[:3, 2]
    return T


def test_nozzle_against_a_workpiece_only(robot):
    q = np.array([0.0, 0.6, -0.5, 0.0, 0.8, 0.0])
    T = nozzle_tip_box(robot, q, 0.0)  # at the contact tip: touches the nozzle's end only
    for workpiece, ok in ((True, True), (False, False)):
        s = weldcpp.Scene()
        s.add_box("plate", [0.01, 0.01, 0.01], T, workpiece=workpiece)
        res = s.check(robot, q, report="all")
        assert res.ok == ok
        if not ok:
            assert [(p.a, p.b) for p in res.pairs] == [("nozzle", "plate")]
    # Farther up the torch (beyond the nozzle's 0.03 m) a workpiece is a collision.
    s = weldcpp.Scene()
    s.add_box("plate", [0.01, 0.01, 0.01], nozzle_tip_box(robot, q, 0.06))
    assert [(p.a, p.b) for p in s.check(robot, q, report="all").pairs] == [("torch", "plate")]


def test_nozzle_is_the_last_three_centimetres(robot, oracle):
    (nozzle,) = [s for s in oracle.shapes if s.link == "nozzle"]
    assert nozzle.geometry.halfLength * 2 == pytest.approx(0.03)


def test_nothing_else_is_excluded(robot, oracle, rng):
    # A small ball inside each collision shape of each link, one at a time: every link is
    # reported against it (the base with a mount elsewhere, the nozzle with an obstacle).
    for _ in range(3):
        q = rng.uniform(-math.pi, math.pi, 6)
        seen = set()
        for s, placed in oracle.placed(q, np.eye(4)):
            T = np.eye(4)
            T[:3, :3] = placed.tf.getRotation()
            T[:3, 3] = placed.tf.getTranslation()
            scene = weldcpp.Scene()
            scene.add_sphere("ball", 0.005, T, workpiece=(s.link != "nozzle"))
            scene.add_box("elsewhere", [0.1, 0.1, 0.1], pose((5, 5, 5)))
            res = scene.check(robot, q, mount="elsewhere", report="all")
            assert (s.link, "ball") in {(p.a, p.b) for p in res.pairs}
            seen.add(s.link)
        assert seen == {"base_link", "link1", "link2", "link3", "link4", "link5", "torch", "nozzle", "camera"}


def test_self_pairs_reported_match_the_oracle_list(robot, oracle, rng):
    # Over random postures, every non-excluded pair of the oracle's list that is within the
    # margin is reported, and nothing else: the exclusions are exactly same body + adjacent.
    for q in rng.uniform(-math.pi, math.pi, (40, 6)):
        placed = list(oracle.placed(q, np.eye(4)))
        expected = set()
        for (s1, o1), (s2, o2) in itertools.combinations(placed, 2):
            if s1.body == s2.body or oracle.adjacent(s1.body, s2.body):
                continue
            if in_contact(o1, o2) or distance(o1, o2) < MARGIN:
                expected.add(frozenset((s1.link, s2.link)))
        res = weldcpp.Scene().check(robot, q, report="all")
        assert {frozenset((p.a, p.b)) for p in res.pairs} == expected


def test_oracle_geometry_is_sane():
    # The oracle's primitives: a unit-check of coal's cylinder half length convention.
    c = coal.Cylinder(0.1, 0.4)
    assert c.halfLength == pytest.approx(0.2)
    assert distance(Placed(coal.Sphere(0.1), transform(pose((1, 0, 0)))), Placed(c, transform(np.eye(4)))) == (
        pytest.approx(0.8)
    )
