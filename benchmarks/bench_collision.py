"""Margin check per robot state: weldcpp's Scene.check_batch next to Pinocchio + coal
(pin.computeCollisions with a 0.01 m security margin) and python-fcl, on the same shapes and
the same pairs, in the same run.

The scene is a pipe (spec/cases.md case 4: outer diameter 0.30 m, wall 0.008 m, 0.8 m long)
as a mesh of 1,000 or 10,000 triangles in front of the robot, tessellated as a CAD tool
does (a grid of quads) or as long slivers (trimesh's annulus; see pipe_mesh). The states are collision-free postures
(so that no checker may stop early), "near" (the robot within 1-2 cm of the pipe) or "far"
(more than 0.2 m from it). Every checker tests the robot (all links, torch, nozzle, camera)
against the pipe and against itself, minus spec/robots.md's allowed pairs (adjacent bodies,
the nozzle against the workpiece).

    .venv/bin/python benchmarks/bench_collision.py [--states 300] [--repeat 3]

Per-state times include forward kinematics in every library. Pinocchio and python-fcl are
driven from a Python loop (neither has a batch call); weldcpp's batch is one C++ call.
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import coal
import fcl
import numpy as np
import pinocchio as pin
import trimesh
import weldcpp

MARGIN = 0.01
PIPE_POSE = np.array([[1, 0, 0, 0.55], [0, 0, -1, 0.0], [0, 1, 0, 0.35], [0, 0, 0, 1.0]])  # axis along world y


def pipe_mesh(triangles: int, style: str = "grid") -> trimesh.Trimesh:
    """The pipe along its local z. "grid": outer and inner walls as n_theta x n_z quads and the
    two rims as rings of quads, 4 n_theta (n_z + 1) triangles (a CAD tessellation); "sliver":
    trimesh's annulus, 8 triangles per section, each wall triangle 0.8 m long (what an STL
    export of a cylinder looks like)."""
    if style == "sliver":
        return trimesh.creation.annulus(r_min=0.142, r_max=0.15, height=0.8, sections=triangles // 8)
    n_theta, n_z = {1000: (25, 9), 10000: (100, 24)}[triangles]
    th = np.linspace(0, 2 * np.pi, n_theta, endpoint=False)
    z = np.linspace(-0.4, 0.4, n_z + 1)
    verts, faces = [], []

    def ring(r, zz):
        return np.stack([r * np.cos(th), r * np.sin(th), np.full(n_theta, zz)], axis=1)

    index = {}
    for r in (0.15, 0.142):
        for k, zz in enumerate(z):
            index[(r, k)] = sum(len(v) for v in verts)
            verts.append(ring(r, zz))

    def quads(a, b, flip):
        for i in range(n_theta):
            j = (i + 1) % n_theta
            t1, t2 = (a + i, a + j, b + j), (a + i, b + j, b + i)
            faces.extend([t1[::-1], t2[::-1]] if flip else [t1, t2])

    for k in range(n_z):
        quads(index[(0.15, k)], index[(0.15, k + 1)], False)  # outer wall, normals out
        quads(index[(0.142, k)], index[(0.142, k + 1)], True)  # inner wall, normals in
    quads(index[(0.142, n_z)], index[(0.15, n_z)], True)  # top rim
    quads(index[(0.142, 0)], index[(0.15, 0)], False)  # bottom rim
    mesh = trimesh.Trimesh(np.vstack(verts), np.array(faces), process=False)
    assert len(mesh.faces) == triangles and mesh.is_watertight
    return mesh


def pipe_distance(scene, robot, q):
    res = scene.check(robot, q, margin=1.0, report="all")
    return min((p.distance for p in res.pairs if p.b == "pipe"), default=math.inf)


def make_states(scene, robot, n, rng):
    """Collision-free states near (1-2 cm) and far (> 0.2 m) from the pipe."""
    near, far = [], []
    while len(near) < n or len(far) < n:
        q0, q1 = rng.uniform(-math.pi, math.pi, (2, 6))
        if not scene.check(robot, q0, margin=MARGIN).ok:
            continue
        d0 = pipe_distance(scene, robot, q0)
        if d0 > 0.2 and len(far) < n:
            far.append(q0)
        if len(near) >= n or pipe_distance(scene, robot, q1) > 0.0:
            continue
        lo, hi = 0.0, 1.0  # bisection from q0 (free) towards q1 (touching the pipe)
        for _ in range(40):
            t = (lo + hi) / 2
            d = pipe_distance(scene, robot, q0 + t * (q1 - q0))
            if 0.012 <= d <= 0.018:
                q = q0 + t * (q1 - q0)
                if scene.check(robot, q, margin=MARGIN).ok:
                    near.append(q)
                break
            lo, hi = (t, hi) if d > 0.018 else (lo, t)
    return np.array(near), np.array(far)


class Pinocchio:
    def __init__(self, urdf, pipe: trimesh.Trimesh):
        self.model, self.geom, _ = pin.buildModelsFromUrdf(str(urdf))
        bvh = coal.BVHModelOBBRSS()
        bvh.beginModel(len(pipe.faces), len(pipe.vertices))
        bvh.addVertices(np.asarray(pipe.vertices, float))
        bvh.addTriangles(np.asarray(pipe.faces, np.int64))
        bvh.endModel()
        pipe_id = self.geom.addGeometryObject(pin.GeometryObject("pipe", 0, 0, pin.SE3(PIPE_POSE), bvh))
        objs = self.geom.geometryObjects
        robot_ids = [i for i in range(len(objs)) if i != pipe_id]
        for i in robot_ids:  # robot against the pipe, minus the nozzle (spec/robots.md)
            if not objs[i].name.startswith("nozzle"):
                self.geom.addCollisionPair(pin.CollisionPair(i, pipe_id))
        for i, j in itertools.combinations(robot_ids, 2):  # self, bodies two joints apart or more
            if abs(objs[i].parentJoint - objs[j].parentJoint) >= 2:
                self.geom.addCollisionPair(pin.CollisionPair(i, j))
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(self.geom)
        for req in self.gdata.collisionRequests:
            req.security_margin = MARGIN
        self.pairs = len(self.geom.collisionPairs)

    def run(self, Q):
        out = np.empty(len(Q), bool)
        # Continuous joints are (cos, sin) pairs in Pinocchio: integrate the angles from neutral.
        qs = [pin.integrate(self.model, pin.neutral(self.model), q) for q in Q]
        t0 = time.perf_counter()
        for k, x in enumerate(qs):
            out[k] = not pin.computeCollisions(self.model, self.data, self.geom, self.gdata, x, True)
        return time.perf_counter() - t0, out


class PythonFcl:
    """python-fcl: the same pairs, each a distance query compared with the margin (FCL 0.7 has
    no security margin); link poses from weldcpp computed outside the timed loop."""

    def __init__(self, urdf, robot, pipe: trimesh.Trimesh):
        import yourdfpy

        urdf = yourdfpy.URDF.load(str(urdf), load_meshes=False, load_collision_meshes=False)
        parent = {j.child: j for j in urdf.robot.joints}

        def body(link):
            k = 0
            while link in parent:
                if parent[link].type != "fixed":
                    k += 1
                link = parent[link].parent
            return k

        self.robot = robot
        self.shapes = []
        for link in urdf.robot.links:
            for c in link.collisions:
                g = c.geometry
                geom = fcl.Box(*g.box.size) if g.box is not None else fcl.Cylinder(g.cylinder.radius, g.cylinder.length)
                self.shapes.append((link.name, body(link.name), np.asarray(c.origin), fcl.CollisionObject(geom)))
        m = fcl.BVHModel()
        m.beginModel(len(pipe.vertices), len(pipe.faces))
        m.addSubModel(np.asarray(pipe.vertices, float), np.asarray(pipe.faces, np.int32))
        m.endModel()
        self.pipe = fcl.CollisionObject(m, fcl.Transform(PIPE_POSE[:3, :3], PIPE_POSE[:3, 3]))
        n = len(self.shapes)
        self.pairs = [(i, None) for i in range(n) if self.shapes[i][0] != "nozzle"]
        self.pairs += [
            (i, j) for i, j in itertools.combinations(range(n), 2) if abs(self.shapes[i][1] - self.shapes[j][1]) >= 2
        ]
        self.request = fcl.DistanceRequest()

    def run(self, Q):
        poses = self.robot.link_poses(Q)
        out = np.empty(len(Q), bool)
        t0 = time.perf_counter()
        for k in range(len(Q)):
            for name, _, origin, obj in self.shapes:
                T = poses[name][k] @ origin
                obj.setTransform(fcl.Transform(T[:3, :3], T[:3, 3]))
            ok = True
            for i, j in self.pairs:
                other = self.pipe if j is None else self.shapes[j][3]
                res = fcl.DistanceResult()
                if fcl.distance(self.shapes[i][3], other, self.request, res) < MARGIN or res.min_distance < MARGIN:
                    ok = False
                    break
            out[k] = ok
        return time.perf_counter() - t0, out


def best(repeat, run, *args):
    """(time, verdicts) of the fastest of `repeat` runs."""
    return min((run(*args) for _ in range(repeat)), key=lambda r: r[0])


def weldcpp_run(scene, robot, Q):
    t0 = time.perf_counter()
    ok = scene.check_batch(robot, Q)
    return time.perf_counter() - t0, ok


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=300, help="states per near/far set")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    ap.add_argument("--styles", default="grid,sliver", help="pipe tessellations to run (grid, sliver)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    tmp = Path(tempfile.mkdtemp())
    print(
        f"{'robot':10} {'mesh':6} {'tris':>6} {'states':6} {'weldcpp us':>11} {'pin+coal us':>12} {'ratio':>6} "
        f"{'py-fcl us':>10} {'ratio':>6}  agree(pin, fcl)"
    )
    for name in weldcpp.robots.names():
        robot = weldcpp.robots.load(name)
        urdf = weldcpp.robots.urdf_path(name)
        for style, tris in itertools.product(args.styles.split(","), (1000, 10000)):
            mesh = pipe_mesh(tris, style)
            path = tmp / f"pipe_{style}{tris}.stl"
            mesh.export(path)
            scene = weldcpp.Scene()
            scene.add_mesh("pipe", path, PIPE_POSE)
            near, far = make_states(scene, robot, args.states, rng)
            peer = Pinocchio(urdf, mesh)
            pyfcl = PythonFcl(urdf, robot, mesh)
            for label, Q in (("near", near), ("far", far)):
                tw, ok_w = best(args.repeat, weldcpp_run, scene, robot, Q)
                tp, ok_p = best(args.repeat, peer.run, Q)
                tf, ok_f = best(args.repeat, pyfcl.run, Q)
                us = [1e6 * t / len(Q) for t in (tw, tp, tf)]
                print(
                    f"{name:10} {style:6} {len(mesh.faces):6d} {label:6} {us[0]:11.1f} {us[1]:12.1f} {us[1] / us[0]:6.1f} "
                    f"{us[2]:10.1f} {us[2] / us[0]:6.1f}  {np.mean(ok_w == ok_p):.3f}, {np.mean(ok_w == ok_f):.3f}"
                )
    print(
        f"(pairs per state: weldcpp/pin {peer.pairs}; states per set {args.states}; best of {args.repeat}; "
        f"{os.cpu_count()} cores; ratio = peer time / weldcpp time)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
