"""A robot with another tool (TCP), and with an L_arm given: a modified copy of its URDF
written into the cache (weldcpp.cache), as weldcpp.robot_uncertainty does for its
parameters; the registry entry returned names the robot as before, and the engine loads the
copy by its path. The engine looks up these links (docs/robots.md): ``flange``, ``torch``,
``nozzle`` (the shapes that may touch the workpiece), ``contact_tip`` (its z is the wire),
``weld_tip`` (the wire's end, the stick-out further; the engine takes the case's stick-out)
and ``camera``. A tool is one of:

- a pose ``x,y,z,roll,pitch,yaw`` (m, deg): the contact tip in the flange frame. Only the
  TCP moves: the URDF's torch links, if it has them, keep their shapes and mass;
- a link name of the URDF: the contact tip is that link's frame;
- a tool file (weldcpp.tool_file): the torch, nozzle, contact tip, weld tip (and camera,
  when the file has one) under ``flange`` are replaced by the file's.

A URDF without a ``flange`` link gets one on the last link of the arm's chain, at that
link's frame (a :class:`ToolWarning` says so).

>>> info = weldcpp.tools.with_tool("ur10e", "0,0,0.25,0,30,0")
>>> weldcpp.robots.load(info, tool="contact_tip").fk(q)
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from . import robots, urdf_sources
from .tool_file import ToolSpec, read_tool_file

STICK_OUT_M = 0.015  # the URDF's weld_tip: the case default; the engine uses the case's own
TORCH_LINKS = ("torch", "nozzle", "contact_tip", "weld_tip")
TIP_LINKS = ("contact_tip", "weld_tip")
MOVABLE = ("revolute", "continuous", "prismatic")
TOOL_SUFFIXES = (".yaml", ".yml")


class ToolError(ValueError):
    """A TCP that is neither a pose, a link of the URDF nor a tool file; one line."""


class ToolWarning(UserWarning):
    """Something the tool's fitting assumed (a URDF without a flange link)."""


@dataclass(frozen=True)
class Tool:
    """A parsed ``--tool``: exactly one of ``pose`` (xyz m, rpy rad), ``link``, ``spec``."""

    text: str
    pose: tuple | None = None
    link: str | None = None
    spec: ToolSpec | None = None
    file: Path | None = None


def _pose(text: str) -> tuple | None:
    parts = text.split(",")
    if len(parts) == 1:
        return None
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 6 or not all(math.isfinite(v) for v in values):
        raise ToolError(f"tool {text!r}: expected a pose x,y,z,roll,pitch,yaw (m, deg), a link name or a tool file")
    return (tuple(values[:3]), tuple(math.radians(a) for a in values[3:]))


def parse(text: str, base_dir: Path | None = None) -> Tool:
    """A ``--tool`` value (module docstring); a file path relative to ``base_dir`` (a case
    file's folder) when given."""
    text = str(text).strip()
    if not text:
        raise ToolError("tool: expected a pose x,y,z,roll,pitch,yaw (m, deg), a link name or a tool file, got ''")
    pose = _pose(text)
    if pose is not None:
        return Tool(text, pose=pose)
    path = Path(text).expanduser()
    if base_dir is not None and not path.is_absolute():
        path = base_dir / path
    if path.is_file() or path.suffix in TOOL_SUFFIXES:
        if not path.is_file():
            raise ToolError(f"tool file {text!r} does not exist")
        return Tool(text, spec=read_tool_file(path), file=path.resolve())
    return Tool(text, link=text)


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _joint(root, name, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0)) -> None:
    j = ET.SubElement(root, "joint", name=name, type="fixed")
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=child)
    ET.SubElement(j, "origin", xyz=_fmt(xyz), rpy=_fmt(rpy))


def _shape(link: ET.Element, s) -> None:
    c = ET.SubElement(link, "collision")
    ET.SubElement(c, "origin", xyz=_fmt(s.pose.xyz_m), rpy=_fmt(s.pose.rpy))
    g = ET.SubElement(c, "geometry")
    if s.kind == "box":
        ET.SubElement(g, "box", size=_fmt(s.size_m))
    elif s.kind == "sphere":
        ET.SubElement(g, "sphere", radius=repr(float(s.radius_m)))
    else:
        ET.SubElement(g, "cylinder", radius=repr(float(s.radius_m)), length=repr(float(s.length_m)))


def _link(root, name, shapes=(), spec: ToolSpec | None = None) -> None:
    link = ET.SubElement(root, "link", name=name)
    if spec is not None and spec.mass_kg > 0:
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz=_fmt(spec.com_m), rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=repr(float(spec.mass_kg)))
        ixx, iyy, izz, ixy, ixz, iyz = map(float, spec.inertia_kg_m2)
        ET.SubElement(inertial, "inertia", ixx=repr(ixx), ixy=repr(ixy), ixz=repr(ixz), iyy=repr(iyy),
                      iyz=repr(iyz), izz=repr(izz))
    for s in shapes:
        _shape(link, s)


def _last_link(root: ET.Element, where: str) -> str:
    """The child of the arm's last movable joint (the one with the most movable joints above it)."""
    parent = {j.find("child").get("link"): j for j in root.iterfind("joint")}

    def depth(link: str) -> int:
        n, seen = 0, set()
        while link in parent and link not in seen:
            seen.add(link)
            n += parent[link].get("type") in MOVABLE
            link = parent[link].find("parent").get("link")
        return n

    movable = [j.find("child").get("link") for j in root.iterfind("joint") if j.get("type") in MOVABLE]
    if not movable:
        raise ToolError(f"{where}: no movable joint: not an arm")
    deepest = max(map(depth, movable))
    last = [c for c in movable if depth(c) == deepest]
    if len(last) > 1:
        raise ToolError(f"{where}: no 'flange' link, and the chain ends in {len(last)} links ({', '.join(last)}); "
                        "add a 'flange' link")
    return last[0]


def _remove(root: ET.Element, names, where: str, keep_parents=()) -> None:
    """The links ``names`` and the joints to them removed; a joint hung off a removed link
    (other than ``keep_parents``, which are written again) is an error."""
    names = set(names)
    for j in list(root.iterfind("joint")):
        child, parent = j.find("child").get("link"), j.find("parent").get("link")
        if child in names:
            root.remove(j)
        elif parent in names and parent not in keep_parents:
            raise ToolError(f"{where}: joint '{j.get('name')}' hangs link '{child}' on '{parent}', which the tool "
                            "replaces")
    for link in list(root.iterfind("link")):
        if link.get("name") in names:
            root.remove(link)


def fit(root: ET.Element, tool: Tool, where: str) -> None:
    """Put ``tool`` on the URDF ``root`` (module docstring), in place."""
    links = {lk.get("name") for lk in root.iterfind("link")}
    if "flange" not in links:
        last = _last_link(root, where)
        warnings.warn(f"{where}: no 'flange' link; the tool is fitted on {last!r}, the last link of the chain, "
                      "at its frame", ToolWarning, stacklevel=3)
        _link(root, "flange")
        _joint(root, "flange_mount", last, "flange")
    if tool.link is not None:
        if tool.link not in links or tool.link == "weld_tip":
            known = ", ".join(sorted(x for x in links if x != "weld_tip"))
            raise ToolError(f"tool {tool.text!r}: not a pose x,y,z,roll,pitch,yaw, a tool file or a link of {where} "
                            f"(links: {known})")
        if tool.link != "contact_tip":
            _remove(root, TIP_LINKS, where)
            _link(root, "contact_tip")
            _joint(root, "contact_tip_mount", tool.link, "contact_tip")
        else:
            _remove(root, ["weld_tip"], where)
    elif tool.pose is not None:
        _remove(root, TIP_LINKS, where)
        _link(root, "contact_tip")
        _joint(root, "contact_tip_mount", "flange", "contact_tip", *tool.pose)
    else:
        spec = tool.spec
        replaced = TORCH_LINKS + (("camera",) if spec.camera is not None else ())
        _remove(root, replaced, where, keep_parents=("torch",))
        _link(root, "torch", spec.torch, spec)
        _joint(root, "torch_mount", "flange", "torch")
        _link(root, "nozzle", spec.nozzle)
        _joint(root, "nozzle_mount", "torch", "nozzle")
        _link(root, "contact_tip")
        _joint(root, "contact_tip_mount", "torch", "contact_tip", spec.tip.xyz_m, spec.tip.rpy)
        if spec.camera is not None:
            _link(root, "camera", spec.camera)
            _joint(root, "camera_mount", "torch", "camera")
    _link(root, "weld_tip")
    _joint(root, "stick_out", "contact_tip", "weld_tip", (0.0, 0.0, STICK_OUT_M))


def _set_l_arm(root: ET.Element, l_arm: float) -> None:
    if not (math.isfinite(l_arm) and l_arm > 0):
        raise ToolError(f"l_arm: expected a positive length in metres, got {l_arm!r}")
    meta = root.find("weldcpp")
    if meta is None:
        meta = ET.Element("weldcpp")
        root.insert(0, meta)
    meta.set("l_arm", repr(float(l_arm)))


def with_tool(robot, tool: str | Tool | None = None, l_arm: float | None = None, package_path=None,
              base_dir: Path | None = None) -> robots.RobotInfo:
    """The registry entry of ``robot`` (a name, a URDF or xacro path, a RobotInfo) with
    ``tool`` (a pose, a link name or a tool file, module docstring; ``base_dir``: the folder
    a relative tool file is in) and ``l_arm`` (m; else the URDF's or robots.arm_length).
    Neither: the robot itself."""
    info = robots.info(robot, package_path)
    if tool is None and l_arm is None:
        return info
    tool = parse(tool, base_dir) if isinstance(tool, str) else tool
    try:
        root = urdf_sources.read_root(info.path, package_path)
    except urdf_sources.SourceError as e:
        raise ToolError(str(e)) from None
    if tool is not None:
        fit(root, tool, info.name)
    if l_arm is not None:
        _set_l_arm(root, float(l_arm))
    key = [str(info.path), tool.text if tool else None, str(tool.file) if tool and tool.file else None,
           tool.file.read_text() if tool and tool.file else None]
    return robots.info(str(urdf_sources.write_copy(root, "tools", info.name, key)))


__all__ = ["STICK_OUT_M", "Tool", "ToolError", "ToolWarning", "fit", "parse", "with_tool"]
