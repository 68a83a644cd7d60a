"""The robot model's uncertain parameters (docs/sensitivity.md, spec/uncertainty.md
"Uncertain parameters"): what we had to reconstruct about a robot, applied to its URDF
before urdfdom reads it, so that the collision model, the masses and everything built on
them (IK, screens, torques) see the varied robot.

- ``link_radius_scale``: every cylinder and sphere radius of the arm's links (every link
  but the tool's: torch, nozzle, camera) times this;
- ``torch_radius_scale``: the torch's and the nozzle's radii times this;
- ``camera_offset_m``: the camera moved along the torch's axis (the torch link's z, the
  tube's axis in every bundled URDF);
- ``payload_mass_scale``: the torch's and the hose's masses (and inertias) times this. The
  paper's arms give the torch inside body 6's mass (its table has no split), so there the
  whole of body 6 is scaled: the first link from the torch up the chain that has a mass.

Each group of robots declares its ranges in ``urdf/uncertainty.yaml`` (package data, the
same names in every group). :func:`variant` writes the varied URDF into a cache folder
(named by a digest of the source URDF and the values) and returns its registry entry: the
robot keeps its name, title, morphology and L_arm, and the engine loads it by its path.

>>> info = weldcpp.robot_uncertainty.variant("puma_like", {"link_radius_scale": 0.9})
>>> weldcpp.robots.load(info).collision_geometry["link2"][0]["size"]
"""

from __future__ import annotations

import hashlib
import json
import math
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path

import yaml

from . import robots
from .atomic import write_text
from .cache import cache_root
from .file_names import safe_name
from .parameter import Parameter
from .urdf_sources import absolute_meshes

_DATA = Path(robots.__file__).resolve().parent / "urdf" / "uncertainty.yaml"
NAMES = ("link_radius_scale", "torch_radius_scale", "camera_offset_m", "payload_mass_scale")
TORCH_LINKS = ("torch", "nozzle")  # torch_radius_scale
TOOL_LINKS = (*TORCH_LINKS, "camera")  # not arm links: link_radius_scale leaves them
PAYLOAD_LINKS = ("torch", "hose_package")


class UncertaintyError(ValueError):
    """An unknown robot parameter or a value outside its range; one line."""


@cache
def _declared() -> dict[str, dict[str, Parameter]]:
    data = yaml.safe_load(_DATA.read_text())
    out = {}
    for group, block in data.items():
        params = {n: Parameter(n, float(p["nominal"]), float(p["range"][0]), float(p["range"][1]), p["reason"])
                  for n, p in block.items()}
        if tuple(params) != NAMES:
            raise UncertaintyError(f"{_DATA}: group {group}: expected the parameters {', '.join(NAMES)}")
        out[group] = params
    return out


def parameters(robot) -> dict[str, Parameter]:
    """The uncertain parameters of a robot (a name, a URDF path or a RobotInfo), by name."""
    group = robots.info(robot).group
    declared = _declared()
    return dict(declared[group if group in declared else "real"])


def _checked(robot, values: dict) -> dict[str, float]:
    params = parameters(robot)
    out = {}
    for name, value in values.items():
        if name not in params:
            raise UncertaintyError(f"unknown robot parameter {name!r}; robot parameters: {', '.join(params)}")
        p, value = params[name], float(value)
        if not (math.isfinite(value) and p.low <= value <= p.high):
            raise UncertaintyError(f"robot parameter {name} = {value!r} is outside its range [{p.low}, {p.high}]")
        out[name] = value
    return out


def _scale_radii(link: ET.Element, factor: float) -> None:
    for shape in link.iterfind("collision/geometry/*"):
        if shape.tag in ("cylinder", "sphere"):
            shape.set("radius", repr(float(shape.get("radius")) * factor))


def _scale_inertial(link: ET.Element, factor: float) -> None:
    mass = link.find("inertial/mass")
    mass.set("value", repr(float(mass.get("value")) * factor))
    inertia = link.find("inertial/inertia")
    if inertia is not None:  # a solid body of the same shape, heavier: the tensor scales alike
        for key, value in inertia.attrib.items():
            inertia.set(key, repr(float(value) * factor))


def _payload_links(root: ET.Element) -> list[ET.Element]:
    """The links carrying the torch's and the hose's masses (module docstring)."""
    links = {lk.get("name"): lk for lk in root.iterfind("link")}
    parent = {j.find("child").get("link"): j.find("parent").get("link") for j in root.iterfind("joint")}
    out = []
    for name in PAYLOAD_LINKS:
        while name in links and links[name].find("inertial/mass") is None:
            name = parent.get(name)
        if name in links and links[name] not in out:
            out.append(links[name])
    return out


def varied_urdf(text: str, values: dict[str, float]) -> str:
    """The URDF ``text`` with the robot parameters ``values`` applied (module docstring)."""
    root = ET.fromstring(text)
    scale = values.get("link_radius_scale", 1.0)
    torch = values.get("torch_radius_scale", 1.0)
    for link in root.iterfind("link"):
        name = link.get("name")
        if name in TORCH_LINKS:
            _scale_radii(link, torch)
        elif name not in TOOL_LINKS:
            _scale_radii(link, scale)
    offset = values.get("camera_offset_m", 0.0)
    if offset:
        joint = next((j for j in root.iterfind("joint") if j.find("child").get("link") == "camera"), None)
        if joint is None or joint.find("parent").get("link") != "torch":
            raise UncertaintyError("camera_offset_m: the URDF has no camera link mounted on the torch link")
        origin = joint.find("origin")
        xyz = [float(x) for x in origin.get("xyz", "0 0 0").split()]
        xyz[2] += offset  # along the torch link's z: the tube's axis
        origin.set("xyz", " ".join(map(repr, xyz)))
    mass = values.get("payload_mass_scale", 1.0)
    if mass != 1.0:
        for link in _payload_links(root):
            _scale_inertial(link, mass)
    return ET.tostring(root, encoding="unicode")


def cache_dir() -> Path:
    """Where varied URDFs are written (weldcpp.cache)."""
    return cache_root() / "robot_variants"


def variant(robot, values: dict) -> robots.RobotInfo:
    """The registry entry of ``robot`` with the parameters ``values`` (name -> value; the
    others nominal). Nominal values return the robot itself, so that a sensitivity run's
    nominal point is the study's robot."""
    info = robots.info(robot)
    nominal = {n: p.nominal for n, p in parameters(info).items()}
    values = {n: v for n, v in _checked(info, values).items() if v != nominal[n]}
    if not values:
        return info
    text = info.path.read_text()
    digest = hashlib.sha256(json.dumps([text, sorted(values.items())]).encode()).hexdigest()[:20]
    # issue 30: the robot's name (<robot name=...>, anything) is not a path
    path = cache_dir() / digest / f"{safe_name(info.name)}.urdf"
    if not path.is_file():  # written once, atomically: workers of one sweep may race here
        # The copy lives in the cache: a mesh named relative to the user's URDF is named by
        # its absolute path there (a maker's URDF has its meshes beside it).
        root = ET.fromstring(varied_urdf(text, values))
        absolute_meshes(root, info.path.parent, [], str(info.path))
        write_text(path, ET.tostring(root, encoding="unicode"), cache_dir())
    return robots.info(str(path))


__all__ = ["NAMES", "Parameter", "UncertaintyError", "cache_dir", "parameters", "variant", "varied_urdf"]
