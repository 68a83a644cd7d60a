"""Torch frames along a seam, by the welding rules of spec/welding.md.

The frame is the robots' ``weld_tip`` frame (spec/robots.md, torch frames): tool z is
the wire direction, from the torch into the joint; tool x lies in the plane of the
torch bend and, with the camera kept in line, along the travel.
"""

from __future__ import annotations

import numpy as np

CAMERAS = ("front", "behind", "free")


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products of (N, 3) arrays: np.cross's products and differences (the
    same floats), without its axis handling, which was a quarter of a path's sampling
    (issue 11: the closest-parameter search samples a path per candidate)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def torch_frames(t, n1, n2, tilt: float, drag: float, camera: str = "front") -> np.ndarray:
    """Rotation matrices ``(N, 3, 3)`` (columns: tool x, y, z in the world) of the torch.

    ``t``, ``n1``, ``n2``: ``(N, 3)`` unit travel directions and surface normals (as a
    seam's ``evaluate`` returns them); ``tilt`` (work angle) and ``drag`` in radians,
    drag positive when pushing. ``camera`` "free" gives the "front" frame: the spin is
    then left to the evaluation (spec/welding.md, spin about tool z).
    """
    if camera not in CAMERAS:
        raise ValueError(f"camera: expected one of {', '.join(CAMERAS)}, got {camera!r}")
    t, n1, n2 = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (t, n1, n2))
    # spec/welding.md, work angle: e1 lies in surface 1 (normal to n1 and t) and points
    # away from the joint, i.e. to the side surface 2 faces (e1 = n2 for square plates).
    e1 = _cross(t, n1)
    e1 *= np.sign(np.einsum("ij,ij->i", e1, n2))[:, None]
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    w = np.cos(tilt) * e1 + np.sin(tilt) * n1
    # spec/welding.md, drag angle: w' = cos(beta) w - sin(beta) t; pushing (beta > 0)
    # puts the wire's point ahead along t. Tool z is the wire direction, -w'.
    z = -(np.cos(drag) * w - np.sin(drag) * t)
    return spun_frames(t, z, camera)


def spun_frames(t: np.ndarray, z: np.ndarray, camera: str = "front") -> np.ndarray:
    """Rotation matrices ``(N, 3, 3)`` with tool z ``z`` (unit, ``(N, 3)``) spun by the
    camera rule about it: tool x is the projection of the travel ``t`` on the plane normal
    to tool z (camera in front of the pool), or its opposite ("behind"); "free" gives the
    "front" frame (spec/welding.md, spin about tool z). ``t`` may not be along ``z``."""
    x = t - np.einsum("ij,ij->i", t, z)[:, None] * z
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    if camera == "behind":
        x = -x
    y = _cross(z, x)
    return np.stack([x, y, z], axis=2)


def poses(points, rotations) -> np.ndarray:
    """Homogeneous poses ``(N, 4, 4)`` from points ``(N, 3)`` and rotations ``(N, 3, 3)``."""
    points = np.asarray(points, dtype=float)
    T = np.zeros((len(points), 4, 4))
    T[:, :3, :3] = rotations
    T[:, :3, 3] = points
    T[:, 3, 3] = 1.0
    return T
