"""The viewer's default camera: a view in which the seam and the robot are both in sight.

Directions around the run are scored by how much of the seam and of the robot they show,
over a few samples of the robot's motion. A seam sample counts where both of its surfaces
face the camera (else the workpiece it lies on hides it) and the sight line to it misses
the scene's triangles and the robot's collision shapes (taken as capsules: the shapes the
viewer draws); a stretch seen edge-on counts for its foreshortened length. A robot shape
counts where the sight line to its middle misses the scene. The score is the product of
the two shares (see camera_view for the tie-break); the best direction wins, and the
distance then fits the seam and the robot along the whole run in the view. Only geometry
the run already has is used: no rendering, nothing of the evaluation recomputed.
tests/test_viewer_camera.py checks the views against sight lines cast on the drawn meshes."""

from __future__ import annotations

import math

import numpy as np

FOV_Y_DEG = 75.0  # viser's default vertical field of view (three.js PerspectiveCamera)
# The content is fitted into a square: the exported page's window is wider, the live
# viewer's canvas beside its control panel about square (1024 x 680 less the panel).
ASPECT = 1.0
FILL = 0.75  # of the half-height (and half-width) the content may use: some scene around it
AZIMUTHS_DEG = tuple(range(0, 360, 15))
# From below too (a seam under a flange is seen from below it); a floor in the way is
# scene, and scored as such.
ELEVATIONS_DEG = (-20, -5, 10, 25, 40, 55, 70)
# A surface seen at under 20 deg shows the seam on it as little more than an edge.
FACING_MIN = math.sin(math.radians(20.0))
ROBOT_SAMPLES = 5  # poses of the run the sight lines are checked against
SEAM_POINTS = 60  # sight lines per pose, at most, evenly spaced along the seam
# The last 2 cm of a sight line are not checked: there it grazes the seam's own surfaces,
# and the nozzle stands over the seam.
NEAR_SEAM_M = 0.02
CONTENT_SAMPLES = 25  # robot poses whose shapes the view must hold, evenly spaced
ROBOT_ALONE = 1e-3  # the weight of the robot's share on its own (see camera_view)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _spread(n: int, k: int) -> np.ndarray:
    """At most k indices of range(n), evenly spaced, the first and the last included."""
    return np.unique(np.linspace(0, n - 1, min(n, k)).round().astype(int))


def seam_normals(run) -> tuple[np.ndarray, np.ndarray]:
    """(N, 3) each: the normals of the seam's two surfaces at each path sample."""
    seam, path = run.case.seam(run.seam), run.result.path
    n1, n2 = np.zeros((len(path.s), 3)), np.zeros((len(path.s), 3))
    for k, seg in enumerate(seam.segments):
        at = np.flatnonzero(np.asarray(path.segment) == k)
        if at.size:
            _, _, a, b = seg.evaluate(np.asarray(path.s)[at] - seam.starts[k])
            n1[at], n2[at] = a, b
    return n1, n2


def _shape_capsules(model) -> list[tuple[str, np.ndarray, np.ndarray, float]]:
    """(link, end a, end b (link frame), radius) per URDF collision shape: a cylinder
    along its axis, a box along its longest edge, a sphere or mesh as a ball."""
    out = []
    for link, shapes in model.collision_geometry.items():
        for s in shapes:
            T, size = np.asarray(s["origin"], float), np.asarray(s["size"], float)
            if s["type"] == "cylinder":
                r, h = size[0], size[1] / 2
                a, b = (T @ [0, 0, -h, 1])[:3], (T @ [0, 0, h, 1])[:3]
            elif s["type"] == "box":
                i = int(np.argmax(size[:3]))
                r = float(np.linalg.norm(np.delete(size[:3], i))) / 2
                e = np.zeros(3)
                e[i] = max(size[i] / 2 - r, 0.0)
                a, b = (T @ np.append(-e, 1.0))[:3], (T @ np.append(e, 1.0))[:3]
            else:  # sphere, or a mesh: its bounding ball
                from .geometry import shape_mesh

                v = np.asarray(shape_mesh(s["type"], size, s["mesh_path"], s["scale"]).vertices)
                c = (v.min(axis=0) + v.max(axis=0)) / 2
                r = float(np.linalg.norm(v - c, axis=1).max())
                a = b = (T @ np.append(c, 1.0))[:3]
            out.append((link, a, b, float(r)))
    return out


def _capsules_at(run, samples: np.ndarray):
    """World capsule ends (S, C, 3) twice and radii (C,) at the robot samples ``samples``."""
    caps = _shape_capsules(run.model)
    poses = run.link_poses
    a = np.stack([np.einsum("sij,j->si", poses[link][samples], np.append(pa, 1.0))[:, :3] for link, pa, _, _ in caps],
                 axis=1)
    b = np.stack([np.einsum("sij,j->si", poses[link][samples], np.append(pb, 1.0))[:, :3] for link, _, pb, _ in caps],
                 axis=1)
    return a, b, np.array([r for *_, r in caps])


def segment_distance(p0, p1, q0, q1) -> np.ndarray:
    """Distance between segments [p0, p1] and [q0, q1] (broadcast over leading axes; a
    segment may be a point), as in Ericson's Real-Time Collision Detection, 5.1.9."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e = (d1 * d1).sum(-1), (d2 * d2).sum(-1)
    b, c, f = (d1 * d2).sum(-1), (d1 * r).sum(-1), (d2 * r).sum(-1)
    eps = 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        # Both proper segments: the closest points of the lines, clamped (parallel: s = 0).
        denom = a * e - b * b
        s = np.where(denom > eps * a * e, np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0)
        t = (b * s + f) / e
        s = np.where(t < 0, np.clip(-c / a, 0.0, 1.0), np.where(t > 1, np.clip((b - c) / a, 0.0, 1.0), s))
        t = np.clip(t, 0.0, 1.0)
        # The second a point; the first a point.
        s, t = np.where(e > eps, s, np.clip(-c / a, 0.0, 1.0)), np.where(e > eps, t, 0.0)
        s, t = np.where(a > eps, s, 0.0), np.where(a > eps, t, np.where(e > eps, np.clip(f / e, 0.0, 1.0), 0.0))
    return np.linalg.norm((p0 + d1 * s[..., None]) - (q0 + d2 * t[..., None]), axis=-1)


def scene_triangles(case) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The scene's triangles in world coordinates as (corner, edge 1, edge 2), (T, 3) each."""
    from .geometry import scene_object_mesh

    tri = np.concatenate([np.asarray(scene_object_mesh(o).triangles) for o in case.scene_objects.values()])
    return tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]


def blocked(origin: np.ndarray, ends: np.ndarray, triangles) -> np.ndarray:
    """(K,) whether the segment from ``origin`` to each of ``ends`` (K, 3) crosses one of
    the triangles (Moller-Trumbore, every segment against every triangle)."""
    v0, e1, e2 = triangles
    d = ends - origin
    p = np.cross(d[:, None], e2[None])
    det = (e1[None] * p).sum(-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(np.abs(det) > 1e-15, 1.0 / det, 0.0)
        o = origin - v0
        u = (o[None] * p).sum(-1) * inv
        q = np.cross(o, e1)
        v = (d[:, None] * q[None]).sum(-1) * inv
        t = (e2 * q).sum(-1)[None] * inv
    return ((inv != 0) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0) & (t < 1)).any(axis=1)


def _basis(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Right and up of a camera looking along -d with world z up (d not vertical)."""
    right = _unit(np.cross([0.0, 0.0, 1.0], d))
    return right, np.cross(d, right)


def fit_distance(points: np.ndarray, target: np.ndarray, d: np.ndarray) -> float:
    """The distance along d from ``target`` at which ``points`` fill at most FILL of the
    view's half-height and half-width (a pinhole of FOV_Y_DEG and ASPECT)."""
    right, up = _basis(d)
    rel = points - target
    ty = math.tan(math.radians(FOV_Y_DEG) / 2) * FILL
    tx = ty * ASPECT
    # A point at depth offset w toward the camera and (x, y) across is inside when
    # |x| <= tx (D - w) and |y| <= ty (D - w).
    need = rel @ d + np.maximum(np.abs(rel @ right) / tx, np.abs(rel @ up) / ty)
    return float(max(need.max(), 0.3))


def _directions() -> np.ndarray:
    return np.array([(math.cos(math.radians(el)) * math.cos(math.radians(az)),
                      math.cos(math.radians(el)) * math.sin(math.radians(az)), math.sin(math.radians(el)))
                     for el in ELEVATIONS_DEG for az in AZIMUTHS_DEG])


class _Sights:
    """The sight lines of one run: what the scores of its candidate views are made of."""

    def __init__(self, run, target: np.ndarray):
        pts = run.seam_points
        k = _spread(len(pts), SEAM_POINTS)
        self.target, self.p = target, pts[k]
        self.n1, self.n2 = (n[k] for n in seam_normals(run))
        # Each point stands for the stretch of seam halfway to its neighbours.
        edges = np.concatenate([self.p[:1], (self.p[1:] + self.p[:-1]) / 2, self.p[-1:]])
        self.stretch = np.diff(edges, axis=0)
        self.length = float(np.linalg.norm(self.stretch, axis=1).sum())
        self.a, self.b, self.r = _capsules_at(run, _spread(run.samples, ROBOT_SAMPLES))
        self.middles = ((self.a + self.b) / 2).reshape(-1, 3)
        self.triangles = scene_triangles(run.case)

    def seam(self, eye: np.ndarray, scene: bool = True) -> float:
        """The share of the seam's length seen (foreshortened) from ``eye``, over the
        robot's poses; without ``scene``, as if nothing but the seam's own surfaces and the
        robot could hide it (an upper bound)."""
        to_eye = _unit(eye - self.p)
        seen = ((to_eye * self.n1).sum(-1) > FACING_MIN) & ((to_eye * self.n2).sum(-1) > FACING_MIN)
        near = self.p + to_eye * NEAR_SEAM_M
        if scene and seen.any():
            seen[seen] = ~blocked(eye, near[seen], self.triangles)
        # (poses, seam points, capsules): does the sight line pass through the capsule?
        hit = segment_distance(eye[None, None, None], near[None, :, None], self.a[:, None], self.b[:, None]) < self.r
        seen = seen[None] & ~hit.any(axis=2)
        d = _unit(eye - self.target)
        across = np.linalg.norm(self.stretch - (self.stretch @ d)[:, None] * d, axis=1)
        return float((seen * across).sum(axis=1).mean() / self.length) if self.length > 0 else float(seen.mean())

    def robot(self, eye: np.ndarray) -> float:
        """The share of the robot's shapes (their middles, over the poses) the scene does
        not hide from ``eye``."""
        return 1.0 - float(blocked(eye, self.middles, self.triangles).mean())


def view_shares(run, eye, target) -> tuple[float, float]:
    """(seam, robot): the share of the seam's length seen and the share of the robot's
    shapes not hidden by the scene, from ``eye`` looking at ``target`` (see the module
    docstring)."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    sights = _Sights(run, target)
    return sights.seam(eye), sights.robot(eye)


def content_points(run) -> np.ndarray:
    """What the view must hold: the seam, the base, and the robot's shapes along the run."""
    a, b, _ = _capsules_at(run, _spread(run.samples, CONTENT_SAMPLES))
    return np.concatenate([run.seam_points, run.base_pose[None, :3, 3], a.reshape(-1, 3), b.reshape(-1, 3)])


def camera_view(run) -> tuple[np.ndarray, np.ndarray]:
    """(eye, target): the candidate direction that shows the most of the seam and the
    robot (ties: the first in the order of ELEVATIONS_DEG, AZIMUTHS_DEG), at the distance
    that fits the seam and the robot along the run, looking at the middle of them."""
    pts = content_points(run)
    target = (pts.min(axis=0) + pts.max(axis=0)) / 2
    dirs = _directions()
    eyes = np.array([target + fit_distance(pts, target, d) * d for d in dirs])
    sights = _Sights(run, target)
    # Score: seam share x robot share, plus a little of the robot's share alone so that,
    # where no view shows the seam, the robot at least is in sight. The scene only hides
    # more and the robot's share is at most 1: the seam's share without the scene (plus
    # that little) bounds the score from above, so candidates are scored in the order of
    # that bound, and the search stops where it falls to the best score found.
    bound = np.array([sights.seam(e, scene=False) for e in eyes]) + ROBOT_ALONE
    best, best_score = 0, -1.0
    for i in np.argsort(-bound, kind="stable"):
        if bound[i] <= best_score:
            break
        robot = sights.robot(eyes[i])
        score = (sights.seam(eyes[i]) + ROBOT_ALONE) * robot
        if score > best_score:
            best, best_score = int(i), score
    return eyes[best], target


__all__ = ["blocked", "camera_view", "content_points", "fit_distance", "scene_triangles", "seam_normals",
           "segment_distance", "view_shares"]
