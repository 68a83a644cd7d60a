"""The engine's collision rule against an independent distance computation (yourdfpy FK +
coal, tests/collision_oracle.py): a seam passing an obstacle is flagged exactly on the
samples where some allowed pair comes within the 0.01 m margin, with the right pair."""

import math

import coal
import numpy as np
import weldcpp
from collision_oracle import MARGIN, OracleObject, OracleRobot, Placed, pair_distances, pose, transform

RULES = weldcpp._core.RULES


def test_seam_through_an_obstacle_is_flagged_where_the_oracle_says():
    robot = weldcpp.robots.load("ur_like")
    base = pose((0, 0, 0), (0, 0, 0))
    # A vertical post beside the seam: the torch passes it on part of the way.
    post_T = pose((0.50, 0.0, 0.25))
    post = [0.04, 0.04, 0.3]
    scene = weldcpp.Scene()
    scene.add_box("post", post, post_T)
    objects = [OracleObject("post", Placed(coal.Box(*post), transform(post_T)))]
    n = 120
    R = pose((0, 0, 0), (0, math.pi * 0.8, 0))[:3, :3]  # wire down and tilted towards -x
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, :3] = R
    poses[:, :3, 3] = np.stack([np.full(n, 0.42), np.linspace(-0.25, 0.25, n), np.full(n, 0.12)], 1)
    times = np.arange(n) * 0.5  # slow: only reach, collision and singularity matter here
    tracks = weldcpp._core.evaluate_path(robot, poses, times, base, scene)
    oracle = OracleRobot.load(weldcpp.robots.urdf_path("ur_like"), robot.joint_names)
    flagged_any = clear_any = False
    for t in tracks:
        for i in range(n):
            if not np.isfinite(t["q"][i]).all():
                continue
            d = pair_distances(oracle, objects, t["q"][i], base)
            near = min(d.values())
            if abs(near - MARGIN) < 1e-6:
                continue  # a tie at the margin: either verdict is right
            flagged = bool(t["rules"][i] & RULES["collision"])
            assert flagged == (near < MARGIN), (t["label"], i, near)
            if flagged:
                flagged_any = True
                offending = {frozenset(k) for k, v in d.items() if v < MARGIN}
                assert frozenset((t["pair_a"][i], t["pair_b"][i])) in offending
            else:
                clear_any = True
    assert flagged_any and clear_any
