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

# spec/cases.md, case 5: HEA 300 (EN 10365: h 0.290, b 0.300, web 0.0085, flanges 0.014,
# root radius 0.027 between web and flanges), 2 m long.
HEA_H, HEA_B, HEA_TW, HEA_TF, HEA_R, HEA_LENGTH = 0.290, 0.300, 0.0085, 0.014, 0.027, 2.0
# Each quarter-circle root fillet is 10 chords of 9 deg: the chords stay within
# r (1 - cos(pi/40)) = 0.083 mm of the circle (the ~0.1 mm asked of the facets).
HEA_FILLET_SEGMENTS = 10

# spec/cases.md, case 5: the stiffener plate x in [0.00425, 0.150] (web face to flange
# tips), y in [-0.005, 0.005], z in [0.014, 0.276] (between the flanges), its two inner
# corners at the web sniped by 45 deg cuts of 0.035 m legs. The snipe line x + z = 0.05325
# clears the root fillet (centre (0.03125, 0.041), r 0.027): 13.6 mm from the arc along the
# corner's bisector, 5.7 mm at the fillet's tangent points (its closest material), and the
# plate's welded edges start 8 mm beyond the fillet's ends (z 0.049 vs 0.041, x 0.03925 vs
# 0.03125).
STIFF_X, STIFF_Y, STIFF_Z, STIFF_SNIPE = (HEA_TW / 2, 0.150), (-0.005, 0.005), (HEA_TF, HEA_H - HEA_TF), 0.035


def tube() -> trimesh.Trimesh:
    """Hollow tube, axis along local z, centred (like the scene's cylinders)."""
    return trimesh.creation.annulus(r_min=TUBE_OUTER_RADIUS - TUBE_WALL, r_max=TUBE_OUTER_RADIUS,
                                    height=TUBE_LENGTH, sections=TUBE_SECTIONS)


def _profile_along_y(profile: Polygon, y0: float, y1: float) -> trimesh.Trimesh:
    """Extrude a profile drawn in the (x, z) plane (as polygon x, y) over y in [y0, y1]."""
    mesh = trimesh.creation.extrude_polygon(profile, y1 - y0)
    # Extruded along +z from the profile in the xy plane: turn the profile into the xz
    # plane (profile y -> z, extrusion z -> -y, a proper rotation), then shift so that the
    # extrusion spans [y0, y1].
    turn = np.array([[1, 0, 0, 0], [0, 0, -1, y1], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)
    mesh.apply_transform(turn)
    return mesh


def _quarter(cx: float, cz: float, a0: float, a1: float) -> list:
    """The root fillet's arc about (cx, cz), from angle a0 to a1, both ends included."""
    a = np.linspace(a0, a1, HEA_FILLET_SEGMENTS + 1)
    return list(zip(cx + HEA_R * np.cos(a), cz + HEA_R * np.sin(a)))


def hea300() -> trimesh.Trimesh:
    """HEA 300 along local y, centred on y; web in the plane x = 0; bottom face z = 0;
    the four root fillets between web and flanges (concave quarter circles)."""
    b, h, tw, tf, r, pi = HEA_B / 2, HEA_H, HEA_TW / 2, HEA_TF, HEA_R, np.pi
    # Counter-clockwise in (x, z); each inner corner of the web and a flange is replaced by
    # the quarter circle tangent to both faces, centre (+-(tw + r), tf + r or h - tf - r).
    pts = [(-b, 0), (b, 0), (b, tf)]
    pts += _quarter(tw + r, tf + r, -pi / 2, -pi)             # bottom right: flange -> web
    pts += _quarter(tw + r, h - tf - r, pi, pi / 2)           # top right: web -> flange
    pts += [(b, h - tf), (b, h), (-b, h), (-b, h - tf)]
    pts += _quarter(-tw - r, h - tf - r, pi / 2, 0)           # top left: flange -> web
    pts += _quarter(-tw - r, tf + r, 0, -pi / 2)              # bottom left: web -> flange
    pts += [(-b, tf)]
    profile = Polygon(pts)
    assert profile.is_valid
    return _profile_along_y(profile, -HEA_LENGTH / 2, HEA_LENGTH / 2)


def stiffener() -> trimesh.Trimesh:
    """The case 5 stiffener in world coordinates: a plate in the plane y = 0 with its two
    inner corners (at the web) sniped."""
    (x0, x1), (z0, z1), c = STIFF_X, STIFF_Z, STIFF_SNIPE
    profile = Polygon([(x0, z0 + c), (x0 + c, z0), (x1, z0), (x1, z1), (x0 + c, z1), (x0, z1 - c)])
    assert profile.is_valid
    return _profile_along_y(profile, *STIFF_Y)


MESHES = {"case4_tube.stl": tube, "case5_hea300.stl": hea300, "case5_stiffener.stl": stiffener}


def main() -> None:
    OUT.mkdir(exist_ok=True)
    for name, make in MESHES.items():
        mesh = make()
        assert mesh.is_watertight, name
        mesh.export(OUT / name, file_type="stl")
        print(f"{OUT / name}: {len(mesh.faces)} triangles, bounds {mesh.bounds.round(5).tolist()}")


if __name__ == "__main__":
    main()
