"""The torch alone (torch, nozzle, camera from the URDF files, no arm) placed on a pose with
coal, and case 3's workpiece by hand (spec/cases.md, case 3): shared by the contour's tests
(tests/test_contour.py on the arc, tests/test_end_transition.py over the end transition)."""

from __future__ import annotations

import math
from pathlib import Path

import coal
import numpy as np
import yourdfpy
from collision_oracle import Placed, distance, in_contact, transform
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[1]


def torch_shapes(robot):
    """{link: [(coal geometry, pose in the contact-tip frame)]} of the links after the
    flange that carry collision geometry (torch, nozzle, camera), read by yourdfpy."""
    urdf = yourdfpy.URDF.load(str(ROOT / "urdf" / f"{robot}.urdf"), load_meshes=False,
                              load_collision_meshes=False)
    parent = {j.child: j.parent for j in urdf.robot.joints}

    def after_flange(link):
        while link in parent:
            link = parent[link]
            if link == "flange":
                return True
        return False

    out = {}
    for link in urdf.robot.links:
        if not (after_flange(link.name) and link.collisions):
            continue
        for c in link.collisions:
            g = c.geometry
            geom = coal.Box(*g.box.size) if g.box is not None else coal.Cylinder(g.cylinder.radius,
                                                                                g.cylinder.length)
            origin = np.eye(4) if c.origin is None else np.asarray(c.origin)
            out.setdefault(link.name, []).append((geom, urdf.get_transform(link.name, "contact_tip") @ origin))
    assert set(out) == {"torch", "nozzle", "camera"}, out.keys()
    # spec/robots.md: the nozzle is the last 0.03 m of the torch, on the wire's axis: its
    # centre 0.015 m behind the contact tip, its axis along tool z.
    ((_, T),) = out["nozzle"]
    assert np.abs(T[:3, 3] - [0, 0, -0.015]).max() < 1e-9 and np.abs(T[:3, 2] - [0, 0, 1]).max() < 1e-9
    return out


def box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    T = np.eye(4)
    T[:3, 3] = (lo + hi) / 2
    return Placed(coal.Box(*(hi - lo)), transform(T))


def cylinder_z(r, length, centre):
    T = np.eye(4)
    T[:3, 3] = centre
    return Placed(coal.Cylinder(r, length), transform(T))


def spin(phi):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", phi).as_matrix()
    return T


SPINS = np.radians(np.arange(0, 360, 10))  # includes 0 (the path's frame) and 180 (the other camera side)


def clearance(shapes, objects, tip):
    """Per spin, the smallest distance of any torch body (the nozzle excepted: it may touch
    the workpiece, spec/robots.md) to any object; and the closest (body, object) there."""
    out = []
    for phi in SPINS:
        T = tip @ spin(phi)
        best, who = math.inf, None
        for link, parts in shapes.items():
            if link == "nozzle":
                continue
            for geom, origin in parts:
                body = Placed(geom, transform(T @ origin))
                for name, ob in objects.items():
                    d = 0.0 if in_contact(body, ob) else distance(body, ob)
                    if d < best:
                        best, who = d, (link, name)
        out.append((best, who))
    return out


# spec/cases.md, case 3: the workpiece objects by hand (all workpieces: the nozzle may touch).
CASE3 = {
    "rib": box((-0.01, -0.49, 0), (0.01, 0, 0.25)),
    "rib_end": cylinder_z(0.01, 0.25, (0, -0.49, 0.125)),
    "wall": box((-0.6, 0, 0), (0.8, 0.02, 0.8)),
    "floor": box((-1.5, -2.0, -0.02), (1.5, 1.0, 0)),
}
