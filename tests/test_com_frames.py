"""Centres of mass in the paper's frames (spec/robots.md "Masses", corrected by issue 27):
each row in the frame of joint i, F_i = T_{0,i-1} Rz(q_i) Tz(d_i) on the PUMA-like arm and
F_i = T_{0,i-1} Rz(q_i) on the UR-like arm; the hose at the origin of DH frame 2.

Oracles: the spec's DH tables and mass table written again in tests/oracles.py (plain numpy,
no weldcpp), the URDF read by Pinocchio and by ElementTree, hand values at q = 0 and the
static torques as the Jacobian transpose of the spec's point masses."""

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import weldcpp
from oracles import BASES, GRAVITY, HOSE, MASSES, frames, joint_frames
from test_statics import pinocchio_model, pinocchio_q

ATOL = 1e-9


def urdf_inertials(robot_name: str) -> dict[str, tuple[float, np.ndarray]]:
    """Each link's (mass, centre of mass in its own frame), read from the URDF's XML."""
    root = ET.parse(weldcpp.robots.urdf_path(robot_name)).getroot()
    out = {}
    for link in root.iter("link"):
        inertial = link.find("inertial")
        if inertial is not None:
            xyz = np.array([float(x) for x in inertial.find("origin").get("xyz").split()])
            out[link.get("name")] = float(inertial.find("mass").get("value")), xyz
    return out


def posed(model, data, q):
    """Pinocchio's kinematics at q (base frame = world, the base at the identity)."""
    x = pinocchio_q(model, q)
    pin.forwardKinematics(model, data, x)
    pin.updateFramePlacements(model, data)
    return x


def test_every_bodys_centre_of_mass_in_the_world_is_the_spec_formula(robot_name, rng):
    model = pin.buildModelFromUrdf(str(weldcpp.robots.urdf_path(robot_name)))
    data = model.createData()
    inertials = urdf_inertials(robot_name)
    # The paper's arms carry the six bodies and the hose and nothing else (row 6 includes
    # the torch, so the torch links have no inertial of their own).
    assert sorted(inertials) == sorted([f"link{i}" for i in range(1, 7)] + ["hose_package"])
    for q in rng.uniform(-np.pi, np.pi, (100, 6)):
        x = posed(model, data, q)
        F, T = joint_frames(robot_name, q), frames(robot_name, q)
        expected = [F[i] @ np.array([*com, 1.0]) for i, (_, com) in enumerate(MASSES[robot_name])]
        for i, (m, _) in enumerate(MASSES[robot_name]):
            mass, xyz = inertials[f"link{i + 1}"]
            assert mass == m
            got = data.oMf[model.getFrameId(f"link{i + 1}")].act(xyz)
            np.testing.assert_allclose(got, expected[i][:3], rtol=0, atol=ATOL)
        hose = data.oMf[model.getFrameId("hose_package")].act(inertials["hose_package"][1])
        np.testing.assert_allclose(hose, T[2][:3, 3], rtol=0, atol=ATOL)
        # Pinocchio's own bodies (fixed links merged into their joint's): body 2 carries the hose.
        masses = [m for m, _ in MASSES[robot_name]]
        for j in range(1, 7):
            c = expected[j - 1][:3] * masses[j - 1]
            c = (c + HOSE * T[2][:3, 3]) / (masses[1] + HOSE) if j == 2 else c / masses[j - 1]
            np.testing.assert_allclose(data.oMi[j].act(model.inertias[j].lever), c, rtol=0, atol=ATOL)
        total = (sum(m * e[:3] for m, e in zip(masses, expected)) + HOSE * T[2][:3, 3]) / (sum(masses) + HOSE)
        np.testing.assert_allclose(pin.centerOfMass(model, data, x), total, rtol=0, atol=ATOL)


# Hand values at q = 0 (spec/robots.md "Masses"), from the DH tables drawn out: both arms
# stretch along base x at shoulder height d_1, the UR-like's wrist turning down.
AT_ZERO = {
    ("ur_like", 3): (0.38 + 0.295, 0, 0.117),  # forearm: 0.295 m from the elbow along the arm
    ("ur_like", 6): (0.735, 0.11 - 0.08, 0.117 - 0.22 - 0.03),  # torch: 0.08 m up joint 6's axis
    ("puma_like", 2): (0.4, 0, 0.11),  # upper arm: 0.4 m from the shoulder (a_2 = 0.42)
    ("puma_like", 4): (0.42, 0.1, 0.11 + 0.38 - 0.05),  # forearm: 0.05 m below the wrist centre
}


@pytest.mark.parametrize("robot_name, body", list(AT_ZERO))
def test_hand_values_at_zero(robot_name, body):
    model = pin.buildModelFromUrdf(str(weldcpp.robots.urdf_path(robot_name)))
    data = model.createData()
    posed(model, data, np.zeros(6))
    xyz = urdf_inertials(robot_name)[f"link{body}"][1]
    got = data.oMf[model.getFrameId(f"link{body}")].act(xyz)
    np.testing.assert_allclose(got, AT_ZERO[robot_name, body], rtol=0, atol=ATOL)


# Joint 2's holding torque at q = 0, floor-mounted: the arm is horizontal along x and joint
# 2's axis is -y, so tau_2 = g sum m_k x_k over bodies 2-6 and the hose (x_k from the above).
TAU2_AT_ZERO = {
    "ur_like": 9.81 * (3.19 * 0.362 + HOSE * 0.38 + 0.89 * 0.675 + 0.74 * 0.735 + 0.74 * 0.735 + 2.0 * 0.735),
    "puma_like": 9.81 * (3.21 * 0.4 + HOSE * 0.42 + 1.04 * 0.42 + 0.86 * 0.42 + 0.74 * 0.42 + 2.0 * 0.39),
}


def test_joint2_torque_at_zero_by_hand(robot, robot_name):
    tau = robot.gravity_torques(np.zeros(6))
    assert tau[1] == pytest.approx(TAU2_AT_ZERO[robot_name], abs=1e-9)
    assert tau[0] == pytest.approx(0.0, abs=1e-9)  # a vertical joint 1 holds nothing


def jacobian_transpose_torques(robot_name: str, q, base: np.ndarray) -> np.ndarray:
    """tau_j = dV/dq_j = -sum_{k >= j} m_k g . (z_j x (c_k - o_j)), over the spec's point
    masses in the world (the hose on body 2), z_j and o_j joint j's axis and a point on it."""
    T, F = frames(robot_name, q), joint_frames(robot_name, q)
    bodies = [(k, m, base @ F[k - 1] @ np.array([*com, 1.0])) for k, (m, com) in enumerate(MASSES[robot_name], 1)]
    bodies.append((2, HOSE, base @ T[2][:, 3]))
    tau = np.zeros(6)
    for j in range(1, 7):
        axis = base @ T[j - 1]
        z, o = axis[:3, 2], axis[:3, 3]
        tau[j - 1] = -sum(m * GRAVITY @ np.cross(z, c[:3] - o) for k, m, c in bodies if k >= j)
    return tau


@pytest.mark.parametrize("base_name", ["floor", "skewed"])
def test_static_torques_match_pinocchio_and_the_hand_formula(robot, robot_name, base_name, rng):
    base = BASES[base_name]
    model, data = pinocchio_model(robot_name, base)
    Q = rng.uniform(-np.pi, np.pi, (100, 6))
    ours = robot.gravity_torques(Q, base_pose=base)
    for q, t in zip(Q, ours):
        expected = pin.computeGeneralizedGravity(model, data, pinocchio_q(model, q))
        np.testing.assert_allclose(t, expected, rtol=0, atol=1e-9)
        np.testing.assert_allclose(expected, jacobian_transpose_torques(robot_name, q, base), rtol=0, atol=1e-9)
