"""An independent collision oracle: the same URDF read by yourdfpy (its own parser and FK),
shapes and distances from coal (Pinocchio's fork of FCL, with its own GJK/EPA), and the
allowed-collision list of spec/robots.md written again here. Nothing here calls weldcpp.

Why coal and not python-fcl: python-fcl wraps FCL 0.7 with libccd's GJK at its default
tolerance (1e-6 on the change between iterations, not on the distance), which is off by up
to 1e-4 m on cylinder pairs (measured against coal at 1e-12), and python-fcl does not let
the tolerance be set. Coal at gjk_tolerance 1e-10 agrees with itself at 1e-12 to 1e-9 m."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import coal
import numpy as np
import yourdfpy

MARGIN = 0.01  # spec/robots.md


def pose(xyz=(0, 0, 0), rpy=(0, 0, 0)) -> np.ndarray:
    """4x4 with R = Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy, spec/robots.md)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    T = np.eye(4)
    T[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    T[:3, 3] = xyz
    return T


def transform(T: np.ndarray) -> coal.Transform3s:
    return coal.Transform3s(np.ascontiguousarray(T[:3, :3]), np.ascontiguousarray(T[:3, 3]))


def mesh_geometry(vertices, faces) -> coal.BVHModelOBBRSS:
    m = coal.BVHModelOBBRSS()
    m.beginModel(len(faces), len(vertices))
    m.addVertices(np.asarray(vertices, float))
    m.addTriangles(np.asarray(faces, np.int64))
    m.endModel()
    return m


@dataclass
class Placed:
    geometry: object
    tf: coal.Transform3s


@dataclass
class Shape:
    link: str
    body: str  # the link's rigid body: its nearest ancestor reached through a movable joint
    origin: np.ndarray
    geometry: object


@dataclass
class OracleRobot:
    urdf: yourdfpy.URDF
    joint_names: list
    shapes: list = field(default_factory=list)

    @classmethod
    def load(cls, path, joint_names) -> OracleRobot:
        urdf = yourdfpy.URDF.load(str(path), load_meshes=False, load_collision_meshes=False)
        parent = {j.child: j for j in urdf.robot.joints}

        def body(link):
            while link in parent and parent[link].type == "fixed":
                link = parent[link].parent
            return link

        out = cls(urdf, list(joint_names))
        for link in urdf.robot.links:
            for c in link.collisions:
                g = c.geometry
                if g.box is not None:
                    geom = coal.Box(*g.box.size)
                elif g.cylinder is not None:
                    geom = coal.Cylinder(g.cylinder.radius, g.cylinder.length)
                elif g.sphere is not None:
                    geom = coal.Sphere(g.sphere.radius)
                else:
                    raise NotImplementedError("the oracle reads primitives only")
                origin = np.eye(4) if c.origin is None else np.asarray(c.origin)
                out.shapes.append(Shape(link.name, body(link.name), origin, geom))
        out.parent = parent
        out.bodies = {s.body for s in out.shapes} | {urdf.base_link}
        return out

    def adjacent(self, a: str, b: str) -> bool:
        """spec/robots.md: bodies either side of one movable joint."""
        for j in self.urdf.robot.joints:
            if j.type != "fixed" and {self.body_of(j.parent), self.body_of(j.child)} == {a, b}:
                return True
        return False

    def body_of(self, link: str) -> str:
        while link in self.parent and self.parent[link].type == "fixed":
            link = self.parent[link].parent
        return link

    def placed(self, q, base: np.ndarray):
        self.urdf.update_cfg(dict(zip(self.joint_names, q)))
        for s in self.shapes:
            T = base @ self.urdf.get_transform(s.link, self.urdf.base_link) @ s.origin
            yield s, Placed(s.geometry, transform(T))


@dataclass
class OracleObject:
    name: str
    obj: Placed
    workpiece: bool = True


def distance(o1: Placed, o2: Placed) -> float:
    req = coal.DistanceRequest()
    req.gjk_tolerance = 1e-10
    req.gjk_max_iterations = 1000
    res = coal.DistanceResult()
    coal.distance(o1.geometry, o1.tf, o2.geometry, o2.tf, req, res)
    return res.min_distance


def in_contact(o1: Placed, o2: Placed) -> bool:
    return coal.collide(o1.geometry, o1.tf, o2.geometry, o2.tf, coal.CollisionRequest(), coal.CollisionResult()) > 0


def pair_distances(robot: OracleRobot, objects, q, base, mount=None, nozzle="nozzle"):
    """{(link, other): distance} over every pair that spec/robots.md does not exclude; the
    smallest over the shapes of a link. Contact is reported as a distance <= 0."""
    placed = list(robot.placed(q, base))
    out = {}

    def put(key, d):
        out[key] = min(out.get(key, math.inf), d)

    base_body = robot.urdf.base_link
    for s, o in placed:
        for ob in objects:
            if s.body == base_body and ob.name == mount:
                continue
            if s.link == nozzle and ob.workpiece:
                continue
            d = 0.0 if in_contact(o, ob.obj) else distance(o, ob.obj)
            put((s.link, ob.name), d)
    for (s1, o1), (s2, o2) in itertools.combinations(placed, 2):
        if s1.body == s2.body or robot.adjacent(s1.body, s2.body):
            continue
        d = 0.0 if in_contact(o1, o2) else distance(o1, o2)
        put((s1.link, s2.link), d)
    return out
