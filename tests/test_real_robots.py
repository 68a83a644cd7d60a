"""The four real cobots of urdf/ (ur5e, ur10e, crx10ia_l, doosan_m1013, written by
urdf/make_urdf.py from urdf/real_robots.py) against oracles that do not read the code's own
numbers: the manufacturers' standard-DH tables in plain numpy (tests/dh_chains.py), Pinocchio
on the same file, the limits transcribed here from the manufacturers' files, a brute-force
IK (tests/ik_oracle.py) and UR's analytic IK from PyPI (ur-analytic-ik).

DH convention: A_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), q with the sign of the
URDF joint. Each robot's DH frame 0 and frame 6 are fixed to its URDF frames by constant
transforms (BASE, TOOL below): UR frame 0 = base_link_inertia = base_link turned by Rz(pi)
and frame 6 = wrist_3_link = tool0 = our flange; CRX frame 0 = base_link, and FANUC's
flange = frame 6 turned by [[0,1,0],[0,0,-1],[-1,0,0]], our flange = that turned by FANUC's
fanuc_flange rpy (pi, -pi/2, 0); Doosan frame 0 = base_link, frame 6 = link_6 = our flange.
"""

from __future__ import annotations

import collections
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import ur_analytic_ik
import weldcpp
import yourdfpy
from dh_chains import DhChain, dh_frames
from ik_oracle import angle_diff, brute_force

ROOT = Path(__file__).resolve().parents[1]
URDF = ROOT / "urdf"
REAL = ["ur5e", "ur10e", "crx10ia_l", "doosan_m1013"]
PAPER = ["puma_like", "ur_like", "wrist_offset"]
D = math.pi / 180
H = math.pi / 2
TOL = 1e-9  # m and rad
MERGE = 1e-6  # rad


def rot_z(angle):
    T = np.eye(4)
    c, s = math.cos(angle), math.sin(angle)
    T[:2, :2] = [[c, -s], [s, c]]
    return T


def rotation(R):
    T = np.eye(4)
    T[:3, :3] = R
    return T


# Standard-DH rows (d, a, alpha, theta offset). UR: UR's DH parameters (d1 = shoulder.z,
# a2 = forearm.x, a3 = wrist_1.x, d4 = wrist_1.z, d5 = -wrist_2.y, d6 = wrist_3.y of
# UniversalRobots/Universal_Robots_ROS2_Description @ 2221ec0f config/<model>/
# default_kinematics.yaml L2-37; the same numbers as ur_analytic_ik's dh_parameters.hh).
# CRX: from fanuc_crx_description/urdf/crx10ia_l_urdf_macro.xacro @ 250d3fa4 L15-28 (l_base
# 0.245, l_2 0.710, l_4 0.540, l_5 0.150, l_6 0.160). Doosan: from
# dsr_description2/xacro/macro.m1013.white.xacro @ ec924254 L31-221 with pi/2 for 1.571.
DH = {
    "ur5e": [(0.1625, 0, H, 0), (0, -0.425, 0, 0), (0, -0.3922, 0, 0), (0.1333, 0, H, 0), (0.0997, 0, -H, 0),
             (0.0996, 0, 0, 0)],
    "ur10e": [(0.1807, 0, H, 0), (0, -0.6127, 0, 0), (0, -0.57155, 0, 0), (0.17415, 0, H, 0), (0.11985, 0, -H, 0),
              (0.11655, 0, 0, 0)],
    "crx10ia_l": [(0.245, 0, 90 * D, 180 * D), (0, 0.710, 180 * D, 90 * D), (0, 0, 90 * D, 180 * D),
                  (-0.540, 0, 90 * D, 180 * D), (0.150, 0, 90 * D, 180 * D), (-0.160, 0, 0, -90 * D)],
    "doosan_m1013": [(0.1525, 0, 90 * D, -180 * D), (0, 0.62, 0, 90 * D), (0.0345, 0, 90 * D, 90 * D),
                     (0.559, 0, 90 * D, 180 * D), (0, 0, 90 * D, 180 * D), (0.121, 0, 0, 0)],
    # spec: the PUMA-like table with d_5 = 0.10; flange = DH frame 6.
    "wrist_offset": [(0.11, 0, H, 0), (0, 0.42, 0, 0), (0, 0, -H, 0), (0.38, 0, H, 0), (0.10, 0, -H, 0),
                     (0, 0, 0, 0)],
}
BASE = {"ur5e": rot_z(math.pi), "ur10e": rot_z(math.pi)}  # base_link -> DH frame 0
FANUC_FLANGE = np.array([[0, 1, 0], [0, 0, -1], [-1, 0, 0]], float)  # DH frame 6 -> X's flange
FANUC_ROTATED = np.array([[0, 0, 1], [0, -1, 0], [1, 0, 0]], float)  # X's flange -> fanuc_flange
TOOL = {"crx10ia_l": rotation(FANUC_FLANGE @ FANUC_ROTATED)}  # DH frame 6 -> our flange

# Limits transcribed from the manufacturers' files: (lower, upper, velocity, effort) per joint.
# UR: config/<model>/joint_limits.yaml L11-80 @ 2221ec0f (degrees: !degrees).
# CRX: crx10ia_l_urdf_macro.xacro L30-56 @ 250d3fa4 (degrees, radians() in the file).
# Doosan: macro.m1013.white.xacro <limit> lines L36, 66, 120, 150, 191, 221 @ ec924254.
LIMITS = {
    "ur5e": [(-360 * D, 360 * D, 180 * D, 150), (-360 * D, 360 * D, 180 * D, 150), (-180 * D, 180 * D, 180 * D, 150),
             (-360 * D, 360 * D, 180 * D, 28), (-360 * D, 360 * D, 180 * D, 28), (-360 * D, 360 * D, 180 * D, 28)],
    "ur10e": [(-360 * D, 360 * D, 120 * D, 330), (-360 * D, 360 * D, 120 * D, 330), (-180 * D, 180 * D, 180 * D, 150),
              (-360 * D, 360 * D, 180 * D, 54), (-360 * D, 360 * D, 180 * D, 54), (-360 * D, 360 * D, 180 * D, 54)],
    "crx10ia_l": [(-179.9 * D, 179.9 * D, 120 * D, 400), (-179.9 * D, 179.9 * D, 120 * D, 400),
                  (-270 * D, 270 * D, 180 * D, 200), (-190 * D, 190 * D, 180 * D, 60),
                  (-179.9 * D, 179.9 * D, 180 * D, 60), (-225 * D, 225 * D, 180 * D, 60)],
    "doosan_m1013": [(-6.2832, 6.2832, 2.0944, 346), (-6.2832, 6.2832, 2.0944, 346), (-2.7925, 2.7925, 3.1416, 163),
                     (-6.2832, 6.2832, 3.927, 50), (-6.2832, 6.2832, 3.927, 50), (-6.2832, 6.2832, 3.927, 50)],
}
# The manufacturers' total masses of their links (sums of the files' masses: UR
# physical_parameters.yaml L8-14, CRX xacro L77-289, Doosan xacro L10-230), plus our torch
# (1.5 kg) and hose package (2 kg).
ARM_MASS = {"ur5e": 21.70, "ur10e": 33.104, "crx10ia_l": 38.607, "doosan_m1013": 34.23}

METADATA = {
    "ur5e": ("Universal Robots UR5e", "ur_like", "0.8172", "real",
             "UniversalRobots/Universal_Robots_ROS2_Description @ 2221ec0f, config/ur5e/*.yaml, urdf/ur_macro.xacro"),
    "ur10e": ("Universal Robots UR10e", "ur_like", "1.18425", "real",
              "UniversalRobots/Universal_Robots_ROS2_Description @ 2221ec0f, config/ur10e/*.yaml, urdf/ur_macro.xacro"),
    "crx10ia_l": ("FANUC CRX-10iA/L", "wrist_offset", "1.25", "real",
                  ("FANUC-CORPORATION/fanuc_description @ 250d3fa4, "
                   "fanuc_crx_description/urdf/crx10ia_l_urdf_macro.xacro")),
    "doosan_m1013": ("Doosan Robotics M1013", "puma_like", "1.179", "real",
                     "DoosanRobotics/doosan-robot2 @ ec924254, dsr_description2/xacro/macro.m1013.white.xacro"),
    "puma_like": ("PUMA-like arm (paper)", "puma_like", "0.793", "paper", None),
    "ur_like": ("UR-like arm (paper)", "ur_like", "0.735", "paper", None),
    "wrist_offset": (None, "wrist_offset", "0.793", "paper", None),
}


def path(name: str) -> Path:
    return URDF / f"{name}.urdf"


def load(name: str, tool: str = "flange") -> weldcpp.Robot:
    return weldcpp.Robot.from_urdf(path(name), tool=tool)


def dh_fk(name: str, q) -> np.ndarray:
    """Our flange in base_link by the DH table, (N, 4, 4)."""
    frames = dh_frames(np.array(DH[name], float), np.atleast_2d(q))
    return BASE.get(name, np.eye(4)) @ frames[:, 6] @ TOOL.get(name, np.eye(4))


def random_q(name: str, n: int, seed: int) -> np.ndarray:
    """n postures within the joint limits (and within one turn for the wide ones)."""
    lower, upper = np.array(LIMITS.get(name, [(-math.pi, math.pi, 0, 0)] * 6))[:, :2].T
    rng = np.random.default_rng([seed, len(name)])
    return rng.uniform(np.maximum(lower, -math.pi), np.minimum(upper, math.pi), (n, 6))


def pose_error(A: np.ndarray, B: np.ndarray) -> tuple[float, float]:
    return float(np.abs(A[..., :3, 3] - B[..., :3, 3]).max()), float(np.abs(A[..., :3, :3] - B[..., :3, :3]).max())


@pytest.mark.parametrize("name", [*REAL, "wrist_offset"])
def test_fk_matches_the_dh_table(name):
    robot = load(name)
    q = random_q(name, 200, 1)
    dp, dr = pose_error(robot.fk(q), dh_fk(name, q))
    assert dp < TOL and dr < TOL, (dp, dr)


@pytest.mark.parametrize("name", REAL)
def test_gravity_matches_pinocchio(name):
    """Both merge the fixed links (torch, hose, flange, UR's base_link_inertia) into their
    bodies; Pinocchio's gravity is (0, 0, -9.81) in base_link, as weldcpp's without a base."""
    robot = load(name)
    model = pin.buildModelFromUrdf(str(path(name)))
    assert model.nq == 6
    data = model.createData()
    for q in random_q(name, 50, 2):
        expected = pin.computeGeneralizedGravity(model, data, q)
        np.testing.assert_allclose(robot.gravity_torques(q), expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("name", REAL)
def test_total_mass(name):
    model = pin.buildModelFromUrdf(str(path(name)))
    assert sum(inertia.mass for inertia in model.inertias) == pytest.approx(ARM_MASS[name] + 1.5 + 2.0, abs=1e-9)


@pytest.mark.parametrize("name", REAL)
def test_limits_are_the_manufacturers(name):
    robot = load(name)
    lower, upper, velocity, effort = np.array(LIMITS[name], float).T
    np.testing.assert_allclose(robot.position_lower, lower, rtol=0, atol=1e-12)
    np.testing.assert_allclose(robot.position_upper, upper, rtol=0, atol=1e-12)
    np.testing.assert_allclose(robot.speed_limits, velocity, rtol=0, atol=1e-12)
    np.testing.assert_allclose(robot.torque_limits, effort, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", REAL)
def test_torch_frames(name):
    """spec "Real robots": contact tip at (0.04, 0, 0.20) in the flange frame with the wire
    along Ry(+45 deg) of flange z; the wire tip 0.015 m further along it."""
    q = random_q(name, 5, 3)
    flange = load(name).fk(q)
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    tip = np.array([[c, 0, s, 0.04], [0, 1, 0, 0], [-s, 0, c, 0.20], [0, 0, 0, 1]])
    wire = np.eye(4)
    wire[2, 3] = 0.015
    assert max(pose_error(load(name, "contact_tip").fk(q), flange @ tip)) < 1e-12
    assert max(pose_error(load(name, "weld_tip").fk(q), flange @ tip @ wire)) < 1e-12


def contains(solutions: np.ndarray, q: np.ndarray) -> bool:
    return len(solutions) > 0 and bool((angle_diff(solutions, q[None]).max(axis=1) < MERGE).any())


@pytest.mark.parametrize("name", REAL)
def test_ik_reaches_the_pose_and_finds_the_generator(name):
    robot = load(name)
    Q = random_q(name, 50, 4)
    X = dh_fk(name, Q)
    for q, x in zip(Q, X):
        sols = robot.ik(x).q
        assert len(sols) > 0
        dp, dr = pose_error(dh_fk(name, sols), x[None])
        assert dp < TOL and dr < TOL, (dp, dr)
        assert contains(sols, q)


@pytest.mark.parametrize("name", ["ur5e", "ur10e"])
def test_ik_equals_ur_analytic_ik(name):
    """ur_analytic_ik's frames are the DH frames 0 (base_link_inertia) and 6 (wrist_3_link =
    tool0 = our flange); it takes the pose in frame 0."""
    robot = load(name)
    solver = getattr(ur_analytic_ik, name)
    Q = random_q(name, 50, 5)
    X = dh_fk(name, Q)
    for x in X:
        ours = robot.ik(x).q
        theirs = np.array([s for s in solver.inverse_kinematics(np.ascontiguousarray(np.linalg.inv(BASE[name]) @ x))
                           if np.isfinite(s).all()]).reshape(-1, 6)
        assert len(theirs) > 0
        for s in theirs:
            assert contains(ours, s), s
        for s in ours:
            assert contains(theirs, s), s


@pytest.mark.parametrize("name", ["wrist_offset", "crx10ia_l"])
def test_ik_is_complete_on_the_file(name):
    """The general arms' IK on the URDF files (tests/test_ik_general.py checks DH chains
    written by dh_chains, not these files) against the brute force: every solution that
    2,000 random starts converge to is returned. Poses near a singularity may lose a
    solution to the brute force's tolerance, not the other way round, so none is skipped."""
    robot = load(name)
    Q = random_q(name, 15, 6)
    chain = DhChain(name, np.array(DH[name], float), TOOL.get(name, np.eye(4)))
    found = brute_force(chain, chain.fk(Q), rng=np.random.default_rng(7))
    for q, x, oracle in zip(Q, dh_fk(name, Q), found):
        ours = robot.ik(x).q
        assert contains(ours, q)
        for s in oracle.q:
            assert contains(ours, s), s


@pytest.mark.parametrize("name", REAL)
def test_no_pair_of_bodies_is_always_in_contact(name):
    """The collision rule checks non-adjacent bodies with a 0.01 m margin: with the capsules
    of urdf/real_robots.py no pair is within it at (nearly) every posture."""
    robot = load(name, "contact_tip")
    scene = weldcpp.Scene()
    counts = collections.Counter()
    Q = random_q(name, 400, 8)
    for q in Q:
        counts.update({tuple(sorted((p.a, p.b))) for p in scene.check(robot, q, margin=0.01, report="all").pairs})
    worst = max(counts.values(), default=0) / len(Q)
    assert worst < 0.9, counts.most_common(3)


@pytest.mark.parametrize("name", [*PAPER, *REAL])
def test_metadata_element(name):
    root = ET.parse(path(name)).getroot()
    elements = root.findall("weldcpp")
    assert len(elements) == 1
    attrs = elements[0].attrib
    assert list(attrs) == ["title", "morphology", "l_arm", "group", "source"]
    for key, expected in zip(attrs, METADATA[name]):
        if expected is not None:
            assert attrs[key] == expected
    assert all(attrs.values())
    assert "shared" not in attrs["source"]


@pytest.mark.parametrize("name", [*PAPER, *REAL])
def test_every_loader_reads_the_file(name):
    assert yourdfpy.URDF.load(str(path(name)), load_meshes=False).scene is not None
    model = pin.buildModelFromUrdf(str(path(name)))
    assert model.njoints == 7
    robot = load(name, "weld_tip")
    assert robot.base_link == "base_link"


@pytest.mark.parametrize("name", REAL)
def test_real_files_cite_no_internal_path(name):
    text = path(name).read_text()
    assert "shared" not in text and "spec/" not in text
