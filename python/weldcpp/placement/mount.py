"""Mount surfaces (spec/placement.md "Where a base may go"): the face of its ``mounted_on``
object a base sits on, and the placements along it.

- A box face, or a planar facet group of a mesh (case 5's top flange): a placement is two
  offsets (u, v) in metres along the paper's base's own x and y axes; its z stays on the
  face normal.
- A cylinder, or a tube mesh (case 4): u is the offset along the tube's axis (m) and v the
  angle around it (deg); the base rolls round the tube, its z axis radial.

Turning the base about its own z is not a placement (joint 1 is continuous and the base
round, spec/placement.md). Whether a placement is on the face is :meth:`Mount.on_face`;
whether the base overlaps another object is :func:`base_overlaps` (FCL, through Scene.check).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from .. import _core, robots
from ..cases import Case

# A base lies on a face when its origin is within this of the face plane (or tube surface)
# and its z axis within this (as 1 - cos) of the face normal: the case files give bases to
# the millimetre on faces given to the millimetre.
ON_FACE_TOL = 1e-6
# Mesh faces: the round footprint is inside the face when its centre and this many points
# on its rim are in the face's triangles (the chord error r (1 - cos(pi / 32)) is 0.3 mm
# for the 0.055 m bases).
RIM_POINTS = 32
# spec/robots.md: collisions are checked with a 0.01 m margin; the base against objects
# other than its mount too.
MARGIN_M = 0.01


@cache
def footprint_radius(robot: str) -> float:
    """The radius of the base's footprint, read from the URDF file itself: the largest
    collision cylinder of the URDF's root link (0.055 m for both bundled robots); a root link
    without cylinders (a maker's URDF with a mesh, issue 28) takes the farthest point of its
    collision boxes, spheres and meshes from the base's z axis."""
    urdf = robots.urdf_path(robot)
    root = ET.parse(urdf).getroot()
    base = _core_robot(robot).base_link
    link = next(x for x in root.iter("link") if x.get("name") == base)
    radii = [float(c.get("radius")) for c in link.iter("cylinder")]
    if radii:
        return max(radii)
    reach = [_farthest_from_axis(c, Path(urdf).parent) for c in link.iter("collision")]
    if not reach:
        raise ValueError(f"{urdf}: link {base!r} has no collision shape (the base footprint)")
    return max(reach)


def _farthest_from_axis(collision: ET.Element, folder: Path) -> float:
    """The largest distance from the link's z axis of one <collision>'s points (its box's
    corners, its sphere's rim, its mesh's vertices)."""
    origin = collision.find("origin")
    T = np.eye(4)
    if origin is not None:
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        r, p, y = (float(v) for v in origin.get("rpy", "0 0 0").split())
        T[:3, :3] = _rotation_about(np.array([0, 0, 1.0]), y) @ _rotation_about(np.array([0, 1.0, 0]), p) \
            @ _rotation_about(np.array([1.0, 0, 0]), r)
        T[:3, 3] = xyz
    geometry = collision.find("geometry")
    shape = geometry[0] if geometry is not None and len(geometry) else None
    if shape is None:
        return 0.0
    if shape.tag == "box":
        half = np.array([float(v) for v in shape.get("size").split()]) / 2
        points = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    elif shape.tag == "sphere":
        return float(np.hypot(*T[:2, 3])) + float(shape.get("radius"))
    elif shape.tag == "mesh":
        name = shape.get("filename", "")
        path = Path(name.removeprefix("file://"))
        scale = [float(v) for v in shape.get("scale", "1 1 1").split()]
        points = _core.load_mesh(str(path if path.is_absolute() else folder / path))[0] * scale
    else:
        return 0.0
    world = points @ T[:3, :3].T + T[:3, 3]
    return float(np.max(np.hypot(world[:, 0], world[:, 1])))


@cache
def _core_robot(robot: str):
    return robots.load(robot, tool="contact_tip")


def _translate(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def _rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation about a unit axis."""
    k = np.asarray(axis, float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


@dataclass(frozen=True)
class Mount:
    """The surface a base moves on. ``kind`` is "plane" or "tube"; ``u_bounds`` and
    ``v_bounds`` bound the placements the optimiser may try (the face's extent); units:
    m, m for a plane; m along, deg around for a tube."""

    kind: str
    object: str
    base_pose: np.ndarray  # the paper's base: placement (0, 0)
    footprint_m: float
    u_bounds: tuple[float, float]
    v_bounds: tuple[float, float]
    # plane: the face frame (origin in the face, z its outward normal) and either the half
    # extents of a box face or the face's triangles in face coordinates (T, 3, 2).
    face: np.ndarray | None = None
    half_extent: tuple[float, float] | None = None
    triangles: np.ndarray | None = None
    # tube: a point on the axis (the middle of its length), the unit axis, the half length.
    axis_point: np.ndarray | None = None
    axis: np.ndarray | None = None
    half_length: float = 0.0

    @property
    def units(self) -> tuple[str, str]:
        return ("m", "m") if self.kind == "plane" else ("m", "deg")

    @property
    def labels(self) -> tuple[str, str]:
        return ("u (base x)", "v (base y)") if self.kind == "plane" else ("along the axis", "around the axis")

    def pose(self, u: float, v: float) -> np.ndarray:
        """The base pose of placement (u, v)."""
        if self.kind == "plane":
            return self.base_pose @ _translate(u, v, 0.0)
        T = np.eye(4)
        R = _rotation_about(self.axis, math.radians(v))
        T[:3, :3] = R
        T[:3, 3] = self.axis_point - R @ self.axis_point + u * self.axis
        return T @ self.base_pose

    def on_face(self, u: float, v: float) -> bool:
        """Whether the base's round footprint at (u, v) lies wholly on the face."""
        r = self.footprint_m
        origin = self.pose(u, v)[:3, 3]
        if self.kind == "tube":
            along = float((origin - self.axis_point) @ self.axis)
            return abs(along) <= self.half_length - r + 1e-12
        c = (np.linalg.inv(self.face) @ np.append(origin, 1.0))[:2]
        if self.half_extent is not None:
            return bool(np.all(np.abs(c) <= np.asarray(self.half_extent) - r + 1e-12))
        rim = [c + r * np.array([math.cos(a), math.sin(a)]) for a in np.linspace(0, 2 * math.pi, RIM_POINTS,
                                                                                 endpoint=False)]
        return all(_in_triangles(p, self.triangles) for p in [c, *rim])


def _in_triangles(p: np.ndarray, tri: np.ndarray) -> bool:
    """Whether the 2-D point p is in (or on) any of the triangles (T, 3, 2)."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]

    def cross(o, x, y):
        return (x[:, 0] - o[:, 0]) * (y[..., 1] - o[:, 1]) - (x[:, 1] - o[:, 1]) * (y[..., 0] - o[:, 0])

    P = np.broadcast_to(p, a.shape)
    d1, d2, d3 = cross(a, b, P), cross(b, c, P), cross(c, a, P)
    eps = 1e-12
    neg = (d1 < -eps) | (d2 < -eps) | (d3 < -eps)
    pos = (d1 > eps) | (d2 > eps) | (d3 > eps)
    return bool(np.any(~(neg & pos)))


def _face_bounds(face: np.ndarray, base_pose: np.ndarray, corners2d: np.ndarray) -> tuple:
    """The (u, v) box, along the base's x and y, that holds the face's corners."""
    uv = []
    for x, y in corners2d:
        w = face @ np.array([x, y, 0.0, 1.0])
        rel = w[:3] - base_pose[:3, 3]
        uv.append((rel @ base_pose[:3, 0], rel @ base_pose[:3, 1]))
    uv = np.array(uv)
    return (float(uv[:, 0].min()), float(uv[:, 0].max())), (float(uv[:, 1].min()), float(uv[:, 1].max()))


def _box_face(case: Case, base_name: str, obj, pose: np.ndarray, r: float) -> Mount:
    z, p = pose[:3, 2], pose[:3, 3]
    half = np.asarray(obj.size) / 2
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = sign * obj.pose[:3, axis]
            centre = obj.pose[:3, 3] + n * half[axis]
            if 1 - n @ z <= ON_FACE_TOL and abs((p - centre) @ n) <= ON_FACE_TOL:
                others = [a for a in range(3) if a != axis]
                face = np.eye(4)
                face[:3, 0], face[:3, 1] = obj.pose[:3, others[0]], obj.pose[:3, others[1]]
                face[:3, 2], face[:3, 3] = np.cross(face[:3, 0], face[:3, 1]), centre
                hx, hy = half[others[0]], half[others[1]]
                ub, vb = _face_bounds(face, pose, np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]))
                return Mount("plane", obj.name, pose, r, ub, vb, face=face, half_extent=(float(hx), float(hy)))
    raise ValueError(f"{case.file}: bases.{base_name}: not on a face of its mount {obj.name!r} (its z axis is not a "
                     f"face normal or its origin is not on that face, within {ON_FACE_TOL} m)")


def _tube(case, base_name, obj, pose, r, axis_point, axis, radius, half_length) -> Mount:
    p, z = pose[:3, 3], pose[:3, 2]
    rel = p - axis_point
    radial = rel - (rel @ axis) * axis
    dist = float(np.linalg.norm(radial))
    if abs(dist - radius) > 1e-4 or dist == 0 or 1 - (radial / dist) @ z > ON_FACE_TOL:
        raise ValueError(f"{case.file}: bases.{base_name}: not on the outside of its mount {obj.name!r} (expected its "
                         f"origin {radius} m from the axis and its z axis radial; got {dist:.6f} m)")
    along0 = float(rel @ axis)
    # The optimiser may move the base all along the tube and half way round either side.
    return Mount("tube", obj.name, pose, r, (-half_length - along0, half_length - along0), (-180.0, 180.0),
                 axis_point=np.asarray(axis_point, float), axis=np.asarray(axis, float), half_length=half_length)


def _mesh_mount(case: Case, base_name: str, obj, pose: np.ndarray, r: float) -> Mount:
    vertices, triangles, _ = _core.load_mesh(str(obj.path), obj.scale)  # assimp, as the scene reads it
    world = vertices @ obj.pose[:3, :3].T + obj.pose[:3, 3]
    z, p = pose[:3, 2], pose[:3, 3]
    tri = world[triangles]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    ok = lengths > 0
    normals[ok] /= lengths[ok, None]
    on = ok & (1 - normals @ z <= ON_FACE_TOL) & (np.abs((tri[:, 0] - p) @ z) <= ON_FACE_TOL)
    if on.any():
        # A planar face: the mesh's triangles in the base's plane, facing out along its z.
        face = pose.copy()
        inv = np.linalg.inv(face)
        flat = (tri[on] - face[:3, 3]) @ inv[:3, :3].T
        corners = flat[..., :2].reshape(-1, 2)
        ub, vb = _face_bounds(face, pose, corners)
        return Mount("plane", obj.name, pose, r, ub, vb, face=face, triangles=flat[..., :2])
    # Assumption (README): a mesh whose face under the base is curved is a tube along its
    # own z axis, centred (as cases/make_meshes.py writes case 4's and as the scene's
    # cylinders are), of the largest vertex distance from that axis.
    radial = np.linalg.norm(vertices[:, :2] * obj.scale, axis=1)
    zs = vertices[:, 2] * obj.scale
    centre = obj.pose[:3, :3] @ np.array([0, 0, (zs.max() + zs.min()) / 2]) + obj.pose[:3, 3]
    return _tube(case, base_name, obj, pose, r, centre, obj.pose[:3, 2], float(radial.max()),
                 float((zs.max() - zs.min()) / 2))


def mount_of(case: Case, base: str, robot: str) -> Mount:
    """The surface base ``base`` of ``case`` moves on, for ``robot``'s footprint."""
    if base not in case.bases:
        raise ValueError(f"case {case.id}: no base {base!r}; bases: {', '.join(case.bases)}")
    b = case.bases[base]
    obj = case.scene_objects[b.mounted_on]
    r = footprint_radius(robot)
    if obj.kind == "box":
        return _box_face(case, base, obj, b.pose, r)
    if obj.kind == "cylinder":
        return _tube(case, base, obj, b.pose, r, obj.pose[:3, 3], obj.pose[:3, 2], obj.radius, obj.length / 2)
    return _mesh_mount(case, base, obj, b.pose, r)


def base_overlaps(case: Case, robot: str, mount: Mount, pose: np.ndarray) -> str | None:
    """The first scene object (other than the mount) the base body is within MARGIN_M of, at
    ``pose``, or None: FCL through Scene.check, keeping the base link's pairs only (the
    arm's own pose does not move the base)."""
    from ..evaluation import scene_of

    r = _core_robot(robot)
    res = scene_of(case).check(r, np.zeros(6), pose, MARGIN_M, mount=mount.object, report="all")
    for pair in res.pairs:
        if pair.a == r.base_link and not pair.self_collision:
            return pair.b
    return None


__all__ = ["MARGIN_M", "Mount", "base_overlaps", "footprint_radius", "mount_of"]
