"""Where to clamp the robot: sweep base placements around a case's base along its mounting
surface, score each by the case's criterion, and say how sensitive the best one is (the
paper's future work: the paper compares a few given bases; this searches around them).

A base's z axis is the normal of the surface it is mounted on (floor, wall, pedestal,
tube top), so moving it by (dx, dy) along its own x and y axes and turning it by dyaw
about its z keeps it on that surface (the surface's extent is not checked: the collision
rule allows the base to touch its mount, nothing else).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .evaluation import _case_of, evaluate


def moved(base_pose: np.ndarray, dx: float, dy: float, dyaw_rad: float) -> np.ndarray:
    """The base moved by (dx, dy) along its own x, y axes and turned by dyaw about its z."""
    c, s = math.cos(dyaw_rad), math.sin(dyaw_rad)
    T = np.array([[c, -s, 0, dx], [s, c, 0, dy], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    return base_pose @ T


@dataclass
class PlacementSweep:
    """Criterion values over a grid of base offsets ``values[ix, iy, iyaw]`` (the case's
    criterion and unit), the best placement and its sensitivity: how much the criterion
    drops at the best placement's grid neighbours (one step in x, y or yaw), worst case."""

    case: str
    robot: str
    base: str
    seam: str
    camera: str
    criterion: str
    unit: str
    dx: np.ndarray
    dy: np.ndarray
    dyaw_deg: np.ndarray
    values: np.ndarray
    best_offset: tuple[float, float, float]
    best_value: float
    best_pose: np.ndarray
    nominal_value: float
    sensitivity: float

    def table(self) -> str:
        """The (dx, dy) map at the best yaw, as Markdown."""
        k = int(np.flatnonzero(self.dyaw_deg == self.best_offset[2])[0])
        head = "| dx / dy [m] | " + " | ".join(f"{y:+.3f}" for y in self.dy) + " |"
        rows = [head, "|---" * (len(self.dy) + 1) + "|"]
        for i, x in enumerate(self.dx):
            rows.append(f"| {x:+.3f} | " + " | ".join(f"{v:.3f}" for v in self.values[i, :, k]) + " |")
        return "\n".join(rows)


def sweep(case, robot: str = "ur_like", base: str = "A", seam: str = "1", camera: str = "front", *,
          dx=None, dy=None, dyaw_deg=(0.0,), **overrides) -> PlacementSweep:
    """Evaluate the seam from every placement base + (dx, dy, dyaw) on the grid (default:
    +-0.2 m every 0.05 m in x and y, the case's yaw). Each placement is a full evaluation
    (all postures, every rule): about 15 ms for a 600-sample seam on two cores."""
    c = _case_of(case)
    if base not in c.bases:
        raise ValueError(f"case {c.id}: no base {base!r}; bases: {', '.join(c.bases)}")
    grid = np.round(np.linspace(-0.2, 0.2, 9), 12)
    dx = grid if dx is None else np.asarray(dx, float)
    dy = grid if dy is None else np.asarray(dy, float)
    dyaw = np.asarray(dyaw_deg, float)
    if not (dx.ndim == dy.ndim == dyaw.ndim == 1 and len(dx) and len(dy) and len(dyaw)):
        raise ValueError("dx, dy, dyaw_deg: expected non-empty 1-D sequences of offsets")
    b = c.bases[base]
    values = np.zeros((len(dx), len(dy), len(dyaw)))
    name = unit = ""
    for i, x in enumerate(dx):
        for j, y in enumerate(dy):
            for k, a in enumerate(dyaw):
                res = evaluate(c, robot, base, seam, camera, base_pose=moved(b.pose, x, y, math.radians(a)),
                               **overrides)
                values[i, j, k] = res.criterion.value
                name, unit = res.criterion.name, res.criterion.unit
    # The best: the highest value, then the one nearest the nominal base (no needless move).
    order = sorted(np.ndindex(values.shape), key=lambda ijk: (-values[ijk], dx[ijk[0]] ** 2 + dy[ijk[1]] ** 2,
                                                              abs(dyaw[ijk[2]])))
    i, j, k = order[0]
    neighbours = [values[i + di, j + dj, k + dk] for di, dj, dk in
                  ((-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1))
                  if 0 <= i + di < len(dx) and 0 <= j + dj < len(dy) and 0 <= k + dk < len(dyaw)]
    best = float(values[i, j, k])
    nominal = evaluate(c, robot, base, seam, camera, **overrides).criterion.value
    return PlacementSweep(c.id, robot, base, seam, camera, name, unit, dx, dy, dyaw, values,
                          (float(dx[i]), float(dy[j]), float(dyaw[k])), best,
                          moved(b.pose, dx[i], dy[j], math.radians(dyaw[k])), float(nominal),
                          float(best - min(neighbours)) if neighbours else 0.0)


__all__ = ["PlacementSweep", "moved", "sweep"]
