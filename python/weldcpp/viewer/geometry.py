"""Triangle meshes of what the viewer draws: the case's scene objects (boxes, cylinders and
mesh files, read with assimp the way the collision scene reads them) and each robot link's
URDF collision shapes (as urdfdom read them: Robot.collision_geometry), the shapes the
collision rule checks."""

from __future__ import annotations

import numpy as np
import trimesh

from .. import _core

_SECTIONS = 32  # facets around a cylinder: smooth enough at the scale of a robot cell


def _mesh_file(path, scale) -> trimesh.Trimesh:
    vertices, triangles, _closed = _core.load_mesh(str(path), scale)
    return trimesh.Trimesh(vertices=vertices, faces=triangles, process=False)


def shape_mesh(kind: str, size, mesh_path=None, scale=1.0) -> trimesh.Trimesh:
    """A shape in its own frame: a box of edge lengths ``size``, a cylinder (radius,
    length) along z centred on its origin (URDF and case files alike), a sphere, a mesh."""
    if kind == "box":
        return trimesh.creation.box(extents=np.asarray(size[:3], float))
    if kind == "cylinder":
        return trimesh.creation.cylinder(radius=float(size[0]), height=float(size[1]), sections=_SECTIONS)
    if kind == "sphere":
        return trimesh.creation.icosphere(subdivisions=2, radius=float(size[0]))
    if kind == "mesh":
        return _mesh_file(mesh_path, scale)
    raise ValueError(f"unknown shape type {kind!r}")


def scene_object_mesh(o) -> trimesh.Trimesh:
    """A case's scene object (weldcpp.cases.SceneObject) in world coordinates."""
    if o.kind == "box":
        m = shape_mesh("box", o.size)
    elif o.kind == "cylinder":
        m = shape_mesh("cylinder", (o.radius, o.length))
    else:
        m = _mesh_file(o.path, o.scale)
    m.apply_transform(o.pose)
    return m


def link_meshes(robot) -> dict[str, trimesh.Trimesh]:
    """Link name -> its collision shapes merged into one mesh in the link frame; links
    without collision geometry (tool frames) are left out."""
    out = {}
    for link, shapes in robot.collision_geometry.items():
        parts = []
        for s in shapes:
            m = shape_mesh(s["type"], s["size"], s["mesh_path"], s["scale"])
            m.apply_transform(np.asarray(s["origin"]))
            parts.append(m)
        if parts:
            out[link] = trimesh.util.concatenate(parts)
    return out


__all__ = ["link_meshes", "scene_object_mesh"]
