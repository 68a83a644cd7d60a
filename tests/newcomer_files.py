"""A newcomer's files (issue 28): a maker's URDF with its meshes and no torch, and a tool
file, in a folder of their own. The URDF is the bundled UR10e made to look like the one
UR publishes: another name, no <weldcpp> element, no torch links, the base's collision an
STL mesh beside it (a relative path)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import trimesh

ROOT = Path(__file__).resolve().parents[1]
TORCH_LINKS = {"torch", "nozzle", "contact_tip", "weld_tip", "camera", "hose_package"}
BASE_RADIUS_M = 0.095  # the STL's cylinder: the footprint `place` must read from the mesh
TOOL_YAML = """\
tip: {xyz_m: [0.0, 0, 0.25], rpy_deg: [0, 0, 0]}
mass_kg: 1.5
com_m: [0.0, 0, 0.10]
torch:
  - {kind: cylinder, radius_m: 0.02, length_m: 0.20, pose: {xyz_m: [0, 0, 0.10]}}
nozzle:
  - {kind: cylinder, radius_m: 0.01, length_m: 0.03, pose: {xyz_m: [0, 0, 0.235]}}
"""


def write_cell(cell: Path) -> Path:
    """cell/my_arm.urdf, cell/meshes/base.stl and cell/my_torch.yaml; returns cell."""
    (cell / "meshes").mkdir(parents=True, exist_ok=True)
    tree = ET.parse(ROOT / "urdf" / "ur10e.urdf")
    root = tree.getroot()
    root.set("name", "my_arm")
    for el in list(root):
        if el.tag == "weldcpp" or (el.tag == "link" and el.get("name") in TORCH_LINKS) or (
                el.tag == "joint" and el.find("child").get("link") in TORCH_LINKS):
            root.remove(el)
    base = next(el for el in root if el.tag == "link" and el.get("name") == "base_link")
    for c in base.findall("collision"):
        base.remove(c)
    ET.SubElement(ET.SubElement(ET.SubElement(base, "collision"), "geometry"), "mesh", filename="meshes/base.stl")
    cylinder = trimesh.creation.cylinder(radius=BASE_RADIUS_M, height=0.038, sections=64,
                                         transform=trimesh.transformations.translation_matrix([0, 0, 0.019]))
    cylinder.export(cell / "meshes" / "base.stl")
    tree.write(cell / "my_arm.urdf")
    (cell / "my_torch.yaml").write_text(TOOL_YAML)
    return cell
