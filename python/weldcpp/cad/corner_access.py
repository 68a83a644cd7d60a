"""Where a seam's corner faces free space (docs/cad.md, "Seams from the CAD"): probes a few
millimetres off the seam along its corner's bisector, every 2 mm, each classified against
every part whose box holds it. A third part that fills the corner over a stretch (a gusset
welded across an upright's foot) cuts the seam there: the free stretches are the seams, each
end found by bisection to 1e-6 m. A seam whose corner is filled all along is kept whole
and marked inaccessible."""

from __future__ import annotations

import math

import numpy as np
from OCP.BRepClass3d import BRepClass3d_SolidClassifier
from OCP.gp import gp_Pnt
from OCP.TopAbs import TopAbs_IN

from ..seams import Seam
from .occ import bounding_box, box_corners

PROBE_M = 2e-3  # off the seam, along the bisector of its corner
STEP_M = 2e-3  # between probes along the seam
END_TOL_M = 1e-6  # a cut's end, found by bisection
_CLASSIFY_TOL = 1e-7  # a probe on a part's face is not in it (a seam ending at a third part's face)


class Occupancy:
    """Point-in-solid queries over the parts, each part's classifier built once. The boxes
    are tested as one array, so a probe costs one comparison however many parts there are
    (a 200-part assembly spent 25x the seam search's time in a loop over the boxes)."""

    def __init__(self, parts):
        corners = [box_corners(bounding_box(part.solid)) for part in parts]
        self._lo = np.array([lo for lo, _ in corners]).reshape(-1, 3)
        self._hi = np.array([hi for _, hi in corners]).reshape(-1, 3)
        self._classifiers = [BRepClass3d_SolidClassifier(part.solid) for part in parts]

    def filled(self, p: np.ndarray) -> bool:
        """Whether ``p`` lies inside some part (on a face does not count)."""
        holding = np.flatnonzero(np.all((p >= self._lo) & (p <= self._hi), axis=1))
        point = gp_Pnt(*map(float, p))
        for k in holding:
            classifier = self._classifiers[k]
            classifier.Perform(point, _CLASSIFY_TOL)
            if classifier.State() == TopAbs_IN:
                return True
        return False


def _bisector(n1: np.ndarray, n2: np.ndarray) -> np.ndarray:
    b = n1 + n2
    return b / np.linalg.norm(b)


def side(seam: Seam, s: float) -> np.ndarray:
    """The unit bisector of the seam's corner at arc length ``s`` (into the free wedge)."""
    _, _, n1, n2 = seam.at(s)
    return _bisector(n1, n2)


def _free_at(seam: Seam, s: float, occupancy: Occupancy) -> bool:
    p, _, n1, n2 = seam.at(s)
    return not occupancy.filled(p + PROBE_M * _bisector(n1, n2))


def _boundary(seam: Seam, free_s: float, filled_s: float, occupancy: Occupancy) -> float:
    """The arc length between a free and a filled probe where the corner fills, to
    END_TOL_M (the end kept is on the free side)."""
    while abs(filled_s - free_s) > END_TOL_M:
        mid = (free_s + filled_s) / 2
        if _free_at(seam, mid, occupancy):
            free_s = mid
        else:
            filled_s = mid
    return free_s


def free_stretches(seam: Seam, occupancy: Occupancy) -> list[tuple[float, float]]:
    """The stretches [s0, s1] of the seam whose corner faces free space, in order."""
    n = max(3, math.ceil(seam.length / STEP_M) + 1)
    s = np.linspace(0.0, seam.length, n)
    free = [_free_at(seam, x, occupancy) for x in s]
    stretches, start = [], None
    for k in range(n):
        if free[k] and start is None:
            start = 0.0 if k == 0 else _boundary(seam, s[k], s[k - 1], occupancy)
        if start is not None and (k == n - 1 or not free[k + 1]):
            end = seam.length if k == n - 1 else _boundary(seam, s[k], s[k + 1], occupancy)
            stretches.append((start, end))
            start = None
    return stretches
