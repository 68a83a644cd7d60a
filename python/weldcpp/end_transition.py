"""The contour's end transition (spec/welding.md, "contour"): around the free end of a
plate, the torch's lean turns over ``end_transition_m`` of seam centred on the arc's
middle instead of at the arc's own rate v / r.

Inside the window the torch axis w (from the welding point towards the torch) keeps its
angle above the floor, the elevation the rule frames have at the window's ends (the work
angle: asin(cos(drag) sin(tilt)), 45 deg at zero drag and 44.57 deg at the default 7, so
that the torch does not jump where the window starts); its lean direction (the horizontal
projection of w, an azimuth about the vertical through the welding point) turns at a
constant rate per metre of seam from the rule frame's at the window's start to the rule
frame's at its end, the way the arc turns (through the outside of the end, never across
the plate). Tool z is -w, and the spin about it is the camera rule of the rest of the seam
(tool x: the travel projected on the plane normal to tool z); the drag is whatever that
gives. Only arcs marked ``contour`` get a window; their surface 1 is the floor, so the
vertical is the arc's axis (n1 must lie along it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .seams import Arc, Seam, SeamError
from .torch import spun_frames

# n1 along the arc's axis to this (the sine of the angle between them).
_PARALLEL_TOL = 1e-6
# Below this horizontal length the torch axis has no lean direction (a vertical torch).
_NO_LEAN = 1e-9
# The sampling of a window (sample_count): its rotation rate is measured on a grid this
# fine in seam length and in the travel's own turn (the spin follows the travel), and the
# largest rate found is raised by _RATE_MARGIN for the rate between grid points.
_FINE_STEP_M = 1e-4
_FINE_TURN_RAD = 0.005
_RATE_MARGIN = 1.05


@dataclass(frozen=True)
class EndWindow:
    """One end transition: seam arc lengths ``w0`` to ``w1`` around contour arc ``arc``.
    The lean azimuth is counted about ``vertical`` from ``ex`` (towards ``ey`` =
    vertical x ex), ``ex`` being the lean at ``w0``; it turns by ``turn`` radians in all
    (signed, right-handed about ``vertical``), linearly in s; the elevation goes from
    ``elev0`` to ``elev1`` (equal where both sides keep the same rules)."""

    w0: float
    w1: float
    arc: int
    vertical: np.ndarray
    ex: np.ndarray
    ey: np.ndarray
    turn: float
    elev0: float
    elev1: float

    def axes(self, s) -> np.ndarray:
        """(N, 3) unit torch axes w at seam arc lengths ``s`` inside the window."""
        f = (np.atleast_1d(np.asarray(s, dtype=float)) - self.w0) / (self.w1 - self.w0)
        phi = self.turn * f
        elev = self.elev0 + (self.elev1 - self.elev0) * f
        lean = np.cos(phi)[:, None] * self.ex + np.sin(phi)[:, None] * self.ey
        return np.cos(elev)[:, None] * lean + np.sin(elev)[:, None] * self.vertical

    def frames(self, s, t, camera: str) -> np.ndarray:
        """(N, 3, 3) torch frames at arc lengths ``s`` where the seam's travel is ``t``."""
        return spun_frames(np.atleast_2d(np.asarray(t, dtype=float)), -self.axes(s), camera)

    def turn_bound(self, seam: Seam, k: int, u0: float, u1: float, camera: str) -> float:
        """An upper estimate of the largest frame rotation between two samples spread evenly
        over [u0, u1] (seam arc lengths inside the window and inside segment ``k``), times
        their count: the largest rotation rate on a fine grid, by _RATE_MARGIN, times the
        length. The rate is not uniform: the spin follows the travel, which turns on the arc
        and not on the sides."""
        seg, start = seam.segments[k], float(seam.starts[k])
        n = 8 + math.ceil((u1 - u0) / _FINE_STEP_M) + math.ceil(seg.rotation_angle(u0, u1) / _FINE_TURN_RAD)
        s = np.linspace(u0, u1, n + 1)
        _, t, _, _ = seg.evaluate(np.clip(s - start, 0.0, seg.length))
        R = self.frames(s, t, camera)
        # |Ra - Rb|_F = 2 sqrt(2) sin(angle / 2): exact for small angles.
        steps = 2 * np.arcsin(np.minimum(1.0, np.linalg.norm(R[1:] - R[:-1], axis=(1, 2)) / (2 * math.sqrt(2))))
        return float(steps.max()) * n * _RATE_MARGIN


def contour_arcs(seam: Seam) -> list[int]:
    """The indices of the seam's contour arcs: the segments an end transition turns about."""
    return [k for k, seg in enumerate(seam.segments) if isinstance(seg, Arc) and seg.contour]


def _vertical(seam: Seam, k: int) -> np.ndarray:
    """The floor's normal at contour arc k: its axis, turned to the side n1 faces."""
    arc = seam.segments[k]
    n1 = arc.evaluate(0.0)[2][0]
    if np.linalg.norm(np.cross(n1, arc.axis)) > _PARALLEL_TOL:
        raise SeamError(f"seam {seam.name!r}: segment {k} is a contour arc whose n1 {n1.tolist()} is not along its "
                        f"axis {arc.axis.tolist()}: an end transition turns about the floor's normal "
                        f"(docs/welding.md, the end transition)")
    return arc.axis * np.sign(float(n1 @ arc.axis))


def end_windows(seam: Seam, length_m: float, rule_frame) -> list[EndWindow]:
    """The end transitions of ``seam`` for a window of ``length_m`` (none at 0: the arc's
    rule frames then turn at v / r, spec/welding.md). ``rule_frame(k, u)`` is the (3, 3)
    rule frame of segment k at local arc length u. A window is centred on its arc's middle
    and covers at most the arc and the two segments either side of it: a shorter
    neighbour narrows it, on both sides alike (it stays centred)."""
    if length_m <= 0:
        return []
    starts, lengths, segs = seam.starts, seam.lengths, seam.segments
    out = []
    for k in contour_arcs(seam):
        seg = segs[k]
        v = _vertical(seam, k)
        lo = float(starts[k - 1]) if k > 0 else float(starts[k])
        hi = float(starts[k + 1] + lengths[k + 1]) if k + 1 < len(segs) else float(starts[k] + lengths[k])
        mid = float(starts[k] + lengths[k] / 2)
        half = min(length_m / 2, mid - lo, hi - mid)
        w0, w1 = mid - half, mid + half
        # The window's ends take the rule frames of the seam there (k - 1 or k, k or k + 1).
        k0 = k if w0 >= starts[k] or k == 0 else k - 1
        k1 = k if w1 <= starts[k] + lengths[k] or k + 1 == len(segs) else k + 1
        a0 = -rule_frame(k0, min(max(w0 - starts[k0], 0.0), lengths[k0]))[:, 2]
        a1 = -rule_frame(k1, min(max(w1 - starts[k1], 0.0), lengths[k1]))[:, 2]
        h0, h1 = a0 - (a0 @ v) * v, a1 - (a1 @ v) * v
        if min(np.linalg.norm(h0), np.linalg.norm(h1)) < _NO_LEAN:
            raise SeamError(f"seam {seam.name!r}: the torch stands along the vertical where the end transition "
                            f"of segment {k} starts or ends: it has no lean direction to turn")
        ex = h0 / np.linalg.norm(h0)
        ey = np.cross(v, ex)
        phi1 = math.atan2(float(h1 @ ey), float(h1 @ ex))
        # Through the outside of the end: the rule frames turn with the arc (its sweep about
        # the vertical, over the part of it inside the window) and not on the lines, so of
        # the turns that end at phi1 (2 pi apart) the one nearest to theirs.
        on_arc = min(half, lengths[k] / 2) * 2 / lengths[k]
        rules = seg.sweep * float(seg.axis @ v) * on_arc
        turn = phi1 + 2 * math.pi * round((rules - phi1) / (2 * math.pi))
        elev0, elev1 = (math.asin(min(1.0, max(-1.0, float(a @ v)))) for a in (a0, a1))
        out.append(EndWindow(w0, w1, k, v, ex, ey, turn, elev0, elev1))
    return out


__all__ = ["EndWindow", "contour_arcs", "end_windows"]
