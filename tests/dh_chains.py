"""Test arms for the general IK (issue 25): standard-DH 6R chains written as URDF in the
style of urdf/make_urdf.py, and their forward kinematics in plain numpy. Nothing here
calls weldcpp.

Convention (spec/robots.md "Conventions", ../shared/reference/cobots.md): row i is
(d_i, a_i, alpha_i, theta_offset_i) and maps DH frame i-1 to frame i as
Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i). In the URDF, link i's frame is DH frame
i-1 turned by joint i, so joint i's origin is M_{i-1} Rz(offset_i), with
M_i = Tz(d_i) Tx(a_i) Rx(alpha_i) (M_0 = identity); `flange` is DH frame 6 (origin M_6
after link6) and `weld_tip` the tool frame, fixed to the flange.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from dh_urdf import rpy

PI = math.pi
DEG = PI / 180


def rot_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return T


def translation(xyz) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = xyz
    return T


def torch(tip=(0.03, 0.0, 0.37), bend: float = PI / 4, stick_out: float = 0.015) -> np.ndarray:
    """Flange -> weld_tip of a swan-neck torch (spec/robots.md "Torch"): the contact tip at
    `tip` in the flange frame, the wire Ry(bend) of flange z, the wire tip `stick_out` further
    along the wire. The default is the PUMA-like's torch, which `wrist_offset` keeps."""
    return translation(tip) @ rot_y(bend) @ translation((0.0, 0.0, stick_out))


def random_rows(seed: int = 25) -> np.ndarray:
    """A seeded random 6R arm with no special axis pattern: every a_i of rows 1-5 in
    [0.08, 0.35] m (so consecutive axes never intersect), every alpha_i of rows 1-5 at
    20-70 degrees from a multiple of pi/2 (never parallel, never perpendicular), d_i in
    [-0.25, 0.35] m, random offsets. Row 6 only places the flange on axis 6 (d_6 > 0)."""
    rng = np.random.default_rng(seed)
    rows = np.zeros((6, 4))
    rows[:5, 1] = rng.uniform(0.08, 0.35, 5) * rng.choice([-1, 1], 5)
    rows[:5, 2] = rng.uniform(20, 70, 5) * DEG + rng.integers(0, 4, 5) * PI / 2 - PI
    rows[:, 0] = rng.uniform(-0.25, 0.35, 6)
    rows[5, 0] = rng.uniform(0.08, 0.2)
    rows[:, 3] = rng.uniform(-PI, PI, 6)
    return rows


H = PI / 2
# (d, a, alpha, theta offset) per row.
ROWS = {
    # spec/robots.md "PUMA-like arm" and "UR-like arm" (the bundled urdf/*.urdf): the
    # oracles are checked on these, where the closed forms answer.
    "puma_like": [(0.11, 0, H, 0), (0, 0.42, 0, 0), (0, 0, -H, 0), (0.38, 0, H, 0), (0, 0, -H, 0), (0, 0, 0, 0)],
    "ur_like": [(0.117, 0, H, 0), (0, 0.38, 0, 0), (0, 0.355, 0, 0), (-0.11, 0, H, 0), (0.22, 0, -H, 0),
                (0.19, 0, 0, 0)],
    # spec/robots.md "The third morphology": the PUMA-like table with d_5 = 0.10 m.
    "wrist_offset": [(0.11, 0, H, 0), (0, 0.42, 0, 0), (0, 0, -H, 0), (0.38, 0, H, 0), (0.10, 0, -H, 0),
                     (0, 0, 0, 0)],
    # ../shared/reference/cobots.md "FANUC CRX-10iA/L" (from FANUC-CORPORATION/fanuc_description
    # crx10ia_l_urdf_macro.xacro @ 250d3fa4: l_base 0.245, l_2 0.710, l_4 0.540, l_5 0.150, l_6 0.160).
    "crx10ial": [(0.245, 0, 90 * DEG, 180 * DEG), (0, 0.710, 180 * DEG, 90 * DEG), (0, 0, 90 * DEG, 180 * DEG),
                 (-0.540, 0, 90 * DEG, 180 * DEG), (0.150, 0, 90 * DEG, 180 * DEG), (-0.160, 0, 0, -90 * DEG)],
    # ../shared/reference/cobots.md "ABB GoFa CRB 15000-5/0.95" (ros-industrial/abb
    # crb15000_5_95_macro.xacro @ ed89b962; the same DH in rpiRobotics/cuspidal-path-planning
    # +gofa/derive_kin.m): the a_5 = 0.080 m offset makes axes 5 and 6 skew.
    "gofa": [(0.265, 0, 90 * DEG, 180 * DEG), (0, 0.444, 0, 90 * DEG), (0, 0.110, -90 * DEG, 0),
             (0.470, 0, 90 * DEG, 0), (0, 0.080, -90 * DEG, 0), (0.101, 0, 0, -90 * DEG)],
    # random_rows(25): no two consecutive axes intersect or are parallel.
    "random6r": random_rows(25).tolist(),
}


def modified(rows, changes: dict) -> list:
    """A copy of the rows with changes {(row, column): value}."""
    out = [list(r) for r in rows]
    for (i, j), v in changes.items():
        out[i][j] = v
    return out


# The same arm with a_1 = 0: axis 1 meets axis 2. Raghavan and Roth's elimination
# degenerates on it, but not on the chain reversed (tool to base), where the solver takes it.
ROWS["random6r_a1"] = modified(ROWS["random6r"], {(0, 1): 0.0})
# Also alpha_5 = 0 (axis 5 parallel to axis 6): the elimination degenerates both ways, and
# the solver falls back to the 2D search.
ROWS["random6r_a1_alpha5"] = modified(ROWS["random6r"], {(0, 1): 0.0, (4, 2): 0.0})
# The arms of the general solver (issue 25); the first two are the closed-form ones.
GENERAL = ["wrist_offset", "crx10ial", "gofa", "random6r"]
CLOSED_FORM = ["puma_like", "ur_like"]
# Tools: the spec's torches for the paper's arms (spec/robots.md "Torch"); the PUMA-like's
# for the others.
TOOLS = {"ur_like": torch(tip=(0.04, 0.0, 0.0))}


@dataclass(frozen=True)
class DhChain:
    name: str
    rows: np.ndarray  # (6, 4): d, a, alpha, theta offset
    tool: np.ndarray = field(default_factory=torch)  # flange -> weld_tip
    limits: np.ndarray | None = None  # (6, 2) lower, upper in rad; None: continuous joints

    def urdf(self) -> str:
        return urdf_from_rows(self.name, self.rows, self.tool, self.limits)

    def write_urdf(self, path: str | Path) -> Path:
        path = Path(path)
        path.write_text(self.urdf())
        return path

    def fk(self, q) -> np.ndarray:
        """weld_tip in the base frame, (4, 4) or (N, 4, 4)."""
        return fk(self.rows, q, self.tool)

    def frames(self, q) -> np.ndarray:
        """DH frames 0..6 (frame 6 = flange), (N, 7, 4, 4)."""
        return dh_frames(self.rows, q)


def chain(name: str, tool: np.ndarray | None = None, limits=None) -> DhChain:
    tool = TOOLS.get(name, torch()) if tool is None else tool
    return DhChain(name, np.array(ROWS[name], float), np.asarray(tool, float),
                   None if limits is None else np.asarray(limits, float))


# --- numpy forward kinematics ------------------------------------------------------------

def dh_matrices(rows: np.ndarray, q: np.ndarray) -> np.ndarray:
    """A_i(q_i) = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), shape (N, 6, 4, 4)."""
    d, a, alpha, off = rows.T
    t = q + off
    ct, st, ca, sa = np.cos(t), np.sin(t), np.cos(alpha), np.sin(alpha)
    A = np.zeros(q.shape + (4, 4))
    A[..., 0, 0], A[..., 0, 1], A[..., 0, 2], A[..., 0, 3] = ct, -st * ca, st * sa, a * ct
    A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st, ct * ca, -ct * sa, a * st
    A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = sa, ca, d
    A[..., 3, 3] = 1.0
    return A


def dh_frames(rows, q) -> np.ndarray:
    q = np.atleast_2d(np.asarray(q, float))
    A = dh_matrices(np.asarray(rows, float), q)
    F = np.empty((len(q), 7, 4, 4))
    F[:, 0] = np.eye(4)
    for i in range(6):
        F[:, i + 1] = F[:, i] @ A[:, i]
    return F


def fk(rows, q, tool) -> np.ndarray:
    single = np.ndim(q) == 1
    T = dh_frames(rows, q)[:, 6] @ tool
    return T[0] if single else T


# --- URDF ---------------------------------------------------------------------------------

def _fmt(x: float) -> str:
    return repr(float(x) + 0.0)


def _vec(v) -> str:
    return " ".join(_fmt(x) for x in v)


def _origin(T: np.ndarray) -> str:
    return f'<origin xyz="{_vec(T[:3, 3])}" rpy="{_vec(rpy(T[:3, :3]))}"/>'


def _fixed(d: float, a: float, alpha: float) -> np.ndarray:
    """M = Tz(d) Tx(a) Rx(alpha)."""
    c, s = math.cos(alpha), math.sin(alpha)
    return np.array([[1, 0, 0, a], [0, c, -s, 0], [0, s, c, d], [0, 0, 0, 1.0]])


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    return T


# A small inertial on every link (a 1 kg, 0.1 m sphere-like body at the link origin), so
# that loaders that want one (KDL dynamics, Pinocchio) accept the file.
_INERTIAL = ('    <inertial>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n      <mass value="1.0"/>\n'
             '      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>\n    </inertial>\n')


def urdf_from_rows(name: str, rows, tool=None, limits=None) -> str:
    """URDF text of a standard-DH 6R chain: base_link, link1..link6, flange, weld_tip.
    Joints are continuous unless `limits` ((6, 2) lower, upper in rad) are given."""
    rows = np.asarray(rows, float)
    tool = torch() if tool is None else np.asarray(tool, float)
    out = ['<?xml version="1.0"?>\n',
           (f"<!-- {name}: written by tests/dh_chains.py from a standard-DH table. Link i's frame is DH frame\n"
            "     i-1 turned by joint i; joint i+1's origin is DH row i, Tz(d) Tx(a) Rx(alpha), then the\n"
            "     row's theta offset Rz(offset). -->\n"),
           f'<robot name="{name}">\n', f'  <link name="base_link">\n{_INERTIAL}  </link>\n']
    parent, M = "base_link", np.eye(4)
    for i, (d, a, alpha, off) in enumerate(rows):
        link = f"link{i + 1}"
        out.append(f'  <link name="{link}">\n{_INERTIAL}  </link>\n')
        if limits is None:
            kind, lim = "continuous", '<limit velocity="1.0" effort="100.0"/>'
        else:
            lo, hi = limits[i]
            kind, lim = "revolute", f'<limit lower="{_fmt(lo)}" upper="{_fmt(hi)}" velocity="1.0" effort="100.0"/>'
        out.append(f'  <joint name="joint{i + 1}" type="{kind}">\n    <parent link="{parent}"/>\n'
                   f'    <child link="{link}"/>\n    {_origin(M @ _rot_z(off))}\n    <axis xyz="0 0 1"/>\n'
                   f"    {lim}\n  </joint>\n")
        parent, M = link, _fixed(d, a, alpha)
    out.append('  <link name="flange"/>\n')
    out.append(f'  <joint name="flange_mount" type="fixed">\n    <parent link="link6"/>\n    <child link="flange"/>\n'
               f"    {_origin(M)}\n  </joint>\n")
    out.append('  <link name="weld_tip"/>\n')
    out.append(f'  <joint name="tool_mount" type="fixed">\n    <parent link="flange"/>\n    <child link="weld_tip"/>\n'
               f"    {_origin(tool)}\n  </joint>\n")
    out.append("</robot>\n")
    return "".join(out)
