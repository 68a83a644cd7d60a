"""Write the paper's arms (urdf/puma_like, ur_like, wrist_offset.urdf) and four real cobots.

The paper's arms (spec/robots.md):
The DH tables, masses, torch offsets and limits are the spec's; the collision shapes
are our reconstruction (the paper's 3D models are not public), and so are the inertia
tensors, which the spec does not give: each body a solid cylinder of its largest collision
cylinder's radius and length, of the spec's mass, at the spec's centre of mass (see
inertia_cylinder). Run it after changing a
number here: `python urdf/make_urdf.py` (add `--check` to verify the files are current).

The real cobots (urdf/ur5e, ur10e, crx10ia_l, doosan_m1013.urdf) are the manufacturers'
joint chains, limits and inertials, transcribed with their sources in urdf/real_robots.py
and written by make_real; their collision capsules, torch and hose are ours (make_real's
comment). Every file gets one <weldcpp> element (METADATA, real_robots.REAL) that the
registry reads and URDF parsers ignore.

URDF frames vs standard DH (spec/robots.md "Conventions"): DH row i maps frame i-1 to
frame i as Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). URDF turns a joint *after* its origin,
so the frame of link i is DH frame i-1 turned by Rz(q_i), and the origin of joint i+1
is the fixed part M_i = Tz(d_i) Tx(a_i) Rx(alpha_i) = xyz (a_i, 0, d_i), rpy (alpha_i, 0, 0).
DH frame i is therefore link i's frame times M_i; the flange (DH frame 6) is a fixed
link after link6 with origin M_6. The hose, which the spec puts at the origin of DH frame 2,
is mapped into link 2's frame by M_2.

Centres of mass (spec/robots.md "Masses", corrected by issue 27): each row is in the frame
of joint i, F_i, not DH frame i. Link i's frame is T_{0,i-1} Rz(q_i), so the UR-like's
F_i = T_{0,i-1} Rz(q_i) is link i's frame itself and the PUMA-like's
F_i = T_{0,i-1} Rz(q_i) Tz(d_i) is link i's frame moved d_i along its z (COM_AT_D).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
from real_robots import COLLISION, REAL

HERE = Path(__file__).resolve().parent
PI = math.pi

# spec/robots.md: DH rows (d, a, alpha), i = 1..6.
DH = {
    "puma_like": [
        (0.11, 0.0, PI / 2),
        (0.0, 0.42, 0.0),
        (0.0, 0.0, -PI / 2),
        (0.38, 0.0, PI / 2),  # the forearm is d_4 (spec: the paper prints it on row 3)
        (0.0, 0.0, -PI / 2),
        (0.0, 0.0, 0.0),
    ],
    # spec/robots.md "The third morphology": the PUMA-like table with the wrist offset of the
    # FANUC CRX / Yaskawa HC10 family, d_5 = 0.10 m (axes 5 and 6 meet 0.10 m from where
    # axes 4 and 5 meet, along axis 5). Everything else is the PUMA-like arm's.
    "wrist_offset": [
        (0.11, 0.0, PI / 2),
        (0.0, 0.42, 0.0),
        (0.0, 0.0, -PI / 2),
        (0.38, 0.0, PI / 2),
        (0.10, 0.0, -PI / 2),
        (0.0, 0.0, 0.0),
    ],
    "ur_like": [
        (0.117, 0.0, PI / 2),
        (0.0, 0.38, 0.0),
        (0.0, 0.355, 0.0),
        (-0.11, 0.0, PI / 2),
        (0.22, 0.0, -PI / 2),
        (0.19, 0.0, 0.0),
    ],
}

# spec/robots.md "Masses": (mass kg, centre of mass in the frame of joint i, F_i), row 6
# includes the torch.
MASSES = {
    "ur_like": [
        (1.04, (0, -0.08, 0)),
        (3.19, (0.362, 0, 0.05)),
        (0.89, (0.295, 0, 0)),
        (0.74, (0, 0, 0)),
        (0.74, (0, 0, 0)),
        (2.00, (0, -0.03, 0.08)),
    ],
    "puma_like": [
        (1.04, (0, 0.08, 0)),
        (3.21, (0.4, 0, 0)),
        (1.04, (0, 0.05, 0)),
        (0.86, (0, 0.1, -0.05)),
        (0.74, (0, 0, 0)),
        (2.00, (-0.03, 0, 0.11)),
    ],
}
HOSE_MASS = 2.0  # spec/robots.md: a 2 kg point mass at the origin of DH frame 2, on body 2

MASSES["wrist_offset"] = MASSES["puma_like"]  # spec/robots.md "The third morphology": the PUMA-like's

# spec/robots.md "Masses": F_i is link i's frame moved d_i along its z where COM_AT_D, link
# i's frame itself otherwise.
# PUMA-like, F_i = T_{0,i-1} Rz(q_i) Tz(d_i) (Khalil and Dombre's frame i); UR-like,
# F_i = T_{0,i-1} Rz(q_i) (Hawkins's frame at the actuator of joint i). wrist_offset takes
# the PUMA-like's rule with its table: the spec calls it the PUMA-like arm with d_5 = 0.10
# and gives it the PUMA-like's masses, which are Khalil and Dombre's rows, so row 5 sits at
# r_5 = d_5 on joint 5's axis (where the common normal to joint 6 starts) as rows 4-6 sit at
# the wrist centre on the PUMA-like; the older "in their DH frames" of that section is the
# reading the Masses section corrects. Row 5's centre of mass, (0, 0, 0), is then at the
# origin of DH frame 5 (joint 6's actuator, 0.10 m out); the UR-like's rule would put it
# back at the wrist centre. Rows 1-4 and 6 are the PUMA-like's, placed alike.
COM_AT_D = {"puma_like": True, "wrist_offset": True, "ur_like": False}

# spec/robots.md "Limits": 5 rpm / 65 N·m for joints 1-3, 10 rpm / 20 N·m for joints 4-6.
RPM = 2 * PI / 60
SPEED = [5 * RPM] * 3 + [10 * RPM] * 3
EFFORT = [65.0] * 3 + [20.0] * 3

# spec/robots.md "Torch": contact tip in the flange frame; wire = Ry(+45 deg) of flange z.
CONTACT_TIP = {"puma_like": (0.03, 0.0, 0.37), "wrist_offset": (0.03, 0.0, 0.37), "ur_like": (0.04, 0.0, 0.0)}
TORCH_BEND = PI / 4
STICK_OUT = 0.015  # spec/welding.md default; weld_tip is the wire tip

# Collision shapes: spec/robots.md "Collision geometry" asks for actuators of about
# 0.11 m (joints 1-3) and 0.09 m (joints 4-6) diameter along their axes, 0.08 m tubes
# between them, a 0.04 m torch tube with a 45-degree neck and a 0.02 m nozzle, a small
# camera box. Each shape is ("cyl", p0, p1, radius) between two points, or
# ("box", centre, size), in the URDF frame of its link. The actuator of joint i+1 is
# carried by link i (its stator). Clearances: bodies that are not adjacent keep more
# than the 0.01 m margin at every posture where the arm is not folded onto itself; the
# forearm (link 4 on the PUMA-like arm, link 4's housing on the UR-like arm) reaches the
# upper arm (link 2) when the elbow folds, the self-collision the paper reports.
R13, R46, RT = 0.055, 0.045, 0.04  # actuator radii, tube radius
GEOMETRY = {
    "puma_like": {
        "base_link": [("cyl", (0, 0, 0), (0, 0, 0.05), R13)],
        "link1": [
            ("cyl", (0, 0, 0.05), (0, 0, 0.11), R13),  # column up to the shoulder
            ("cyl", (0, -0.06, 0.11), (0, 0.06, 0.11), R13),  # joint 2 actuator
        ],
        "link2": [
            ("cyl", (0, 0, 0), (0.42, 0, 0), RT),  # upper arm
            ("cyl", (0.42, 0, -0.06), (0.42, 0, 0.06), R13),  # joint 3 actuator
        ],
        "link3": [("cyl", (0, 0, 0), (0, 0.10, 0), R46)],  # joint 4 actuator (elbow housing)
        "link4": [
            ("cyl", (0, 0, 0.10), (0, 0, 0.38), RT),  # forearm, rolling with joint 4
            ("cyl", (0, -0.045, 0.38), (0, 0.045, 0.38), R46),  # joint 5 actuator at the wrist centre
        ],
        "link5": [("cyl", (0, 0, 0), (0, 0.04, 0), R46)],  # joint 6 actuator
        "link6": [],
    },
    "ur_like": {
        "base_link": [("cyl", (0, 0, 0), (0, 0, 0.05), R13)],
        "link1": [
            ("cyl", (0, 0, 0.05), (0, 0, 0.117), R13),
            ("cyl", (0, -0.06, 0.117), (0, 0.06, 0.117), R13),  # joint 2 actuator
        ],
        "link2": [
            ("cyl", (0, 0, 0), (0.38, 0, 0), RT),  # upper arm
            ("cyl", (0.38, 0, -0.06), (0.38, 0, 0.06), R13),  # joint 3 actuator
        ],
        "link3": [
            ("cyl", (0, 0, 0), (0.355, 0, 0), RT),  # forearm
            ("cyl", (0.355, 0, -0.05), (0.355, 0, 0.05), R46),  # joint 4 actuator
        ],
        "link4": [
            ("cyl", (0, 0, -0.04), (0, 0, -0.11), R46),  # wrist 1 housing, offset d_4
            ("cyl", (0, -0.05, -0.11), (0, 0.05, -0.11), R46),  # joint 5 actuator
        ],
        "link5": [
            ("cyl", (0, 0, 0.05), (0, 0, 0.22), RT),  # wrist 2 tube along d_5
            ("cyl", (0, -0.045, 0.22), (0, 0.045, 0.22), R46),  # joint 6 actuator
        ],
        "link6": [],
    },
}
# wrist_offset: the PUMA-like's shapes, with joint 6's actuator at the offset (spec/robots.md:
# "joint 5's housing sits at the offset"): link 5 carries a 0.09 m housing along joint 5's
# axis (its z) from the wrist to the offset, then joint 6's actuator along joint 6's axis
# (link 5's y, DH row 5's Rx(-pi/2)), 0.10 m out.
GEOMETRY["wrist_offset"] = dict(GEOMETRY["puma_like"])
GEOMETRY["wrist_offset"]["link5"] = [
    ("cyl", (0, 0, 0.045), (0, 0, 0.10), R46),  # joint 5 housing out to the offset
    ("cyl", (0, 0, 0.10), (0, 0.04, 0.10), R46),  # joint 6 actuator
]

# Torch, in the flange frame: a straight 0.04 m tube along flange z up to the 45-degree
# bend, then the 0.02 m nozzle along the wire to the contact tip. spec/robots.md excludes
# "the last 0.03 m of the nozzle" against the workpiece, the nozzle's end being 15 mm from
# the joint: the nozzle is longer than that. Reconstruction: 0.06 m long (a common MIG
# nozzle length), its last 0.03 m its own link "nozzle" (so that the allowed-collision
# list can name it), its first 0.03 m part of the torch link. Behind it the 0.04 m tube
# keeps more than the 0.01 m margin from both plates of a 45-degree fillet.
TORCH_START = {"puma_like": 0.06, "wrist_offset": 0.06, "ur_like": -0.14}
NOZZLE_LENGTH = 0.06
NOZZLE_EXCLUDED = 0.03
CAMERA = {  # box centre in the flange frame, on the bend side (+x) of the torch tube
    "puma_like": ((0.04, 0.0, 0.22), (0.03, 0.03, 0.05)),
    "wrist_offset": ((0.04, 0.0, 0.22), (0.03, 0.03, 0.05)),
    "ur_like": ((0.04, 0.0, -0.09), (0.03, 0.03, 0.05)),
}

# spec/robots.md "Real robots": the same cobot torch on every real robot, contact tip at
# (0.04, 0, 0.20) in the flange frame. Its straight tube starts at the flange face; the
# camera sits on the bend side, 0.05 m below the bend (as on the UR-like arm).
REAL_TORCH_MASS, REAL_TORCH_COM = 1.5, (0.03, 0.0, 0.08)  # torch and bracket, flange frame
for _name in REAL:
    CONTACT_TIP[_name] = (0.04, 0.0, 0.20)
    TORCH_START[_name] = 0.0
    CAMERA[_name] = ((0.04, 0.0, 0.11), (0.03, 0.03, 0.05))

# The <weldcpp> element of each file (read by the registry; urdfdom, KDL, Pinocchio and
# yourdfpy ignore unknown elements). l_arm: spec/robots.md.
PAPER = "welding-morphologies methodology paper: tables DH Parameters, Masses and center of mass positions"
METADATA = {
    "puma_like": {"title": "PUMA-like arm (paper)", "morphology": "puma_like", "l_arm": 0.793,
                  "group": "paper", "source": PAPER},
    "ur_like": {"title": "UR-like arm (paper)", "morphology": "ur_like", "l_arm": 0.735,
                "group": "paper", "source": PAPER},
    "wrist_offset": {"title": "Anthropomorphic arm with a wrist offset (paper's PUMA-like, d5 = 0.10 m)",
                     "morphology": "wrist_offset", "l_arm": 0.793, "group": "paper",
                     "source": PAPER + "; wrist offset of the FANUC CRX / Yaskawa HC10 family"},
}
for _name, _robot in REAL.items():
    METADATA[_name] = {key: _robot[key] for key in ("title", "morphology", "l_arm", "source")} | {"group": "real"}


def metadata_xml(robot: str) -> str:
    """The <weldcpp> element, its attributes in a fixed order."""
    m = METADATA[robot] | {"l_arm": fmt(round(METADATA[robot]["l_arm"], 9))}
    keys = ("title", "morphology", "l_arm", "group", "source")
    return "  <weldcpp " + " ".join(f"{k}={quoteattr(str(m[k]))}" for k in keys) + "/>\n"


def fmt(x: float) -> str:
    """Shortest repr that round-trips, with -0 written as 0."""
    return repr(float(x) + 0.0)


def vec(v) -> str:
    return " ".join(fmt(x) for x in v)


def rpy_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """URDF rpy with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-12:  # gimbal lock: put everything in roll
        return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def rot_z_to(u: np.ndarray) -> np.ndarray:
    """A rotation taking z to the unit vector u (URDF cylinders lie along z)."""
    u = u / np.linalg.norm(u)
    z = np.array([0.0, 0.0, 1.0])
    c = float(z @ u)
    if c > 1 - 1e-12:
        return np.eye(3)
    if c < -1 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    k = np.cross(z, u)
    s = np.linalg.norm(k)
    k /= s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * K + (1 - c) * K @ K


def dh_fixed(d: float, a: float, alpha: float) -> np.ndarray:
    """M_i = Tz(d) Tx(a) Rx(alpha) as a 4x4 matrix."""
    c, s = math.cos(alpha), math.sin(alpha)
    return np.array([[1, 0, 0, a], [0, c, -s, 0], [0, s, c, d], [0, 0, 0, 1.0]])


def shape_xml(shape) -> str:
    if shape[0] == "cyl":
        _, p0, p1, r = shape
        p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
        mid, axis = (p0 + p1) / 2, p1 - p0
        rpy = rpy_from_matrix(rot_z_to(axis))
        geom = f'<cylinder radius="{fmt(r)}" length="{fmt(np.linalg.norm(axis))}"/>'
        origin = f'<origin xyz="{vec(mid)}" rpy="{vec(rpy)}"/>'
    elif shape[0] == "sphere":
        _, centre, r = shape
        geom = f'<sphere radius="{fmt(r)}"/>'
        origin = f'<origin xyz="{vec(centre)}" rpy="0 0 0"/>'
    else:
        _, centre, size = shape
        geom = f'<box size="{vec(size)}"/>'
        origin = f'<origin xyz="{vec(centre)}" rpy="0 0 0"/>'
    return f"    <collision>\n      {origin}\n      <geometry>{geom}</geometry>\n    </collision>\n"


def inertia_cylinder(robot: str, i: int):
    """Body i's inertia cylinder (issue 15): spec/robots.md gives masses and centres of mass
    but no inertia tensors, which the dynamic torques need. Assumption: the body's mass is a
    solid cylinder of the radius, length and axis of its largest collision cylinder (by
    volume) among the links that move with joint i (body 6: the torch tube, the torch being
    part of row 6), centred on the spec's centre of mass, so that the mass and centre of
    mass, hence the static torques, are the spec's. Returns (radius, length, axis) in link
    i's URDF frame."""
    shapes = [s for s in GEOMETRY[robot][f"link{i}"] if s[0] == "cyl"]
    if i == 6:  # the torch hangs on the flange, DH frame 6 = link6's frame times M_6
        d, a, alpha = DH[robot][5]
        M = dh_fixed(d, a, alpha)
        tube = torch_shapes(robot)[0][0]
        shapes.append(("cyl", *((M @ np.array([*p, 1.0]))[:3] for p in tube[1:3]), tube[3]))
    _, p0, p1, r = max(shapes, key=lambda s: s[3] ** 2 * np.linalg.norm(np.subtract(s[2], s[1])))
    axis = np.subtract(p1, p0)
    return r, float(np.linalg.norm(axis)), axis


def inertial_xml(mass: float, com, cylinder=None) -> str:
    """An <inertial>: the spec's mass at its centre of mass, with the tensor of a solid
    cylinder (radius r, length L, axis along the inertial frame's z: Ixx = Iyy =
    m (3 r^2 + L^2) / 12, Izz = m r^2 / 2) when ``cylinder`` = (r, L, axis) is given (see
    inertia_cylinder); a point mass otherwise (the hose package, spec/robots.md)."""
    rpy, moments = (0, 0, 0), (0.0, 0.0, 0.0)
    if cylinder is not None:
        r, length, axis = cylinder
        rpy = rpy_from_matrix(rot_z_to(np.asarray(axis, float)))
        transverse = mass * (3 * r**2 + length**2) / 12
        moments = (transverse, transverse, mass * r**2 / 2)
    ixx, iyy, izz = (fmt(round(x, 12)) if x else "0" for x in moments)
    return (
        f'    <inertial>\n      <origin xyz="{vec(com)}" rpy="{vec(rpy)}"/>\n      <mass value="{fmt(mass)}"/>\n'
        f'      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>\n    </inertial>\n'
    )


def link_xml(name: str, shapes=(), inertial: str = "") -> str:
    body = inertial + "".join(shape_xml(s) for s in shapes)
    return f'  <link name="{name}">\n{body}  </link>\n' if body else f'  <link name="{name}"/>\n'


def fixed_joint_xml(name: str, parent: str, child: str, xyz, rpy=(0, 0, 0)) -> str:
    return (
        f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>\n  </joint>\n'
    )


def torch_shapes(robot: str):
    """Torch tube and nozzle in the flange frame (spec/robots.md: Torch)."""
    tip = np.array(CONTACT_TIP[robot])
    wire = np.array([math.sin(TORCH_BEND), 0.0, math.cos(TORCH_BEND)])
    # The wire leaves the straight tube (on flange z) at 45 degrees: the bend is where the
    # wire's line meets flange z. The nozzle runs along the wire and reaches back past it.
    bend = tip - (tip[0] / wire[0]) * wire
    nozzle_start = tip - NOZZLE_LENGTH * wire
    excluded_start = tip - NOZZLE_EXCLUDED * wire
    tube = [("cyl", (0, 0, TORCH_START[robot]), bend, 0.02), ("cyl", nozzle_start, excluded_start, 0.01)]
    nozzle = [("cyl", excluded_start, tip, 0.01)]
    return tube, nozzle


def make(robot: str) -> str:
    com_frame = "link i's frame moved d_i along its z" if COM_AT_D[robot] else "link i's frame"
    out = [
        '<?xml version="1.0"?>\n',
        (f"<!-- {robot}: generated by urdf/make_urdf.py from spec/robots.md (DH tables, masses,\n"
        "     torch offsets, limits); do not edit by hand. Link i's frame is DH frame i-1 turned\n"
        "     by joint i; joint i+1's origin is DH row i, Tz(d) Tx(a) Rx(alpha). Inertials are the\n"
        "     spec's masses at its centres of mass in the frame of joint i (spec/robots.md\n"
        f"     \"Masses\", corrected): {com_frame}.\n"
        "     hose_package is the 2 kg point mass of the hose at the origin of DH frame 2, on body 2.\n"
        "     The spec gives no inertia tensors: each body's is a solid cylinder of the spec's mass\n"
        "     with the radius, length and axis of the body's largest collision cylinder (body 6: the\n"
        "     torch tube), centred on the spec's centre of mass (the inertial frame's z is the\n"
        "     cylinder axis). Collision shapes are a reconstruction (the paper's models are not\n"
        "     public). -->\n"),
        f'<robot name="{robot}">\n',
        metadata_xml(robot),
    ]
    geometry = GEOMETRY[robot]
    out.append(link_xml("base_link", geometry["base_link"]))
    parent = "base_link"
    origin = np.eye(4)  # origin of joint i = M_{i-1} (identity for joint 1)
    for i in range(6):
        name = f"link{i + 1}"
        d, a, alpha = DH[robot][i]
        M = dh_fixed(d, a, alpha)
        mass, com = MASSES[robot][i]
        com_link = np.add(com, (0.0, 0.0, d if COM_AT_D[robot] else 0.0))  # from F_i to link i's frame
        out.append(link_xml(name, geometry[name], inertial_xml(mass, com_link, inertia_cylinder(robot, i + 1))))
        out.append(
            f'  <joint name="joint{i + 1}" type="continuous">\n    <parent link="{parent}"/>\n'
            f'    <child link="{name}"/>\n'
            f'    <origin xyz="{vec(origin[:3, 3])}" rpy="{vec(rpy_from_matrix(origin[:3, :3]))}"/>\n'
            '    <axis xyz="0 0 1"/>\n'
            f'    <limit velocity="{fmt(SPEED[i])}" effort="{fmt(EFFORT[i])}"/>\n  </joint>\n'
        )
        parent, origin = name, M
    d, a, alpha = DH[robot][1]
    out.append(link_xml("hose_package", (), inertial_xml(HOSE_MASS, (0, 0, 0))))
    out.append(fixed_joint_xml("hose_mount", "link2", "hose_package", (a, 0, d)))
    out.append(link_xml("flange"))
    out.append(fixed_joint_xml("flange_mount", "link6", "flange", origin[:3, 3], rpy_from_matrix(origin[:3, :3])))
    tube, _ = torch_shapes(robot)
    out.append(link_xml("torch", tube))
    out.append(torch_end_xml(robot))
    out.append("</robot>\n")
    return "".join(out)


def torch_end_xml(robot: str) -> str:
    """The torch's fixed links after the `torch` link (spec/robots.md "Torch"): the nozzle,
    contact_tip, weld_tip (the wire tip, STICK_OUT further along the wire) and the camera."""
    out = [fixed_joint_xml("torch_mount", "flange", "torch", (0, 0, 0))]
    _, nozzle = torch_shapes(robot)
    out.append(link_xml("nozzle", nozzle))
    out.append(fixed_joint_xml("nozzle_mount", "torch", "nozzle", (0, 0, 0)))
    out.append(link_xml("contact_tip"))
    out.append(fixed_joint_xml("contact_tip_mount", "torch", "contact_tip", CONTACT_TIP[robot], (0, TORCH_BEND, 0)))
    out.append(link_xml("weld_tip"))
    out.append(fixed_joint_xml("stick_out", "contact_tip", "weld_tip", (0, 0, STICK_OUT)))
    centre, size = CAMERA[robot]
    out.append(link_xml("camera", [("box", centre, size)]))
    out.append(fixed_joint_xml("camera_mount", "torch", "camera", (0, 0, 0)))
    return "".join(out)


def capsule_xml(row) -> str:
    """A measured collision row (real_robots.COLLISION) as URDF collisions, after a comment
    giving its size and source: a flat-ended cylinder as one <cylinder>; a capsule, which URDF
    lacks, as a <cylinder> p0 -> p1 of radius r and a <sphere> at each end (one sphere where
    p0 = p1)."""
    kind, p0, p1, r, source = row
    note = f"    <!-- {kind} {vec(p0)} -> {vec(p1)}, r {fmt(r)}: fitted round {source} -->\n"
    if kind == "cylinder":
        return note + shape_xml(("cyl", p0, p1, r))
    shapes = [("sphere", p0, r)] if tuple(p0) == tuple(p1) else [("cyl", p0, p1, r), ("sphere", p0, r), ("sphere", p1, r)]
    return note + "".join(shape_xml(x) for x in shapes)


def full_inertial_xml(mass: float, com, rpy, tensor) -> str:
    """The manufacturer's <inertial>, as written in its file."""
    moments = " ".join(f'{k}="{fmt(v)}"' for k, v in zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), tensor))
    return (
        f'    <inertial>\n      <origin xyz="{vec(com)}" rpy="{vec(rpy)}"/>\n      <mass value="{fmt(mass)}"/>\n'
        f'      <inertia {moments}/>\n    </inertial>\n'
    )


def real_link_xml(robot: str, name: str) -> str:
    data = REAL[robot]["inertials"].get(name)
    body = (full_inertial_xml(*data) if data else "") + "".join(capsule_xml(r) for r in COLLISION[robot].get(name, ()))
    return f'  <link name="{name}">\n{body}  </link>\n' if body else f'  <link name="{name}"/>\n'


REAL_ASSUMPTIONS = (
    "Ours, not the manufacturer's (assumptions): the collision shapes are capsules (a cylinder\n"
    "     and a sphere at each end) and, on base_link, a flat-ended cylinder, each fitted by us\n"
    "     round the manufacturer's collision mesh of the link (every vertex inside; the comment\n"
    "     before each names the mesh; no mesh is copied); the welding torch on the flange (the\n"
    "     same on every real robot: tube from the flange face to a 45-degree swan neck, nozzle,\n"
    "     contact tip at (0.04, 0, 0.20) in the flange frame, wire along Ry(45 deg) of flange z;\n"
    "     torch and bracket 1.5 kg with its centre of mass at (0.03, 0, 0.08), inertia a solid\n"
    "     cylinder of the tube's size; a camera box); the hose package, a 2 kg point mass on the\n"
    "     upper arm at the elbow joint's axis. The torch and hose are as for the paper's arms."
)


def make_real(robot: str) -> str:
    """A real cobot: the manufacturer's chain (real_robots.REAL) with our collision capsules
    (real_robots.COLLISION), torch and hose."""
    data = REAL[robot]
    header = data["header"].replace("\n", "\n     ")
    out = [
        '<?xml version="1.0"?>\n',
        (f"<!-- {data['title']} ({robot}): generated by urdf/make_urdf.py from urdf/real_robots.py; do not\n"
         f"     edit by hand. Source: {data['source']}.\n     {header}\n     {REAL_ASSUMPTIONS} -->\n"),
        f'<robot name="{robot}">\n',
        metadata_xml(robot),
        real_link_xml(robot, "base_link"),
    ]
    if "fixed_base" in data:
        child, xyz, rpy = data["fixed_base"]
        out.append(real_link_xml(robot, child))
        out.append(fixed_joint_xml(f"base_link-{child}", "base_link", child, xyz, rpy))
    for name, parent, child, xyz, rpy, axis, lower, upper, velocity, effort in data["joints"]:
        out.append(real_link_xml(robot, child))
        out.append(
            f'  <joint name="{name}" type="revolute">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>\n    <axis xyz="{vec(axis)}"/>\n'
            f'    <limit lower="{fmt(lower)}" upper="{fmt(upper)}" velocity="{fmt(velocity)}" effort="{fmt(effort)}"/>\n'
            "  </joint>\n"
        )
    arm, elbow = data["hose"]
    out.append(link_xml("hose_package", (), inertial_xml(HOSE_MASS, (0, 0, 0))))
    out.append(fixed_joint_xml("hose_mount", arm, "hose_package", elbow))
    last, xyz, rpy = data["flange"]
    out.append(link_xml("flange"))
    out.append(fixed_joint_xml("flange_mount", last, "flange", xyz, rpy))
    tube, _ = torch_shapes(robot)
    _, t0, t1, tr = tube[0]
    cylinder = (tr, float(np.linalg.norm(np.subtract(t1, t0))), np.subtract(t1, t0))
    out.append(link_xml("torch", tube, inertial_xml(REAL_TORCH_MASS, REAL_TORCH_COM, cylinder)))
    out.append(torch_end_xml(robot))
    out.append("</robot>\n")
    return "".join(out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if a file differs from what would be written")
    args = parser.parse_args(argv)
    stale = []
    for robot in [*DH, *REAL]:
        path = HERE / f"{robot}.urdf"
        text = make(robot) if robot in DH else make_real(robot)
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(path.name)
        else:
            path.write_text(text)
    if stale:
        print("out of date: " + ", ".join(stale) + " (run python urdf/make_urdf.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
