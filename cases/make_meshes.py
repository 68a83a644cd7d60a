"""Write the workpiece meshes of the bundled cases from the dimensions of spec/cases.md.

Run from anywhere: ``.venv/bin/python cases/make_meshes.py``; the binary STL files go to
cases/meshes/ and are committed (a few kB). Each mesh is in its own frame; the case file
places it. Metres, like every file of weldcpp (STL has no units).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from shapely.geometry import Polygon

OUT = Path(__file__).resolve().parent / "meshes"

# spec/cases.md, case 4: tube of outer diameter 0.30 m, wall 0.008 m, 0.8 m long.
TUBE_OUTER_RADIUS, TUBE_WALL, TUBE_LENGTH = 0.15, 0.008, 0.8
# 128 facets keep the facets within r (1 - cos(pi/128)) = 0.05 mm of the circle the seam
# follows; a multiple of 4 puts vertices exactly at the top (where base A is clamped),
# bottom and sides.
TUBE_SECTIONS = 128

# spec/cases.md, case 5: HEA 300 (h 0.290, b 0.300, web 0.0085, flanges 0.014), 2 m long.
# Reconstruction: the 27 mm root radii between web and flanges are left out (the seams
# run along the stiffener, which is cut to clear them in practice).
HEA_H, HEA_B, HEA_TW, HEA_TF, HEA_LENGTH = 0.290, 0.300, 0.0085, 0.014, 2.0


def tube() -> trimesh.Trimesh:
    """Hollow tube, axis along local z, centred (like the scene's cylinders)."""
    return trimesh.creation.annulus(r_min=TUBE_OUTER_RADIUS - TUBE_WALL, r_max=TUBE_OUTER_RADIUS,
                                    height=TUBE_LENGTH, sections=TUBE_SECTIONS)


def hea300() -> trimesh.Trimesh:
    """HEA 300 along local y, centred on y; web in the plane x = 0; bottom face z = 0."""
    b, h, tw, tf = HEA_B / 2, HEA_H, HEA_TW / 2, HEA_TF
    profile = Polygon([(-b, 0), (b, 0), (b, tf), (tw, tf), (tw, h - tf), (b, h - tf), (b, h), (-b, h),
                       (-b, h - tf), (-tw, h - tf), (-tw, tf), (-b, tf)])
    mesh = trimesh.creation.extrude_polygon(profile, HEA_LENGTH)
    # Extruded along +z from the profile in the xy plane: turn the profile into the xz
    # plane (profile y -> z, extrusion z -> -y), then centre the length on y = 0.
    turn = np.array([[1, 0, 0, 0], [0, 0, -1, HEA_LENGTH / 2], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)
    mesh.apply_transform(turn)
    return mesh


MESHES = {"case4_tube.stl": tube, "case5_hea300.stl": hea300}


def main() -> None:
    OUT.mkdir(exist_ok=True)
    for name, make in MESHES.items():
        mesh = make()
        assert mesh.is_watertight, name
        mesh.export(OUT / name, file_type="stl")
        print(f"{OUT / name}: {len(mesh.faces)} triangles, bounds {mesh.bounds.round(5).tolist()}")


if __name__ == "__main__":
    main()
