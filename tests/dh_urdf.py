"""Test robots: minimal URDF text written from a standard-DH table (independent of
urdf/make_urdf.py), with an optional base offset and tool transform."""

from __future__ import annotations

import math

import numpy as np

H = math.pi / 2
# Published parameters (d, a, alpha) of test robots of both families.
TEST_DH = {
    # spherical wrist with a shoulder offset (d3) and an elbow offset (a3): PUMA 560, Corke's standard DH
    "puma560": [(0.6718, 0, H), (0, 0.4318, 0), (0.15005, 0.0203, -H), (0.4318, 0, H), (0, 0, -H), (0, 0, 0)],
    "ur5e": [(0.1625, 0, H), (0, -0.425, 0), (0, -0.3922, 0), (0.1333, 0, H), (0.0997, 0, -H), (0.0996, 0, 0)],
    "ur10e": [(0.1807, 0, H), (0, -0.6127, 0), (0, -0.57155, 0), (0.17415, 0, H), (0.11985, 0, -H), (0.11655, 0, 0)],
}


def rpy(R: np.ndarray) -> tuple[float, float, float]:
    """URDF rpy with R = Rz(yaw) Ry(pitch) Rx(roll) (as urdf/make_urdf.py)."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-12:
        return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def _origin(T: np.ndarray) -> str:
    return '<origin xyz="{} {} {}" rpy="{} {} {}"/>'.format(*map(repr, map(float, T[:3, 3])), *map(repr, rpy(T[:3, :3])))


def dh_fixed(d, a, alpha) -> np.ndarray:
    c, s = math.cos(alpha), math.sin(alpha)
    return np.array([[1, 0, 0, a], [0, c, -s, 0], [0, s, c, d], [0, 0, 0, 1.0]])


def urdf_from_dh(name: str, rows, tool: np.ndarray | None = None, base: np.ndarray | None = None) -> str:
    """Links base -> l1..l6 -> flange (DH frame 6) -> tool; `base` places DH frame 0."""
    tool = np.eye(4) if tool is None else tool
    base = np.eye(4) if base is None else base
    parts = [f'<robot name="{name}"><link name="base"/>']
    parent, origin = "base", base
    for i, row in enumerate(rows, start=1):
        parts.append(f'<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="{parent}"/>'
                     f'<child link="l{i}"/>{_origin(origin)}<axis xyz="0 0 1"/>'
                     '<limit lower="-6.3" upper="6.3" velocity="1" effort="10"/></joint>')
        parent, origin = f"l{i}", dh_fixed(*row)
    parts.append(f'<link name="flange"/><joint name="jf" type="fixed"><parent link="l6"/><child link="flange"/>'
                 f'{_origin(origin)}</joint>')
    parts.append(f'<link name="tool"/><joint name="jt" type="fixed"><parent link="flange"/><child link="tool"/>'
                 f'{_origin(tool)}</joint></robot>')
    return "".join(parts)
