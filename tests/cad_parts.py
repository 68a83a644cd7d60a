"""Test workpieces built with OpenCASCADE's own API (issue 29), whose seams are known by
construction: a T-joint of two plates and a pipe standing on a plate. Each is written to a
STEP file by the test, so that the seams are found on what the reader gives back."""

from __future__ import annotations

from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
from weldcpp.cad import Part

# The T-joint: a base plate 0.40 x 0.30 x 0.012 m, its top at z = 0.012; on it an upright
# plate 0.25 m long (x 0.05 .. 0.30), 0.010 m thick (y 0.10 .. 0.11), 0.20 m high.
BASE = {"x": (0.0, 0.40), "y": (0.0, 0.30), "z": (0.0, 0.012)}
UPRIGHT = {"x": (0.05, 0.30), "y": (0.10, 0.11), "z": (0.012, 0.212)}

# The pipe: outer radius 0.06, wall 0.008, 0.15 m tall, its axis at (0.2, 0.15), standing
# on a 0.40 x 0.30 x 0.010 m plate (top z = 0.010).
PIPE_AXIS_XY, PIPE_R, PIPE_WALL, PIPE_H, PLATE_TOP = (0.2, 0.15), 0.06, 0.008, 0.15, 0.010


def box(x, y, z):
    return BRepPrimAPI_MakeBox(gp_Pnt(x[0], y[0], z[0]), x[1] - x[0], y[1] - y[0], z[1] - z[0]).Shape()


def t_joint() -> list[Part]:
    """The T-joint, in metres."""
    return [Part("base_plate", box(**BASE)), Part("upright", box(**UPRIGHT))]


def cylinder(radius: float, height: float, z0: float):
    x, y = PIPE_AXIS_XY
    return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp_Dir(0, 0, 1)), radius, height).Shape()


def pipe_on_plate(hollow: bool = True) -> list[Part]:
    pipe = cylinder(PIPE_R, PIPE_H, PLATE_TOP)
    if hollow:
        pipe = BRepAlgoAPI_Cut(pipe, cylinder(PIPE_R - PIPE_WALL, PIPE_H + 0.02, PLATE_TOP - 0.01)).Shape()
    return [Part("plate", box((0.0, 0.40), (0.0, 0.30), (0.0, PLATE_TOP))), Part("pipe", pipe)]


def slanted_pipe_on_plate(tilt_deg: float = 30.0) -> list[Part]:
    """A solid bar of radius PIPE_R, its axis tilted ``tilt_deg`` from the vertical (towards
    +x) through (PIPE_AXIS_XY, PLATE_TOP), cut by the plate's top: it meets the plate along
    an ellipse of semi-axes PIPE_R / cos(tilt) (along x) and PIPE_R (along y)."""
    import math

    x, y = PIPE_AXIS_XY
    t = math.radians(tilt_deg)
    axis = gp_Dir(math.sin(t), 0, math.cos(t))
    start = gp_Pnt(x - 0.05 * math.sin(t), y, PLATE_TOP - 0.05 * math.cos(t))  # from below the plate's top
    bar = BRepPrimAPI_MakeCylinder(gp_Ax2(start, axis), PIPE_R, 0.3).Shape()
    below = box((-1.0, 1.0), (-1.0, 1.0), (-1.0, PLATE_TOP))
    return [Part("plate", box((0.0, 0.40), (0.0, 0.30), (0.0, PLATE_TOP))),
            Part("bar", BRepAlgoAPI_Cut(bar, below).Shape())]


GUSSET_X, GUSSET_T, GUSSET_LEG = (0.15, 0.158), 0.008, 0.05  # across the upright's +y foot


def t_joint_with_gusset() -> list[Part]:
    """The T-joint with a triangular gusset on the upright's +y side, x 0.150 .. 0.158, its
    legs 0.05 m along the plate (+y) and up the upright: it fills the +y corner there."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakePolygon
    from OCP.BRepPrimAPI import BRepPrimAPI_MakePrism
    from OCP.gp import gp_Vec

    y, z = UPRIGHT["y"][1], BASE["z"][1]
    x0 = GUSSET_X[0]
    tri = BRepBuilderAPI_MakePolygon(gp_Pnt(x0, y, z), gp_Pnt(x0, y + GUSSET_LEG, z), gp_Pnt(x0, y, z + GUSSET_LEG),
                                     True)
    gusset = BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(tri.Wire()).Face(), gp_Vec(GUSSET_T, 0, 0)).Shape()
    return [*t_joint(), Part("gusset", gusset)]
