"""The robot registry: the bundled robots and any URDF file a user brings.

Each bundled URDF carries one ``<weldcpp .../>`` element under ``<robot>`` (urdfdom, KDL and
Pinocchio ignore it) that says what the registry needs and the URDF cannot: the robot's
title, its morphology (one of the paper's three, docs/robots.md), the normalisation length
``L_arm`` of the criteria, its group (``paper`` or ``real``) and its source. A user's URDF
without the element is registered as it is: morphology unknown, ``L_arm`` the upper arm plus
the forearm (:func:`arm_length`), group ``user``. An element may give some attributes only
(``<weldcpp l_arm="1.2"/>``: morphology unknown). A xacro file, or a URDF with ``package://``
mesh URIs, is read through a resolved copy in the cache (weldcpp.urdf_sources).

>>> [r.name for r in weldcpp.robots.select(["paper"])]
['puma_like', 'ur_like', 'wrist_offset']
>>> weldcpp.robots.load("crx10ia_l").ik_method
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from . import urdf_sources
from ._core import Robot

_URDF_DIR = Path(__file__).resolve().parent / "urdf"

# The paper's three morphologies (its survey of cobots, Figure 1), in the paper's order.
MORPHOLOGIES = ("puma_like", "wrist_offset", "ur_like")
GROUPS = ("paper", "real", "user")
# Selection words of --robots: every bundled robot, or the paper's comparison (its two arms
# and its third morphology).
ALL, PAPER = "all", "paper"


class RobotError(ValueError):
    """An unknown robot name, a URDF that cannot be read, or a bad <weldcpp> element; one line."""


@dataclass(frozen=True)
class RobotInfo:
    """A registered robot. ``ref`` is what the engine loads it by (the bundled name, or the
    URDF's path for a user's robot); ``name`` is what results call it."""

    name: str
    path: Path
    title: str
    morphology: str  # one of MORPHOLOGIES, or "" for a user's robot without the element
    l_arm: float | None  # None: arm_length(), the upper arm plus the forearm
    group: str  # one of GROUPS
    source: str

    @property
    def bundled(self) -> bool:
        # By where the file is, not by its <weldcpp group>: a copy of a bundled URDF (a
        # user's edit, or a weldcpp.robot_uncertainty variant) keeps the element, and the
        # engine must load the copy, not the bundled file of the same name.
        return self.path.parent == _URDF_DIR

    @property
    def ref(self) -> str:
        return self.name if self.bundled else str(self.path)


def _read(path: Path, group_if_missing: str) -> RobotInfo:
    """A URDF's registry entry from its <robot name> and <weldcpp> element."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise RobotError(f"{path}: cannot read the URDF ({e})") from None
    if root.tag != "robot" or not root.get("name"):
        raise RobotError(f"{path}: not a URDF (expected a <robot name=...> root element)")
    meta = root.find("weldcpp")
    if meta is None:
        return RobotInfo(root.get("name"), path, root.get("name"), "", None, group_if_missing, "")
    where = f"{path}: <weldcpp>"
    morphology = meta.get("morphology")
    if morphology is None and group_if_missing == "user":  # a user's element may give L_arm alone
        morphology = ""
    elif morphology not in MORPHOLOGIES:
        raise RobotError(f"{where} morphology: expected one of {', '.join(MORPHOLOGIES)}, got {morphology!r}")
    group = meta.get("group", group_if_missing)
    if group not in GROUPS:
        raise RobotError(f"{where} group: expected one of {', '.join(GROUPS)}, got {group!r}")
    if meta.get("l_arm") is None and morphology == "":
        return RobotInfo(root.get("name"), path, meta.get("title", root.get("name")), "", None, group,
                         meta.get("source", ""))
    try:
        l_arm = float(meta.get("l_arm", "nan"))
    except ValueError:
        l_arm = math.nan
    if not (math.isfinite(l_arm) and l_arm > 0):
        raise RobotError(f"{where} l_arm: expected a positive length in metres, got {meta.get('l_arm')!r}")
    return RobotInfo(root.get("name"), path, meta.get("title", root.get("name")), morphology, l_arm, group,
                     meta.get("source", ""))


@cache
def _bundled() -> dict[str, RobotInfo]:
    out = {}
    for path in sorted(_URDF_DIR.glob("*.urdf")):
        info = _read(path, "real")
        if info.name != path.stem:  # the file's stem is the name users type
            raise RobotError(f"{path}: robot name {info.name!r} differs from the file name")
        out[info.name] = info
    # The paper's arms first, in the paper's order, then the real robots by name.
    return dict(sorted(out.items(), key=lambda kv: (GROUPS.index(kv[1].group),
                                                    MORPHOLOGIES.index(kv[1].morphology)
                                                    if kv[1].group == "paper" else 0, kv[0])))


def bundled() -> dict[str, RobotInfo]:
    """The bundled robots by name: the paper's arms first, then the real cobots."""
    return dict(_bundled())


def names() -> list[str]:
    """Names of the bundled robots (the paper's arms first)."""
    return list(_bundled())


def paper() -> list[str]:
    """The paper's comparison: its two arms and its third morphology."""
    return [n for n, r in _bundled().items() if r.group == "paper"]


def _choices() -> str:
    return f"bundled robots: {', '.join(names())}; or '{ALL}', '{PAPER}' or a URDF file path"


def info(robot: str | RobotInfo, package_path=None) -> RobotInfo:
    """A bundled robot by name, or a URDF or xacro file by path (RobotError otherwise).
    ``package_path``: folders where ``package://`` URIs are looked for before
    ``ROS_PACKAGE_PATH`` (weldcpp.urdf_sources)."""
    if isinstance(robot, RobotInfo):
        return robot
    robot = str(robot)
    if robot in _bundled():
        return _bundled()[robot]
    path = Path(robot).expanduser()
    if path.suffix == ".urdf" or urdf_sources.is_xacro(path) or path.is_file():
        if not path.is_file():
            raise RobotError(f"robot file {robot!r} does not exist")
        dirs = tuple(map(str, urdf_sources.package_dirs(package_path)))  # ROS_PACKAGE_PATH now, as a key
        return _user(str(path.resolve()), dirs)
    raise RobotError(f"unknown robot {robot!r}; {_choices()}")


@cache
def _user(path: str, package_dirs: tuple) -> RobotInfo:
    try:
        plain = urdf_sources.resolved(Path(path), list(package_dirs))
    except urdf_sources.SourceError as e:
        raise RobotError(str(e)) from None
    return _read(plain, "user")


def select(items, package_path=None) -> list[RobotInfo]:
    """``--robots``: names, URDF paths, ``all`` (every bundled robot) and ``paper`` (the
    paper's three morphologies), in the order given, without repeats. Two robots of one
    selection may not share a name (results are keyed by it)."""
    out: dict[str, RobotInfo] = {}
    for item in items:
        group = names() if item == ALL else paper() if item == PAPER else [item]
        for r in (info(x, package_path) for x in group):
            if r.name in out and out[r.name].path != r.path:
                raise RobotError(f"two robots named {r.name!r}: {out[r.name].path} and {r.path}; "
                                 "rename one (<robot name=...>)")
            out.setdefault(r.name, r)
    return list(out.values())


def urdf_path(robot: str | RobotInfo) -> Path:
    """Path of a robot's URDF file."""
    return info(robot).path


def _line_distance(p1, d1, p2, d2) -> float:
    n = np.cross(d1, d2)
    if np.linalg.norm(n) < 1e-9:  # parallel
        return float(np.linalg.norm(np.cross(p2 - p1, d1)))
    return float(abs(np.dot(p2 - p1, n)) / np.linalg.norm(n))


def arm_length(model: Robot) -> float | None:
    """L_arm of an arm whose URDF does not state it: the upper arm, the distance between
    joint axes 2 and 3, plus the forearm, the distance from axis 3 to the wrist centre (the
    point of axis 4 nearest axis 5). Both are fixed in the links, so any posture gives them;
    this is |a2| + |a3| of a UR's DH table and |a2| + |d4| of the others' (every bundled
    real robot's stated L_arm). None when axes 4 and 5 are parallel (no wrist centre)."""
    q = np.zeros(6)
    J, tip = model.jacobian(q), model.fk(q)[:3, 3]
    axes = J[3:].T  # unit joint axes in the base frame
    # v_i = w_i x (tip - p_i) gives the point of axis i nearest the tool: tip + w_i x v_i.
    points = [tip + np.cross(w, v) for w, v in zip(axes, J[:3].T)]
    (p4, d4), (p5, d5) = (points[3], axes[3]), (points[4], axes[4])
    a = np.array([[d4 @ d4, -d4 @ d5], [d4 @ d5, -d5 @ d5]])
    if abs(np.linalg.det(a)) < 1e-9:
        return None
    s, _ = np.linalg.solve(a, [(p5 - p4) @ d4, (p5 - p4) @ d5])
    wrist = p4 + s * d4
    return _line_distance(points[1], axes[1], points[2], axes[2]) + float(np.linalg.norm(
        np.cross(wrist - points[2], axes[2])))


def link_names(robot: str | RobotInfo) -> set[str]:
    """The names of the links of a robot's URDF (a torch is a ``weld_tip`` link)."""
    return {lk.get("name") for lk in ET.parse(urdf_path(robot)).getroot().iterfind("link")}


def load(robot: str | RobotInfo, tool: str = "weld_tip") -> Robot:
    """Load a robot (a bundled name, a URDF path or a RobotInfo) with its L_arm: the URDF's
    ``<weldcpp l_arm>``, else :func:`arm_length` (else the C++ default, the distances
    between the origins of joints 2, 3 and 5 at the zero posture)."""
    r = info(robot)
    model = Robot.from_urdf(r.path, tool=tool)
    l_arm = r.l_arm if r.l_arm is not None else arm_length(model)
    if l_arm is not None:
        model.l_arm = l_arm
    return model


__all__ = ["ALL", "GROUPS", "MORPHOLOGIES", "PAPER", "RobotError", "RobotInfo", "arm_length", "bundled", "info",
           "link_names", "load", "names", "paper", "select", "urdf_path"]
