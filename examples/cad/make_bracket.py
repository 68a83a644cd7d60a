"""A STEP assembly to try `weldcpp seams` on (docs/cad.md): a welding table with a bracket on
it, a 0.30 x 0.20 x 0.012 m base plate, a 0.25 m upright plate welded on it and two
triangular gussets between them, each part a product of its own. Written with OpenCASCADE's
own API, as a CAD program would write it, in millimetres.

    .venv/bin/python examples/cad/make_bracket.py bracket.step
    weldcpp seams bracket.step --mount table --out cell/bracket.yaml
    weldcpp place cell/bracket.yaml --robot ur10e --base A --optimise --out cell/place
"""

from __future__ import annotations

import sys

from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakePolygon
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakePrism
from OCP.gp import gp_Pnt, gp_Vec
from weldcpp.cad import Part, write_step

TABLE_TOP = 0.80  # a welding table's height
PLATE = (0.30, 0.20, 0.012)  # the base plate: x, y, thickness
UPRIGHT = (0.25, 0.010, 0.25)  # across x at the plate's middle: length, thickness, height
GUSSET_LEG, GUSSET_T = 0.08, 0.008  # the gussets' legs along the plate and up the upright


def box(x0, y0, z0, dx, dy, dz):
    return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), dx, dy, dz).Shape()


def gusset(x0: float, y_face: float, z0: float, towards: float):
    """A right triangle in the plane x = x0 .. x0 + GUSSET_T, its legs on the plate's top
    (along y, from the upright's face y_face in the direction ``towards``) and up the
    upright's face."""
    a, b, c = (gp_Pnt(x0, y_face, z0), gp_Pnt(x0, y_face + towards * GUSSET_LEG, z0),
               gp_Pnt(x0, y_face, z0 + GUSSET_LEG))
    face = BRepBuilderAPI_MakeFace(BRepBuilderAPI_MakePolygon(a, b, c, True).Wire()).Face()
    return BRepPrimAPI_MakePrism(face, gp_Vec(GUSSET_T, 0, 0)).Shape()


def bracket() -> list[Part]:
    px, py, pt = PLATE
    ux, ut, uh = UPRIGHT
    z0 = TABLE_TOP + pt  # the plate's top
    x_upright = (px - ux) / 2
    y_front, y_back = py / 2 - ut / 2, py / 2 + ut / 2
    mid = px / 2 - GUSSET_T / 2
    return [
        Part("table", box(-0.6, -0.4, TABLE_TOP - 0.05, 1.5, 1.0, 0.05)),
        Part("base_plate", box(0, 0, TABLE_TOP, px, py, pt)),
        Part("upright", box(x_upright, y_front, z0, ux, ut, uh)),
        Part("gusset_front", gusset(mid, y_front, z0, -1.0)),
        Part("gusset_back", gusset(mid, y_back, z0, +1.0)),
    ]


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "bracket.step"
    write_step(bracket(), out, unit="mm")
    print(f"wrote {out}")
