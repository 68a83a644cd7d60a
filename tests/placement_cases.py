"""Synthetic case files for the placement tests, written into a test's folder."""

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
