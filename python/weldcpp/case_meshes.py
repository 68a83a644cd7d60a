"""Meshes a case file describes instead of naming (scene kind ``extrusion``): a convex
polygon extruded along one axis, written as a binary STL into a cache folder and read back
by the collision scene like any mesh file (assimp), so the scene, the viewer and the plots
are unchanged. The file's name is a digest of its bytes: the same outline gives the same
file, a parameter change a new one, and a file someone altered is rewritten.

Cache folder: ``meshes`` in weldcpp.cache.cache_root(), else (not writable) a folder of the
system's temporary directory.
"""

from __future__ import annotations

import hashlib
import io
import os
import tempfile
from pathlib import Path

import numpy as np

from .atomic import atomic_path
from .cache import cache_root

_AXES = {"x": (1, 2, 0), "y": (0, 2, 1), "z": (0, 1, 2)}  # along -> (outline u, outline v, along) axes
MIN_AREA_M2 = 1e-10  # (0.01 mm)^2: below this an outline is degenerate


def convexity_error(outline) -> str | None:
    """Why ``outline`` is not a convex polygon with distinct corners, or None. Convex only:
    it is cut into a fan of triangles (a concave profile is a union of convex extrusions)."""
    p = np.asarray(outline, float)
    edges = np.roll(p, -1, axis=0) - p
    if (np.linalg.norm(edges, axis=1) == 0).any():
        return "two consecutive points are the same"
    turns = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    area = 0.5 * float(np.sum(p[:, 0] * np.roll(p, -1, axis=0)[:, 1] - np.roll(p, -1, axis=0)[:, 0] * p[:, 1]))
    if abs(area) < MIN_AREA_M2:
        return f"the polygon has no area ({abs(area):.3g} m^2)"
    if (turns * np.sign(area) < 0).any():
        return "the polygon is not convex (split a concave profile into convex extrusions)"
    if (turns == 0).any():
        return "three consecutive points are on one line (drop the middle one)"
    # A convex outline turns once: its angles add up to 2 pi (a star drawn twice would not).
    angles = np.arctan2(edges[:, 1], edges[:, 0])
    winding = np.sum(np.angle(np.exp(1j * (np.roll(angles, -1) - angles))))
    if abs(abs(winding) - 2 * np.pi) > 1e-6:
        return "the polygon crosses itself"
    return None


def extrusion(outline, along: str, span) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (2n, 3) and outward triangles (4n - 4, 3) of the convex ``outline``
    extruded over ``span`` along axis ``along``."""
    p = np.asarray(outline, float)
    n = len(p)
    u, v, w = _AXES[along]
    vertices = np.zeros((2 * n, 3))
    for k, s in enumerate(span):
        vertices[k * n:(k + 1) * n, u], vertices[k * n:(k + 1) * n, v] = p[:, 0], p[:, 1]
        vertices[k * n:(k + 1) * n, w] = s
    # A fan from the last corner (for case 5's stiffener the triangles trimesh's earcut made
    # for cases/make_meshes.py, so the nominal mesh is that file's).
    fan = [(n - 1, i, i + 1) for i in range(n - 2)]
    faces = [(a, c, b) for a, b, c in fan]  # the cap at span[0], seen from outside
    faces += [(a + n, b + n, c + n) for a, b, c in fan]  # the cap at span[1]
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j, j + n), (i, j + n, i + n)]
    faces = np.array(faces, dtype=np.int64)
    if _volume(vertices, faces) < 0:  # a clockwise outline, or a left-handed (u, v, along)
        faces = faces[:, ::-1].copy()
    return vertices, faces


def _volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    t = vertices[faces]
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6)


def stl_bytes(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    """A binary STL of the triangles (trimesh writes it)."""
    import trimesh

    buffer = io.BytesIO()
    trimesh.Trimesh(vertices, faces, process=False).export(buffer, file_type="stl")
    return buffer.getvalue()


def cache_dir() -> Path:
    return cache_root() / "meshes"


def mesh_file(vertices: np.ndarray, faces: np.ndarray) -> Path:
    """The cached STL file of these triangles, written (atomically) when missing or altered."""
    data = stl_bytes(vertices, faces)
    name = f"extrusion-{hashlib.sha256(data).hexdigest()[:24]}.stl"
    folders = [cache_dir(), Path(tempfile.gettempdir()) / f"weldcpp-{os.getuid() if hasattr(os, 'getuid') else 0}"]
    error = None
    for folder in folders:
        path = folder / name
        try:
            if path.is_file() and path.read_bytes() == data:
                return path
            with atomic_path(path) as tmp:
                Path(tmp).write_bytes(data)
            return path
        except OSError as e:  # a read-only home: the next folder
            error = e
    raise OSError(f"cannot write the extrusion's mesh file into {folders[0]} or {folders[1]}: {error}")
