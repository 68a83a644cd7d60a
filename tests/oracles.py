"""Independent oracles for the tests: the spec's tables (spec/robots.md) written again
here, and plain-numpy products of standard-DH matrices. Nothing here calls weldcpp."""

from __future__ import annotations

import math

import numpy as np

H = math.pi / 2
DH = {  # (d, a, alpha) per row, spec/robots.md
    "puma_like": [(0.11, 0, H), (0, 0.42, 0), (0, 0, -H), (0.38, 0, H), (0, 0, -H), (0, 0, 0)],
    "ur_like": [(0.117, 0, H), (0, 0.38, 0), (0, 0.355, 0), (-0.11, 0, H), (0.22, 0, -H), (0.19, 0, 0)],
}
MASSES = {  # (mass, centre of mass in the frame of joint i: joint_frames below)
    "ur_like": [(1.04, (0, -0.08, 0)), (3.19, (0.362, 0, 0.05)), (0.89, (0.295, 0, 0)),
                (0.74, (0, 0, 0)), (0.74, (0, 0, 0)), (2.0, (0, -0.03, 0.08))],
    "puma_like": [(1.04, (0, 0.08, 0)), (3.21, (0.4, 0, 0)), (1.04, (0, 0.05, 0)),
                  (0.86, (0, 0.1, -0.05)), (0.74, (0, 0, 0)), (2.0, (-0.03, 0, 0.11))],
}
HOSE = 2.0  # kg at the origin of DH frame 2
# The inertia assumption (urdf/make_urdf.py, issue 15), written again by hand: each body a
# solid cylinder (radius, length, axis in the frame of joint i, which is turned as link i's
# URDF frame) of its largest collision cylinder, centred on the spec's centre of mass. Body
# 6: the torch tube.
CYLINDERS = {
    "puma_like": [(0.055, 0.12, "y"), (0.04, 0.42, "x"), (0.045, 0.10, "y"), (0.04, 0.28, "z"),
                  (0.045, 0.04, "y"), (0.02, 0.28, "z")],
    "ur_like": [(0.055, 0.12, "y"), (0.04, 0.38, "x"), (0.04, 0.355, "x"), (0.045, 0.10, "y"),
                (0.04, 0.17, "z"), (0.02, 0.10, "z")],
}
TIP = {"puma_like": (0.03, 0, 0.37), "ur_like": (0.04, 0, 0)}
STICK_OUT = 0.015
GRAVITY = np.array([0.0, 0.0, -9.81])


def dh(q: float, d: float, a: float, alpha: float) -> np.ndarray:
    cq, sq, ca, sa = math.cos(q), math.sin(q), math.cos(alpha), math.sin(alpha)
    return np.array([[cq, -sq * ca, sq * sa, a * cq], [sq, cq * ca, -cq * sa, a * sq], [0, sa, ca, d], [0, 0, 0, 1]])


def frames(robot: str, q) -> list[np.ndarray]:
    """DH frames 0..6 at q."""
    out = [np.eye(4)]
    for qi, row in zip(q, DH[robot]):
        out.append(out[-1] @ dh(qi, *row))
    return out


def joint_frames(robot: str, q) -> list[np.ndarray]:
    """The frames of joints 1..6 at q, in which spec/robots.md "Masses" (corrected, issue 27)
    gives the centres of mass: PUMA-like F_i = T_{0,i-1} Rz(q_i) Tz(d_i), UR-like
    F_i = T_{0,i-1} Rz(q_i)."""
    T = frames(robot, q)
    out = []
    for i, (qi, (d, _, _)) in enumerate(zip(q, DH[robot])):
        F = np.eye(4)
        F[:2, :2] = [[math.cos(qi), -math.sin(qi)], [math.sin(qi), math.cos(qi)]]
        F[2, 3] = d if robot == "puma_like" else 0.0
        out.append(T[i] @ F)
    return out


def flange_to_weld_tip(robot: str) -> np.ndarray:
    c = s = math.sqrt(0.5)
    T = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    T[:3, 3] = TIP[robot]
    S = np.eye(4)
    S[2, 3] = STICK_OUT
    return T @ S


def weld_tip(robot: str, q) -> np.ndarray:
    return frames(robot, q)[6] @ flange_to_weld_tip(robot)


def potential_energy(robot: str, q, base: np.ndarray) -> float:
    """V = -sum m g.c over the spec's point masses, for a base placed at `base`."""
    F = joint_frames(robot, q)
    V = 0.0
    for Fi, (m, com) in zip(F, MASSES[robot]):
        c = base @ Fi @ np.array([*com, 1.0])
        V -= m * GRAVITY @ c[:3]
    hose = base @ frames(robot, q)[2] @ np.array([0, 0, 0, 1.0])
    V -= HOSE * GRAVITY @ hose[:3]
    return V


def holding_torques_virtual_work(robot: str, q, base: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Virtual work: the motors hold the arm when tau = dV/dq (central differences)."""
    q = np.asarray(q, float)
    tau = np.zeros(6)
    for j in range(6):
        e = np.zeros(6)
        e[j] = h
        tau[j] = (potential_energy(robot, q + e, base) - potential_energy(robot, q - e, base)) / (2 * h)
    return tau


def pose(xyz, rpy) -> np.ndarray:
    """spec/robots.md: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry @ Rx
    T[:3, 3] = xyz
    return T


# Base placements: floor, wall (spec/cases.md case 2 A), ceiling, and a skewed one.
BASES = {
    "floor": pose((0.5, -0.3, 0), (0, 0, math.pi)),
    "wall": pose((0, 0, 0.8), (0, math.pi / 2, 0)),
    "ceiling": pose((0.1, 0.2, 2.0), (math.pi, 0, 0.3)),
    "skewed": pose((0.3, 0.0, 0.5), (0.2, 1.1, -0.7)),
}
