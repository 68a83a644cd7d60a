"""Synthetic case files for the placement tests (and the viewer's heat map), written into a
test's folder."""

from pathlib import Path

# An obstacle-free straight seam on the floor (the floor is the mount, nothing else in the
# scene), 0.1 m along +y at x = 0.3; the base 0.9 m behind it in -x, facing it. Criterion 4
# on its one seam: 1 where some posture welds all of it.
FLOOR_SEAM = """\
id: floorseam
title: Obstacle-free straight seam on the floor
scene:
  floor:
    kind: box
    size_m: [4.0, 4.0, 0.02]
    pose: {xyz_m: [0.0, 0.0, -0.01]}
bases:
  A: {xyz_m: [BASE_X, 0.05, 0.0], rpy_deg: [0, 0, 0], mounted_on: floor}
seams:
  "1":
    segments:
      - {kind: line, start_m: [0.3, -0.05, 0], end_m: [0.3, 0.05, 0], n1: [0, 0, 1], n2: [-1, 0, 0]}
welding:
  drag_deg: {default: 0, min: -10, max: 15}
criterion:
  number: 4
  name: feasible_quarters
"""


def floor_seam(folder: Path, base_x: float = -0.6) -> str:
    path = Path(folder) / "floorseam.yaml"
    path.write_text(FLOOR_SEAM.replace("BASE_X", repr(base_x)))
    return str(path)


# Case 4 in small (spec/cases.md): a tube of radius 0.15 m along y (axis x = z = 0, from
# y = -0.8 to 0) meeting a plate in y = 0, the base on top of the tube (a tube mount), and
# a 20 deg stretch of seam 1.2 from the left of the tube upwards: a study with --placement
# of it takes seconds, where case 4's four quarters take a minute.
TUBE_RADIUS_M = 0.15
TUBE_SEAM = """\
id: tubeseam
title: A short fillet where a tube meets a plate
scene:
  plate:
    kind: box
    size_m: [1.2, 0.02, 1.4]
    pose: {xyz_m: [0.0, 0.01, 0.1]}
  tube:
    kind: cylinder
    radius_m: 0.15
    length_m: 0.8
    pose: {xyz_m: [0.0, -0.4, 0.0], rpy_deg: [90, 0, 0]}
bases:
  A: {xyz_m: [0.0, -0.5, 0.15], rpy_deg: [0, 0, 90], mounted_on: tube}
seams:
  "1":
    surfaces: [tube, plate]
    segments:
      - {kind: arc, center_m: [0, 0, 0], axis: [0, 1, 0], start_m: [-0.15, 0, 0], sweep_deg: 20, n1: [-1, 0, 0], n2: [0, -1, 0]}
criterion:
  number: 4
  name: feasible_quarters
"""


def tube_seam(folder: Path) -> str:
    path = Path(folder) / "tubeseam.yaml"
    path.write_text(TUBE_SEAM)
    return str(path)


def user_urdf(folder: Path, name: str = "my_arm") -> str:
    """ur_like.urdf renamed, without its <weldcpp> element: a robot a user brings, by path."""
    import xml.etree.ElementTree as ET

    from weldcpp import robots

    root = ET.parse(robots.urdf_path("ur_like")).getroot()
    root.set("name", name)
    root.remove(root.find("weldcpp"))
    Path(folder).mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(Path(folder) / f"{name}.urdf")
    return str(Path(folder) / f"{name}.urdf")
