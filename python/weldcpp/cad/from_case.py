"""A case's scene as B-rep solids, to write it as STEP (``write_step(case_parts(case), path)``):
the way back from a case file to CAD, with which a bundled case is rebuilt from its STEP
export (tests/test_cad_case5.py). Boxes and cylinders become OCCT's primitives; a mesh
becomes a faceted solid (its triangles sewn into a shell), whose coplanar facets are merged
into one face each, so that a plate's face is one face again and a seam on it one edge."""

from __future__ import annotations

import numpy as np
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeFace,
    BRepBuilderAPI_MakePolygon,
    BRepBuilderAPI_MakeSolid,
    BRepBuilderAPI_Sewing,
    BRepBuilderAPI_Transform,
)
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt, gp_Trsf
from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain
from OCP.TopAbs import TopAbs_SHELL

from .occ import explore
from .step_file import CadError, Part

_SEW_M = 1e-7  # the mesh's shared vertices are the same numbers: sewing needs no slack
_SLIVER_M2 = 1e-12  # a triangle of less area than this has its three corners on a line


def _placed(shape, pose: np.ndarray):
    trsf = gp_Trsf()
    m = np.asarray(pose, dtype=float)
    trsf.SetValues(*m[0, :4], *m[1, :4], *m[2, :4])
    return BRepBuilderAPI_Transform(shape, trsf, True).Shape()


def _faceted(vertices: np.ndarray, triangles: np.ndarray, what: str):
    sewing = BRepBuilderAPI_Sewing(_SEW_M)
    corners = vertices[triangles]
    areas = np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1) / 2
    for tri, area in zip(triangles, areas):
        if area < _SLIVER_M2:
            continue  # a triangulation's sliver (three points on a line): no face, sewing closes the gap
        a, b, c = (gp_Pnt(*map(float, vertices[i])) for i in tri)
        polygon = BRepBuilderAPI_MakePolygon(a, b, c, True)
        if not polygon.IsDone():
            continue  # a degenerate triangle (two vertices the same point)
        face = BRepBuilderAPI_MakeFace(polygon.Wire(), True)
        if face.IsDone():
            sewing.Add(face.Face())
    sewing.Perform()
    shells = list(explore(sewing.SewedShape(), TopAbs_SHELL))
    if len(shells) != 1:
        raise CadError(f"{what}: its triangles do not sew into one closed shell ({len(shells)} shells)")
    solid = BRepBuilderAPI_MakeSolid(shells[0]).Solid()
    unify = ShapeUpgrade_UnifySameDomain(solid, True, True, True)
    unify.Build()
    return unify.Shape()


def case_parts(case) -> list[Part]:
    """The case's scene objects as named solids in world coordinates (metres)."""
    from .. import _core

    parts = []
    for o in case.scene_objects.values():
        if o.kind == "box":
            sx, sy, sz = o.size
            shape = BRepPrimAPI_MakeBox(gp_Pnt(-sx / 2, -sy / 2, -sz / 2), sx, sy, sz).Shape()
        elif o.kind == "cylinder":
            shape = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -o.length / 2), gp_Dir(0, 0, 1)),
                                             o.radius, o.length).Shape()
        else:
            vertices, triangles, closed = _core.load_mesh(str(o.path), o.scale)
            if not closed:
                raise CadError(f"scene.{o.name}: its mesh {o.path} is not closed (no solid to write)")
            shape = _faceted(vertices, triangles, f"scene.{o.name}")
        parts.append(Part(o.name, _placed(shape, o.pose)))
    return parts
