"""A case file written from a STEP assembly and its seams (``weldcpp seams --out``,
docs/cad.md): every part a mesh scene object (its STL in ``meshes/`` beside the case file),
the chosen seams with their segments and normals, and one base to start from.

What the file has to assume, each said in a comment of the file written:
- a floor under the workpiece (at least 3 m x 3 m and 1 m past it, 0.02 m thick, its top at
  the assembly's lowest point), unless ``mount`` names a part of the assembly to stand the
  base on;
- one base, ``A``, on that mount, 0.45 m out from the seams' bounding box on the side their
  corners face (kept 0.12 m inside the mount's top), turned towards them: a start for
  ``weldcpp place --optimise``, which finds the best placement on the mount (a case file
  needs a base; the CAD has none);
- the welding defaults of docs/welding.md, and criterion 5 (feasible postures per seam):
  the criterion that needs no seam to be of a kind.
"""

from __future__ import annotations

import math
from datetime import date
from pathlib import Path

import numpy as np
import yaml

from ..atomic import write_text
from ..file_names import safe_name
from ..seams import Arc, Line
from .occ import extent
from .seam_finder import SeamCandidate
from .step_file import CadError, Part
from .tessellation import DEFLECTION_M, write_stl

FLOOR_SIZE_M, FLOOR_THICKNESS_M = 3.0, 0.02
BASE_CLEARANCE_M = 0.45  # from the seams' box to the proposed base: about half a cobot's reach
BASE_MARGIN_M = 0.12  # the proposed base's centre from its mount's edges: a cobot's base radius and some
FLOOR_MARGIN_M = 1.0  # the added floor reaches this far past the workpiece (and is at least 3 m square)


def _numbers(v) -> list[float]:
    # 12 significant digits: well under the 1e-6 m the seams are checked to, and no float noise.
    return [float(f"{float(x):.12g}") + 0.0 for x in v]


def _point(p) -> list[float]:
    """A point rounded to 1e-7 m, OCCT's Precision::Confusion (two points closer are one):
    the float noise of a mesh's single precision (0.15000000596 for 0.15) stays out of the
    case file."""
    return [round(float(x), 7) + 0.0 for x in p]


def _segment(s) -> dict:
    """The segment as the case file writes it, points rounded (``_point``) and the normals
    made perpendicular again to the travel between the rounded points."""
    if isinstance(s, Line):
        start, end = _point(s.start), _point(s.end)
        t = np.subtract(end, start)
        t = t / np.linalg.norm(t)
        return {"kind": "line", "start_m": start, "end_m": end,
                "n1": _numbers(_perpendicular(s.n1, t)), "n2": _numbers(_perpendicular(s.n2, t))}
    assert isinstance(s, Arc)
    center, start = _point(s.center), _point(s.start)  # 1.7e-7 m at most off the arc's plane: within its 1e-6
    t = np.sign(s.sweep) * np.cross(s.axis, np.subtract(start, center))
    t = t / np.linalg.norm(t)
    return {"kind": "arc", "center_m": center, "axis": _numbers(s.axis), "start_m": start,
            "sweep_deg": _numbers([math.degrees(s.sweep)])[0], "n1": _numbers(_perpendicular(s.n1, t)),
            "n2": _numbers(_perpendicular(s.n2, t))}


def _perpendicular(n, t: np.ndarray) -> np.ndarray:
    n = np.asarray(n, dtype=float)
    n = n - (n @ t) * t
    return n / np.linalg.norm(n)


def _proposed_base(seams: list[SeamCandidate], mount_lo: np.ndarray, mount_hi: np.ndarray,
                   z: float) -> tuple[list[float], float]:
    """(xyz, yaw deg) of base A: out from the seams' box along their corners' mean side, kept
    BASE_MARGIN_M inside the mount's top (x, y extent), its x axis towards the seams."""
    pts = np.array([seg.evaluate([0.0, seg.length])[0] for c in seams for seg in c.seam.segments]).reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    side = np.mean([c.side for c in seams], axis=0)[:2]
    side = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-6 else np.array([-1.0, 0.0])
    centre = (lo[:2] + hi[:2]) / 2
    reach_out = np.linalg.norm((hi[:2] - lo[:2]) / 2) + BASE_CLEARANCE_M
    inner_lo, inner_hi = mount_lo[:2] + BASE_MARGIN_M, mount_hi[:2] - BASE_MARGIN_M
    xy = np.clip(centre + reach_out * side, inner_lo, np.maximum(inner_lo, inner_hi))
    towards = centre - xy
    yaw = math.degrees(math.atan2(towards[1], towards[0])) if np.linalg.norm(towards) > 1e-6 else 0.0
    return _numbers([xy[0], xy[1], z]), _numbers([yaw])[0]


def write_case(path: str | Path, step_file: Path, parts: list[Part], seams: list[SeamCandidate],
               mount: str | None = None, deflection_m: float = DEFLECTION_M) -> Path:
    """Write the case file ``path`` and its meshes (module docstring); returns the path."""
    path = Path(path)
    if not seams:
        raise CadError(f"{step_file}: no seam to write a case file of")
    names = [p.name for p in parts]
    if mount is not None and mount not in names:
        raise CadError(f"--mount: no part {mount!r} in {step_file} (its parts: {', '.join(names)})")
    meshes = path.parent / "meshes"
    scene: dict = {}
    for part in parts:
        mesh = meshes / f"{safe_name(path.stem)}_{safe_name(part.name)}.stl"
        write_stl(part.solid, mesh, deflection_m)
        scene[part.name] = {"kind": "mesh", "path": f"meshes/{mesh.name}", "pose": {"xyz_m": [0.0, 0.0, 0.0]}}
    extents = [extent(p.solid) for p in parts]
    lo = np.min([e[0] for e in extents], axis=0)
    hi = np.max([e[1] for e in extents], axis=0)
    added_floor = mount is None
    if added_floor:
        floor = "floor" if "floor" not in scene else "added_floor"
        size = np.maximum(FLOOR_SIZE_M, hi[:2] - lo[:2] + 2 * FLOOR_MARGIN_M)
        middle = (lo[:2] + hi[:2]) / 2
        scene[floor] = {"kind": "box", "size_m": _numbers([size[0], size[1], FLOOR_THICKNESS_M]),
                        "pose": {"xyz_m": _numbers([middle[0], middle[1], lo[2] - FLOOR_THICKNESS_M / 2])}}
        mount, z = floor, float(lo[2])
        mount_lo, mount_hi = np.append(middle - size / 2, z), np.append(middle + size / 2, z)
    else:
        mount_lo, mount_hi = extents[names.index(mount)]
        z = float(mount_hi[2])
    xyz, yaw = _proposed_base(seams, mount_lo, mount_hi, z)
    data = {
        "id": safe_name(path.stem),
        "title": f"{step_file.name}: {len(seams)} seam(s) found on the CAD",
        "scene": scene,
        "bases": {"A": {"xyz_m": xyz, "rpy_deg": [0.0, 0.0, yaw], "mounted_on": mount}},
        "seams": {c.id: {"surfaces": [c.base_part, c.edge_part], "segments": [_segment(s) for s in c.seam.segments]}
                  for c in seams},
        "criterion": {"number": 5, "name": "postures_per_seam",
                      "description": "Feasible postures per seam, per base; whether one base does them all."},
    }
    notes = [f"# Written by `weldcpp seams {step_file.name}` on {date.today().isoformat()} (docs/cad.md).",
             f"# The parts are meshes of the STEP's solids, within {deflection_m * 1e3:g} mm of their surfaces.",
             "# Surface 1 of each seam is the part whose face it lies on, surface 2 the part whose edge it is;",
             "# each seam travels along n2 x n1. The seams found:"]
    notes += [f"#   {c.id}: {c.base_part} / {c.edge_part}, {c.kind}, {c.length:.4f} m, inside angle "
              f"{c.angle_text} deg{'' if c.accessible else ', NOT accessible (its corner is closed)'}"
              for c in seams]
    if added_floor:
        notes.append("# Assumed: a floor under the workpiece (at least 3 m x 3 m, 1 m past it), its top at the "
                     "workpiece's lowest point.")
    notes.append("# Assumed: base A is a first guess, 0.45 m out from the seams on the side they face; "
                 "`weldcpp place --optimise` finds the best placement on its mount.")
    notes.append("# Assumed: the welding defaults (docs/welding.md) and criterion 5 (postures per seam).")
    text = "\n".join(notes) + "\n" + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=120)
    return write_text(path, text)
