"""The few OpenCASCADE idioms the CAD import uses, over the OCP binding (cadquery-ocp-novtk,
design.md "Dependencies"): walking a shape's sub-shapes, bounding boxes, a face's outward
normal at a point, and whether a point lies on a face or in a solid.

All lengths are metres: the STEP reader converts the file's unit to the document's, which
weldcpp.cad.step_file sets to the metre.
"""

from __future__ import annotations

import numpy as np
from OCP.Bnd import Bnd_Box
from OCP.BRep import BRep_Tool
from OCP.BRepAdaptor import BRepAdaptor_Surface
from OCP.BRepBndLib import BRepBndLib
from OCP.BRepClass import BRepClass_FaceClassifier
from OCP.BRepLProp import BRepLProp_SLProps
from OCP.collections import IndexedDataMap_TopoDS_Shape_List_TopoDS_Shape_TopTools_ShapeMapHasher as ShapeAncestors
from OCP.collections import IndexedMap_TopoDS_Shape_TopTools_ShapeMapHasher as ShapeIndex
from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
from OCP.gp import gp_Pnt, gp_Pnt2d
from OCP.Message import Message, Message_Gravity
from OCP.TopAbs import (
    TopAbs_EDGE,
    TopAbs_FACE,
    TopAbs_IN,
    TopAbs_ON,
    TopAbs_REVERSED,
    TopAbs_SHELL,
    TopAbs_SOLID,
)
from OCP.TopExp import TopExp, TopExp_Explorer
from OCP.TopoDS import TopoDS

# How far a point may be from a face and still lie on it (metres): well above OCCT's
# Precision::Confusion (1e-7) and the tolerances a STEP file's shapes carry (1e-6 typical),
# well below any weld (a tenth of a millimetre is the tessellation's own tolerance).
ON_FACE_M = 1e-5


def _quiet_occt() -> None:
    """OCCT's STEP translators print their statistics to stdout; a CLI's stdout is its
    answer. Only failures are printed (to its default printer)."""
    printers = Message.DefaultMessenger_s().Printers()
    for i in range(1, printers.Length() + 1):
        printers.Value(i).SetTraceLevel(Message_Gravity.Message_Fail)


_quiet_occt()


def _cast(shape, kind):
    return {TopAbs_FACE: TopoDS.Face, TopAbs_EDGE: TopoDS.Edge, TopAbs_SOLID: TopoDS.Solid,
            TopAbs_SHELL: TopoDS.Shell}[kind](shape)


def sub_shapes(shape, kind) -> list:
    """The distinct sub-shapes of ``kind`` (TopAbs_SOLID, _FACE, _EDGE), each once."""
    index = ShapeIndex()
    TopExp.MapShapes_s(shape, kind, index)
    return [_cast(index.FindKey(i), kind) for i in range(1, index.Extent() + 1)]


def faces_of_edges(solid) -> tuple[list, list]:
    """The solid's distinct edges, and for each the faces that share it (two, on a closed
    solid)."""
    ancestors = ShapeAncestors()
    TopExp.MapShapesAndAncestors_s(solid, TopAbs_EDGE, TopAbs_FACE, ancestors)
    edges, faces = [], []
    for i in range(1, ancestors.Extent() + 1):
        edges.append(TopoDS.Edge(ancestors.FindKey(i)))
        faces.append([TopoDS.Face(f) for f in ancestors.FindFromIndex(i)])
    return edges, faces


def bounding_box(shape, grow: float = ON_FACE_M) -> Bnd_Box:
    box = Bnd_Box()
    BRepBndLib.Add_s(shape, box)
    box.Enlarge(grow)
    return box


def extent(shape) -> tuple[np.ndarray, np.ndarray]:
    """The shape's exact axis-aligned box (lowest and highest corner), without tolerances."""
    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, box, False, False)
    return box_corners(box)


def box_corners(box: Bnd_Box) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = box.CornerMin(), box.CornerMax()
    return np.array([lo.X(), lo.Y(), lo.Z()]), np.array([hi.X(), hi.Y(), hi.Z()])


def point(p: gp_Pnt) -> np.ndarray:
    return np.array([p.X(), p.Y(), p.Z()])


def _uv_on(face, p: np.ndarray) -> tuple[float, float, float]:
    """(u, v) of the point of ``face``'s surface nearest ``p``, and its distance."""
    proj = GeomAPI_ProjectPointOnSurf(gp_Pnt(*map(float, p)), BRep_Tool.Surface_s(face))
    if proj.NbPoints() == 0:
        return 0.0, 0.0, np.inf
    u, v = proj.LowerDistanceParameters()
    return u, v, proj.LowerDistance()


def outward_normal(face, p: np.ndarray) -> np.ndarray:
    """The unit normal of ``face`` at the surface point nearest ``p``, pointing out of the
    solid (a face's surface normal is reversed where the face is)."""
    u, v, _ = _uv_on(face, p)
    props = BRepLProp_SLProps(BRepAdaptor_Surface(face), u, v, 1, 1e-9)
    if not props.IsNormalDefined():
        raise ValueError("no surface normal at a seam point (a degenerate face)")
    d = props.Normal()
    n = np.array([d.X(), d.Y(), d.Z()])
    return -n if face.Orientation() == TopAbs_REVERSED else n


def on_face(face, p: np.ndarray, tol: float = ON_FACE_M) -> bool:
    """Whether ``p`` lies on ``face`` (on its surface, within its boundary)."""
    u, v, dist = _uv_on(face, p)
    if dist > tol:
        return False
    state = BRepClass_FaceClassifier(face, gp_Pnt2d(u, v), tol).State()
    return state in (TopAbs_IN, TopAbs_ON)


def explore(shape, kind):
    """Every occurrence of ``kind`` in ``shape`` (with repeats, in the shape's order)."""
    ex = TopExp_Explorer(shape, kind)
    while ex.More():
        yield _cast(ex.Current(), kind)
        ex.Next()
