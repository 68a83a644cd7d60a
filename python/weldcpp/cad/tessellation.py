"""A part's solid as a triangle mesh for FCL, to a stated chordal tolerance (docs/cad.md):
OCCT's incremental mesher keeps every facet within ``deflection_m`` (0.1 mm by default) of
the surface, and within 0.5 rad of its normal's turn, so that a small hole still gets
facets. The mesh is written as a binary STL, in metres, for the case file's scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from OCP.BRep import BRep_Tool
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED
from OCP.TopLoc import TopLoc_Location

from ..atomic import atomic_path
from .occ import explore
from .step_file import CadError

DEFLECTION_M = 1e-4
ANGLE_RAD = 0.5


def triangles(solid, deflection_m: float = DEFLECTION_M) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (V, 3) metres, faces (F, 3)) of ``solid``, facets wound outward."""
    if not deflection_m > 0:
        raise CadError(f"deflection: expected a positive length in metres, got {deflection_m}")
    BRepMesh_IncrementalMesh(solid, deflection_m, False, ANGLE_RAD, False)
    vertices, faces, offset = [], [], 0
    for face in explore(solid, TopAbs_FACE):
        location = TopLoc_Location()
        mesh = BRep_Tool.Triangulation_s(face, location)
        if mesh is None:
            raise CadError("OpenCASCADE could not mesh a face of the part (a broken B-rep?)")
        trsf = location.Transformation()
        n = mesh.NbNodes()
        for i in range(1, n + 1):
            p = mesh.Node(i).Transformed(trsf)
            vertices.append((p.X(), p.Y(), p.Z()))
        flip = face.Orientation() == TopAbs_REVERSED
        for i in range(1, mesh.NbTriangles() + 1):
            a, b, c = mesh.Triangle(i).Get()
            faces.append((offset + a - 1, offset + c - 1, offset + b - 1) if flip else
                         (offset + a - 1, offset + b - 1, offset + c - 1))
        offset += n
    if not faces:
        raise CadError("the part has no faces to mesh")
    return np.array(vertices, dtype=float), np.array(faces, dtype=np.int64)


def write_stl(solid, path: str | Path, deflection_m: float = DEFLECTION_M) -> Path:
    """The solid's mesh as a binary STL at ``path`` (written whole or not at all)."""
    import trimesh

    vertices, faces = triangles(solid, deflection_m)
    mesh = trimesh.Trimesh(vertices, faces, process=True)
    with atomic_path(path) as tmp:
        mesh.export(tmp, file_type="stl")
    return Path(path)
