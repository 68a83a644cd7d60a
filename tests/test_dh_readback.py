"""Robot.dh() on the UR5e and UR10e against UR's published standard-DH tables (UR's
default_kinematics.yaml; urdf/real_robots.py cites them): the plain product of the
read-back rows gives the URDF's flange at random postures; UR's own numbers are issue
28's open item (xfail, strict: it fails loudly once dh() is fixed)."""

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
def test_the_published_table_and_the_read_back_give_the_urdf_flange(name):
    robot = weldcpp.robots.load(name)
    rows = robot.dh()
    published = [(d, a, alpha, 0.0) for d, a, alpha in PUBLISHED[name]]
    turned = np.diag([-1.0, -1.0, 1.0, 1.0])  # base_link -> base_link_inertia
    for q in np.random.default_rng(28).uniform(-math.pi, math.pi, (20, 6)):
        flange = robot.link_poses(q)["flange"]
        np.testing.assert_allclose(turned @ dh_product(published, q), flange, rtol=0, atol=1e-9)  # the oracle holds
        # The read-back rows: DH frame 0 is base_link itself (UR's URDF has 2e-11 m offsets UR's table rounds).
        np.testing.assert_allclose(dh_product(rows, q), flange, rtol=0, atol=1e-9)


@pytest.mark.xfail(strict=True, reason="issue 28: dh() takes DH frame 0's x from base_link, not from joint 1's "
                                       "parent link (base_link_inertia), and keeps a_i >= 0: alpha1, a2, a3, "
                                       "alpha4, alpha5 come out with the other sign and offset6 = -pi")
@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_dh_reads_back_the_published_table(name):
    rows = weldcpp.robots.load(name).dh()
    np.testing.assert_allclose(rows, [(d, a, alpha, 0.0) for d, a, alpha in PUBLISHED[name]], atol=1e-9)
