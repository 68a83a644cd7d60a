"""The robot registry: the bundled robots and any URDF file a user brings.

Each bundled URDF carries one ``<weldcpp .../>`` element under ``<robot>`` (urdfdom, KDL and
Pinocchio ignore it) that says what the registry needs and the URDF cannot: the robot's
title, its morphology (one of the paper's three, docs/robots.md), the normalisation length
``L_arm`` of the criteria, its group (``paper`` or ``real``) and its source. A user's URDF
without the element is registered as it is: morphology unknown, ``L_arm`` the upper arm plus
the forearm between the joint origins at the zero posture (the C++ default), group ``user``.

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
    l_arm: float | None  # None: the C++ default (upper arm + forearm at the zero posture)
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
    morphology = meta.get("morphology", "")
    if morphology not in MORPHOLOGIES:
        raise RobotError(f"{where} morphology: expected one of {', '.join(MORPHOLOGIES)}, got {morphology!r}")
    group = meta.get("group", group_if_missing)
    if group not in GROUPS:
        raise RobotError(f"{where} group: expected one of {', '.join(GROUPS)}, got {group!r}")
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


def info(robot: str | RobotInfo) -> RobotInfo:
    """A bundled robot by name, or a URDF file by path (RobotError otherwise)."""
    if isinstance(robot, RobotInfo):
        return robot
    robot = str(robot)
    if robot in _bundled():
        return _bundled()[robot]
    path = Path(robot).expanduser()
    if path.suffix == ".urdf" or path.is_file():
        if not path.is_file():
            raise RobotError(f"robot file {robot!r} does not exist")
        return _user(str(path.resolve()))
    raise RobotError(f"unknown robot {robot!r}; {_choices()}")


@cache
def _user(path: str) -> RobotInfo:
    return _read(Path(path), "user")


def select(items) -> list[RobotInfo]:
    """``--robots``: names, URDF paths, ``all`` (every bundled robot) and ``paper`` (the
    paper's three morphologies), in the order given, without repeats. Two robots of one
    selection may not share a name (results are keyed by it)."""
    out: dict[str, RobotInfo] = {}
    for item in items:
        group = names() if item == ALL else paper() if item == PAPER else [item]
        for r in map(info, group):
            if r.name in out and out[r.name].path != r.path:
                raise RobotError(f"two robots named {r.name!r}: {out[r.name].path} and {r.path}; "
                                 "rename one (<robot name=...>)")
            out.setdefault(r.name, r)
    return list(out.values())


def urdf_path(robot: str | RobotInfo) -> Path:
    """Path of a robot's URDF file."""
    return info(robot).path


def load(robot: str | RobotInfo, tool: str = "weld_tip") -> Robot:
    """Load a robot (a bundled name, a URDF path or a RobotInfo) with its L_arm."""
    r = info(robot)
    model = Robot.from_urdf(r.path, tool=tool)
    if r.l_arm is not None:
        model.l_arm = r.l_arm
    return model


__all__ = ["ALL", "GROUPS", "MORPHOLOGIES", "PAPER", "RobotError", "RobotInfo", "bundled", "info", "load", "names",
           "paper", "select", "urdf_path"]
