"""Robot.dh() reads back standard DH in the convention robot makers publish (issue 28):
on the UR5e and UR10e it gives UR's published tables (UR's default_kinematics.yaml;
urdf/real_robots.py cites them) with DH frame 0 = base_link_inertia, and on every bundled
robot dh_frame0() @ the rows' product @ dh_frame6_to_tool() is the URDF's tool pose (KDL)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import weldcpp

# UR's (d, a, alpha) rows, every offset 0, DH frame 0 = base_link_inertia (base_link
# turned by pi about z, as the URDF's fixed joint has it).
PUBLISHED = {
    "ur5e": [(0.1625, 0, math.pi / 2), (0, -0.425, 0), (0, -0.3922, 0), (0.1333, 0, math.pi / 2),
             (0.0997, 0, -math.pi / 2), (0.0996, 0, 0)],
    "ur10e": [(0.1807, 0, math.pi / 2), (0, -0.6127, 0), (0, -0.57155, 0), (0.17415, 0, math.pi / 2),
              (0.11985, 0, -math.pi / 2), (0.11655, 0, 0)],
}
TURNED = np.diag([-1.0, -1.0, 1.0, 1.0])  # base_link -> base_link_inertia


def dh_product(rows, q) -> np.ndarray:
    """Rz(q_i + offset) Tz(d) Tx(a) Rx(alpha), multiplied out in plain numpy."""
    T = np.eye(4)
    for (d, a, alpha, offset), qi in zip(rows, q):
        th = qi + offset
        ct, st, ca, sa = math.cos(th), math.sin(th), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d],
                          [0, 0, 0, 1]])
    return T


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_the_published_table_gives_the_urdf_flange(name):
    """The oracle itself: UR's table, from base_link_inertia, is our URDF's flange."""
    robot = weldcpp.robots.load(name)
    published = [(d, a, alpha, 0.0) for d, a, alpha in PUBLISHED[name]]
    for q in np.random.default_rng(28).uniform(-math.pi, math.pi, (20, 6)):
        np.testing.assert_allclose(TURNED @ dh_product(published, q), robot.link_poses(q)["flange"], rtol=0,
                                   atol=1e-9)


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_dh_reads_back_the_published_table(name):
    robot = weldcpp.robots.load(name)
    # UR's URDF has 2e-11 m offsets that UR's table rounds.
    np.testing.assert_allclose(robot.dh(), [(d, a, alpha, 0.0) for d, a, alpha in PUBLISHED[name]], rtol=0,
                               atol=1e-9)
    np.testing.assert_allclose(robot.dh_frame0(), TURNED, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", weldcpp.robots.names())
def test_the_read_back_chain_is_the_urdf_tool_pose(name):
    robot = weldcpp.robots.load(name)
    rows, frame0, tool = robot.dh(), robot.dh_frame0(), robot.dh_frame6_to_tool()
    assert np.all(np.abs(rows[:, 3]) <= math.pi / 2 + 1e-9), rows  # the convention: offsets within +-pi/2
    for q in np.random.default_rng(2028).uniform(-math.pi, math.pi, (50, 6)):
        np.testing.assert_allclose(frame0 @ dh_product(rows, q) @ tool, robot.fk(q), rtol=0, atol=1e-9)
