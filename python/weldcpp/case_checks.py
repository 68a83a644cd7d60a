"""Checks of a case's geometry that the schema cannot make (issue 28): each compares
positions with the surfaces of the scene objects they name.

- A seam more than SEAM_TOL_M off a surface it names (``seams.X.surfaces``) is an error:
  the torch frame is built from the seam's normals, so such a seam is welded in the air.
- A base whose origin is more than BASE_TOL_M off its ``mounted_on`` object's surface, and
  a scene more than MAX_SCENE_M across (sizes typed in mm), are warnings (one line each,
  in Case.warnings; the CLI prints them): the run is still well defined.

Distances are to an object's surface (its boundary, either side): exact for boxes and
cylinders, the nearest point of the triangles (as the collision scene reads them, through
assimp) for meshes.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .case_input import CaseError

SEAM_TOL_M = 0.001  # the case files give positions to the millimetre
BASE_TOL_M = 0.001
MAX_SCENE_M = 50.0  # a welding cell is a few metres; 800 m is a table typed in mm
_SEAM_STEP_M = 0.005  # seam points checked: every 5 mm ...
_SEAM_POINTS = (3, 64)  # ... with at least 3 and at most 64 per segment


@lru_cache(maxsize=16)
def _mesh(path: str, scale: float) -> tuple[np.ndarray, np.ndarray]:
    from . import _core

    vertices, triangles, _ = _core.load_mesh(path, scale)
    return np.asarray(vertices, float), np.asarray(triangles)


def _readable(obj) -> bool:
    """Whether the object is a box, a cylinder or a mesh assimp reads. An unreadable mesh is
    left out of these checks: Case.scene names it (a CaseError on scene.X.path) when the
    scene is built, as before these checks."""
    if obj.kind != "mesh":
        return True
    try:
        _mesh(str(obj.path), float(obj.scale))
    except (ValueError, RuntimeError):
        return False
    return True


def _local(obj, points: np.ndarray) -> np.ndarray:
    R, c = obj.pose[:3, :3], obj.pose[:3, 3]
    return (points - c) @ R


def _signed_box(d: np.ndarray) -> np.ndarray:
    """Signed distance from the per-axis excesses d (N, k) over a box's half sizes."""
    return np.linalg.norm(np.maximum(d, 0.0), axis=1) + np.minimum(d.max(axis=1), 0.0)


def _mesh_distance(obj, points: np.ndarray) -> np.ndarray:
    import trimesh

    vertices, triangles = _mesh(str(obj.path), float(obj.scale))
    tri = (vertices @ obj.pose[:3, :3].T + obj.pose[:3, 3])[triangles]
    lo, hi = tri.min(axis=1), tri.max(axis=1)
    out = np.empty(len(points))
    for i, p in enumerate(points):
        # Only the triangles whose bounding box is nearer than the nearest vertex can hold
        # the nearest point: a large mesh is not measured triangle by triangle.
        box = np.linalg.norm(np.maximum(np.maximum(lo - p, p - hi), 0.0), axis=1)
        bound = np.linalg.norm(tri - p, axis=2).min()
        near = tri[box <= bound]
        closest = trimesh.triangles.closest_point(near, np.broadcast_to(p, (len(near), 3)))
        out[i] = np.linalg.norm(closest - p, axis=1).min()
    return out


def surface_distance(obj, points) -> np.ndarray:
    """Distances (N,) of world points (N, 3) from a scene object's surface (m)."""
    points = np.atleast_2d(np.asarray(points, float))
    if obj.kind == "box":
        return np.abs(_signed_box(np.abs(_local(obj, points)) - np.asarray(obj.size) / 2))
    if obj.kind == "cylinder":
        q = _local(obj, points)
        d = np.column_stack([np.linalg.norm(q[:, :2], axis=1) - obj.radius, np.abs(q[:, 2]) - obj.length / 2])
        return np.abs(_signed_box(d))
    return _mesh_distance(obj, points)


def _segment_points(segment) -> np.ndarray:
    n = int(np.clip(math.ceil(segment.length / _SEAM_STEP_M) + 1, *_SEAM_POINTS))
    return segment.evaluate(np.linspace(0.0, segment.length, n))[0]


def _bounds(obj) -> np.ndarray:
    c = _corners(obj)
    return np.array([c.min(axis=0), c.max(axis=0)])


def _surface_parts(case, surface: str, others: tuple) -> list[str]:
    """The objects that make up a named surface: the object, and those whose bounding boxes
    overlap its own by more than SEAM_TOL_M every way (case 3's rib is a box and the
    cylinder of its rounded end, and its seam runs round both), but never the seam's other
    surfaces (the floor a rib stands on only touches it)."""
    b = _bounds(case.scene_objects[surface])
    parts = [surface]
    for n, o in case.scene_objects.items():
        if n == surface or n in others or not _readable(o):
            continue
        ob = _bounds(o)
        if (np.minimum(b[1], ob[1]) - np.maximum(b[0], ob[0]) > SEAM_TOL_M).all():
            parts.append(n)
    return parts


def check_seams(case) -> None:
    """CaseError naming the file, seam, segment, surface and distance of the first seam
    segment more than SEAM_TOL_M off a surface its seam names."""
    for name, spec in case.spec.seams.items():
        surfaces = tuple(s for s in spec.surfaces or () if _readable(case.scene_objects[s]))
        parts = {s: _surface_parts(case, s, surfaces) for s in surfaces}
        for k, segment in enumerate(case.seam(name).segments):
            points = _segment_points(segment)
            for surface in surfaces:
                d = np.min([surface_distance(case.scene_objects[p], points) for p in parts[surface]], axis=0)
                if d.max() > SEAM_TOL_M:
                    also = "".join(f" (or of {p!r}, which overlaps it)" for p in parts[surface][1:])
                    raise CaseError(f"{case.file}: seams.{name}.segments[{k}]: {1000 * d.max():.4g} mm off the "
                                    f"surface of {surface!r}{also}, which the seam names (at most "
                                    f"{1000 * SEAM_TOL_M:g} mm)")


def _corners(obj) -> np.ndarray:
    """World points whose bounding box holds the object."""
    if obj.kind == "mesh":
        vertices, _ = _mesh(str(obj.path), float(obj.scale))
        local = vertices
    else:
        half = (np.asarray(obj.size) / 2 if obj.kind == "box"
                else np.array([obj.radius, obj.radius, obj.length / 2]))
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    return local @ obj.pose[:3, :3].T + obj.pose[:3, 3]


def geometry_warnings(case) -> list[str]:
    """One line per floating (or sunk) base and for a scene over MAX_SCENE_M across."""
    out = []
    for name, base in case.bases.items():
        if not _readable(case.scene_objects[base.mounted_on]):
            continue
        d = float(surface_distance(case.scene_objects[base.mounted_on], base.pose[:3, 3])[0])
        if d > BASE_TOL_M:
            out.append(f"{case.file}: bases.{name}: its origin is {d:.4g} m off the surface of its mount "
                       f"{base.mounted_on!r} (check and study evaluate it where it is; place finds no face under it)")
    corners = {n: _corners(o) for n, o in case.scene_objects.items() if _readable(o)}
    if not corners:
        return out
    every = np.concatenate(list(corners.values()))
    span = float((every.max(axis=0) - every.min(axis=0)).max())
    if span > MAX_SCENE_M:
        widest = max(corners, key=lambda n: float(np.ptp(corners[n], axis=0).max()))
        out.append(f"{case.file}: scene: {span:.4g} m across (scene.{widest}: "
                   f"{float(np.ptp(corners[widest], axis=0).max()):.4g} m), over {MAX_SCENE_M:g} m: units? "
                   f"(sizes and positions are in metres, a mesh's vertices times its scale)")
    return out


__all__ = ["BASE_TOL_M", "MAX_SCENE_M", "SEAM_TOL_M", "check_seams", "geometry_warnings", "surface_distance"]
