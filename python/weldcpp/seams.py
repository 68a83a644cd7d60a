"""Seams: chains of straight lines and circular arcs, each carrying the outward unit
normals of the two surfaces the fillet joins (spec/welding.md, "A seam").

A segment is evaluated at local arc lengths ``u`` in ``[0, length]`` and returns points,
unit travel directions ``t`` and the normals ``n1``, ``n2`` there, all as ``(N, 3)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Union

import numpy as np
from scipy.spatial.transform import Rotation

# Tolerances of the geometric checks: a normal shorter than this is no direction, and a
# normal must be perpendicular to the travel (the seam lies in both surfaces) to this.
_TINY = 1e-9
_PERP_TOL = 1e-6
# Consecutive segments of a chain must meet to this (metres).
_GAP_TOL = 1e-6


class SeamError(ValueError):
    """A seam whose geometry is degenerate (zero length, bad normals, broken chain)."""


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _unit(v, what: str) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise SeamError(f"{what}: expected 3 finite numbers, got {v.tolist()}")
    n = np.linalg.norm(v)
    if n < _TINY:
        raise SeamError(f"{what}: degenerate (zero-length) vector {v.tolist()}")
    return v / n


def _point(p, what: str) -> np.ndarray:
    p = np.asarray(p, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise SeamError(f"{what}: expected 3 finite numbers, got {p.tolist()}")
    return p


def _check_normals(t: np.ndarray, n1: np.ndarray, n2: np.ndarray) -> None:
    """The two surfaces must be distinct and both contain the travel direction."""
    if np.linalg.norm(np.cross(n1, n2)) < _PERP_TOL:
        raise SeamError(f"degenerate normals: n1 {n1.tolist()} and n2 {n2.tolist()} are parallel (no joint)")
    for name, n in (("n1", n1), ("n2", n2)):
        if abs(float(n @ t)) > _PERP_TOL:
            raise SeamError(f"degenerate normals: {name} {n.tolist()} is not perpendicular to the travel "
                            f"direction {t.tolist()} (the seam must lie in both surfaces)")


@dataclass(frozen=True)
class Line:
    """A straight segment from ``start`` to ``end`` on two planes of normals ``n1``, ``n2``.

    ``contour`` marks the turn around the end of a plate, welded 15 % faster
    (spec/welding.md, corners).
    """

    start: np.ndarray
    end: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    contour: bool = False

    def __post_init__(self):
        start, end = _point(self.start, "line start"), _point(self.end, "line end")
        t = _unit(end - start, "line from start to end")
        n1, n2 = _unit(self.n1, "n1"), _unit(self.n2, "n2")
        _check_normals(t, n1, n2)
        for k, v in (("start", start), ("end", end), ("n1", n1), ("n2", n2)):
            object.__setattr__(self, k, v)

    @cached_property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    def rotation_angle(self, u0: float, u1: float) -> float:
        """Angle through which the surfaces (and so the rule torch frame) turn on [u0, u1]."""
        return 0.0

    def evaluate(self, u):
        u = np.atleast_1d(np.asarray(u, dtype=float))
        t = (self.end - self.start) / self.length
        ones = np.ones((u.size, 1))
        return self.start + u[:, None] * t, ones * t, ones * self.n1, ones * self.n2

    def part(self, u0: float, u1: float) -> Line:
        """The segment from local arc length ``u0`` to ``u1`` (a seam cut where a third part
        fills its corner, weldcpp.cad)."""
        (a, b), _, _, _ = self.evaluate([u0, u1])
        return Line(a, b, self.n1, self.n2, self.contour)


@dataclass(frozen=True)
class Arc:
    """A circular arc about ``axis`` through ``center``, from ``start``, sweeping
    ``sweep`` radians (right-handed about ``axis``; negative turns the other way).

    ``n1``, ``n2`` are the normals at the start; they rotate with the arc (the surfaces
    are surfaces of revolution about the axis, e.g. a tube and a plate normal to it).
    """

    center: np.ndarray
    axis: np.ndarray
    start: np.ndarray
    sweep: float
    n1: np.ndarray
    n2: np.ndarray
    contour: bool = False

    def __post_init__(self):
        center, start = _point(self.center, "arc center"), _point(self.start, "arc start")
        axis = _unit(self.axis, "arc axis")
        radial = start - center
        if abs(float(radial @ axis)) > _PERP_TOL:
            raise SeamError(f"arc: start {start.tolist()} is not in the plane through center {center.tolist()} "
                            f"normal to the axis {axis.tolist()}")
        _unit(radial, "arc radius (start - center)")
        sweep = float(self.sweep)
        if not np.isfinite(sweep) or abs(sweep) < _TINY or abs(sweep) > 2 * np.pi + _TINY:
            raise SeamError(f"arc sweep: expected a non-zero angle of at most one turn, got {sweep} rad")
        n1, n2 = _unit(self.n1, "n1"), _unit(self.n2, "n2")
        for k, v in (("center", center), ("axis", axis), ("start", start), ("sweep", sweep), ("n1", n1), ("n2", n2)):
            object.__setattr__(self, k, v)
        _check_normals(self.evaluate(0.0)[1][0], n1, n2)

    @cached_property
    def radius(self) -> float:
        return float(np.linalg.norm(self.start - self.center))

    @cached_property
    def length(self) -> float:
        return self.radius * abs(self.sweep)

    def rotation_angle(self, u0: float, u1: float) -> float:
        return abs(u1 - u0) / self.radius

    def _rotations(self, u) -> Rotation:
        theta = np.sign(self.sweep) * u / self.radius
        return Rotation.from_rotvec(theta[:, None] * self.axis)

    @cached_property
    def _at_start(self) -> np.ndarray:
        """(4, 3): the radius, the travel direction and the normals at the start, which
        evaluate turns about the axis (a constant of the arc, computed once). Writeable:
        scipy's Rotation.apply takes no read-only buffer; nothing else sees it."""
        radial = self.start - self.center
        t0 = np.sign(self.sweep) * np.cross(self.axis, radial) / self.radius
        return np.stack([radial, t0, self.n1, self.n2])

    def evaluate(self, u):
        u = np.atleast_1d(np.asarray(u, dtype=float))
        R = self._rotations(u)
        radial, t0, n1, n2 = (R.apply(v) for v in self._at_start)
        return self.center + radial, t0, n1, n2

    def part(self, u0: float, u1: float) -> Arc:
        """The arc from local arc length ``u0`` to ``u1``, its normals those at ``u0``."""
        p, _, n1, n2 = self.evaluate([u0])
        return Arc(self.center, self.axis, p[0], np.sign(self.sweep) * (u1 - u0) / self.radius, n1[0], n2[0],
                   self.contour)


Segment = Union[Line, Arc]


@dataclass(frozen=True)
class Seam:
    """An ordered chain of segments, welded in one go."""

    name: str
    segments: tuple

    def __post_init__(self):
        segs = tuple(self.segments)
        if not segs:
            raise SeamError(f"seam {self.name!r}: no segments")
        for i in range(1, len(segs)):
            gap = np.linalg.norm(segs[i - 1].evaluate(segs[i - 1].length)[0][0] - segs[i].evaluate(0.0)[0][0])
            if gap > _GAP_TOL:
                raise SeamError(f"seam {self.name!r}: segment {i} does not start where segment {i - 1} ends "
                                f"(gap {gap:.3g} m)")
        object.__setattr__(self, "segments", segs)

    # Computed once (a frozen seam does not change); a path's sampling reads them per
    # segment and per sample. Read-only arrays: they are shared.
    @cached_property
    def lengths(self) -> np.ndarray:
        return _frozen(np.array([s.length for s in self.segments]))

    @cached_property
    def starts(self) -> np.ndarray:
        """Arc length at the start of each segment."""
        return _frozen(np.concatenate([[0.0], np.cumsum(self.lengths)[:-1]]))

    @cached_property
    def length(self) -> float:
        return float(self.lengths.sum())

    def at(self, s: float):
        """(point, travel, n1, n2) at arc length ``s`` along the chain, each (3,)."""
        k = min(int(np.searchsorted(self.starts, s, side="right")) - 1, len(self.segments) - 1)
        segment = self.segments[max(k, 0)]
        p, t, n1, n2 = segment.evaluate(min(max(s - self.starts[max(k, 0)], 0.0), segment.length))
        return p[0], t[0], n1[0], n2[0]

    def part(self, s0: float, s1: float, name: str | None = None) -> Seam:
        """The chain from arc length ``s0`` to ``s1`` (0 <= s0 < s1 <= length): the segments
        it covers, the first and last cut (weldcpp.cad cuts a seam where a third part fills
        its corner)."""
        if not 0.0 <= s0 < s1 <= self.length + _GAP_TOL:
            raise SeamError(f"seam {self.name!r}: no part [{s0}, {s1}] of a seam {self.length} m long")
        kept = []
        for seg, start in zip(self.segments, self.starts):
            u0, u1 = max(s0 - start, 0.0), min(s1 - start, seg.length)
            if u1 - u0 > _GAP_TOL:
                kept.append(seg if (u0 == 0.0 and u1 == seg.length) else seg.part(u0, u1))
        return Seam(self.name if name is None else name, tuple(kept))
