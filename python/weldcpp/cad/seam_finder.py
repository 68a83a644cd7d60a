"""Fillet seams found on a STEP assembly's B-rep (docs/cad.md, "Seams from the CAD").

A fillet weld runs where an edge of one part lies on a face of another at an inside corner.
For every pair of parts whose boxes touch, and every edge of the one (the *edge part*) that
lies on a face of the other (the *base part*), wholly or in part (OCCT's Boolean common of
the edge and the face gives the part that lies on it):

- each face of the edge part that meets the edge makes, with the base face, a free wedge
  of angle ``180 deg - angle(n_base, n_edge)`` between the outward normals; a wedge of
  30-150 deg is a candidate (a face lying on the base face makes 0 deg, a flush one 180);
- the base face must go on past the edge, on the free side (a plate's end flush with the
  other's edge is no corner);
- the travel direction is ``n_edge x n_base``, so that the seams of a right-handed corner
  all turn the same way (case 5's three seams, case 4's quarter arcs, as hand-written);
- surface 1 of the seam is the base part, surface 2 the edge part, each segment carrying
  both outward normals (weldcpp.seams);
- a line stays a line, a circle an arc (when both normals turn with it), any other curve a
  polyline within ``fit_m`` (0.05 mm) of it;
- pieces of one pair of parts that meet end to start with the same tangent (within 1 deg)
  are chained into one seam (a full circle split by its seam vertex, a line running on
  into an arc); a sharp corner ends a seam;
- ``accessible``: points 2 mm off the seam along the wedge's bisector, every 2 mm, are
  outside every part (the inside corner faces free space); where a third part fills the
  corner over a stretch (a gusset across an upright's foot), the seam is cut there
  (weldcpp.cad.corner_access); a corner filled all along is kept whole, inaccessible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.BRepAlgoAPI import BRepAlgoAPI_Common
from OCP.GCPnts import GCPnts_QuasiUniformDeflection
from OCP.GeomAbs import GeomAbs_Circle, GeomAbs_Line
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE

from ..seams import Arc, Line, Seam
from .corner_access import Occupancy, free_stretches, side
from .occ import bounding_box, faces_of_edges, on_face, outward_normal, point, sub_shapes
from .step_file import Part

MIN_ANGLE_DEG, MAX_ANGLE_DEG = 30.0, 150.0  # the inside dihedral angles of a fillet seam
MIN_LENGTH_M = 0.02  # shorter corners (a 10 mm plate's end, a snipe's edge) are no seams to weld alone
FIT_M = 5e-5  # a curve that is no line or circle: a polyline within 0.05 mm of it
# How far past the edge the base face must go on (the flush test).
_PAST_EDGE_M = 1e-4
_MATCH_M = 1e-6  # end points that are the same point (pieces chained, duplicates merged)
_G1_COS = math.cos(math.radians(1.0))  # tangent continuity of a chain


@dataclass(frozen=True)
class SeamCandidate:
    """A seam found on the CAD: ``seam`` (weldcpp.seams.Seam, surfaces base then edge
    part), the parts, its free wedge angle, whether that wedge faces free space, and
    ``side``, the unit bisector of the wedge at the seam's start."""

    id: str
    base_part: str
    edge_part: str
    seam: Seam
    kind: str  # "line", "arc", "circle", "polyline" or "chain" (segments of several kinds)
    angle_deg: float  # the mean over its length
    accessible: bool
    side: np.ndarray
    angle_range_deg: tuple = (0.0, 0.0)  # the least and the greatest, at the segments' middles

    @property
    def length(self) -> float:
        return self.seam.length

    @property
    def angle_text(self) -> str:
        """"90.0", or "90.0 (60-120)" for a corner whose angle changes along the seam."""
        lo, hi = self.angle_range_deg
        return f"{self.angle_deg:.1f}" if hi - lo < 0.5 else f"{self.angle_deg:.1f} ({lo:.0f}-{hi:.0f})"


@dataclass
class _Piece:
    """A part of an edge lying on a base face, with the edge part's face that makes the
    corner, as segments in the travel direction."""

    base: int
    edge: int
    segments: list
    angle_deg: float

    @property
    def start(self):
        return self.segments[0].evaluate(0.0)

    @property
    def end(self):
        return self.segments[-1].evaluate(self.segments[-1].length)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _perpendicular(n: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``n`` made exactly perpendicular to the travel ``t`` (a chord's normals: the surface's
    at the chord's middle, off the chord's direction by the chord's small turn)."""
    return _unit(n - (n @ t) * t)


def _normals(base_face, edge_face, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return outward_normal(base_face, p), outward_normal(edge_face, p)


def _line(curve: BRepAdaptor_Curve, u0: float, u1: float, base_face, edge_face) -> list:
    a, b = point(curve.Value(u0)), point(curve.Value(u1))
    n_base, n_edge = _normals(base_face, edge_face, (a + b) / 2)
    t = np.cross(n_edge, n_base)
    if t @ (b - a) < 0:
        a, b = b, a
    t = _unit(b - a)
    return [Line(a, b, _perpendicular(n_base, t), _perpendicular(n_edge, t))]


def _arc(curve: BRepAdaptor_Curve, u0: float, u1: float, base_face, edge_face) -> list | None:
    """The circle's piece as one Arc, when both normals turn with it about its axis (a
    surface of revolution about it, weldcpp.seams.Arc); None otherwise."""
    circle = curve.Circle()
    center = point(circle.Location())
    d = circle.Axis().Direction()
    axis = np.array([d.X(), d.Y(), d.Z()])
    a, b = point(curve.Value(u0)), point(curve.Value(u1))
    n_base, n_edge = _normals(base_face, edge_face, a)
    t = np.cross(n_edge, n_base)
    tangent = np.cross(axis, a - center)  # the circle's direction of increasing angle at a
    sweep = u1 - u0
    start, far_end = a, b
    if t @ tangent < 0:  # travel against the parameter: start from the other end
        start, far_end, sweep = b, a, -sweep
        n_base, n_edge = _normals(base_face, edge_face, b)
    try:
        arc = Arc(center, axis, start, sweep, n_base, n_edge)
    except ValueError:
        return None
    _, _, m1, m2 = arc.evaluate([arc.length / 2, arc.length])
    for k, q in enumerate((arc.evaluate(arc.length / 2)[0][0], far_end)):
        e_base, e_edge = _normals(base_face, edge_face, q)
        if np.linalg.norm(m1[k] - e_base) > 1e-6 or np.linalg.norm(m2[k] - e_edge) > 1e-6:
            return None
    return [arc]


def _polyline(curve: BRepAdaptor_Curve, u0: float, u1: float, base_face, edge_face, fit_m: float) -> list:
    sampler = GCPnts_QuasiUniformDeflection(curve, fit_m, u0, u1)
    if not sampler.IsDone() or sampler.NbPoints() < 2:
        raise ValueError("OpenCASCADE could not sample a seam curve")
    pts = np.array([point(sampler.Value(i)) for i in range(1, sampler.NbPoints() + 1)])
    n_base, n_edge = _normals(base_face, edge_face, pts[0])
    if np.cross(n_edge, n_base) @ (pts[1] - pts[0]) < 0:
        pts = pts[::-1]
    segments = []
    for a, b in zip(pts[:-1], pts[1:]):
        if np.linalg.norm(b - a) < _MATCH_M:
            continue
        t = _unit(b - a)
        n_base, n_edge = _normals(base_face, edge_face, (a + b) / 2)
        segments.append(Line(a, b, _perpendicular(n_base, t), _perpendicular(n_edge, t)))
    return segments


def _segments(piece_edge, base_face, edge_face, fit_m: float) -> list:
    curve = BRepAdaptor_Curve(piece_edge)
    u0, u1 = curve.FirstParameter(), curve.LastParameter()
    kind = curve.GetType()
    if kind == GeomAbs_Line:
        return _line(curve, u0, u1, base_face, edge_face)
    if kind == GeomAbs_Circle:
        arc = _arc(curve, u0, u1, base_face, edge_face)
        if arc is not None:
            return arc
    return _polyline(curve, u0, u1, base_face, edge_face, fit_m)


def _wedge_angle(n_base: np.ndarray, n_edge: np.ndarray) -> float:
    n_base, n_edge = np.reshape(n_base, 3), np.reshape(n_edge, 3)
    return 180.0 - math.degrees(math.acos(max(-1.0, min(1.0, float(n_base @ n_edge)))))


def _pieces_on(base_idx, edge_idx, base_solid, edge_solid, fit_m) -> list[_Piece]:
    """Every corner an edge of ``edge_solid`` makes on a face of ``base_solid``."""
    base_faces = [(f, bounding_box(f)) for f in sub_shapes(base_solid, TopAbs_FACE)]
    base_box = bounding_box(base_solid)
    edges, edge_faces = faces_of_edges(edge_solid)
    found = []
    for edge, faces in zip(edges, edge_faces):
        edge_box = bounding_box(edge)
        if base_box.IsOut(edge_box):
            continue
        for base_face, face_box in base_faces:
            if face_box.IsOut(edge_box):
                continue
            common = BRepAlgoAPI_Common(edge, base_face)
            if not common.IsDone():
                continue
            for piece_edge in sub_shapes(common.Shape(), TopAbs_EDGE):
                curve = BRepAdaptor_Curve(piece_edge)
                u0, u1 = curve.FirstParameter(), curve.LastParameter()
                mid = point(curve.Value((u0 + u1) / 2))
                if np.linalg.norm(point(curve.Value(u0)) - point(curve.Value(u1))) < _MATCH_M \
                        and curve.GetType() == GeomAbs_Line:
                    continue  # a point: the edge only touches the face
                for edge_face in faces:
                    n_base, n_edge = _normals(base_face, edge_face, mid)
                    angle = _wedge_angle(n_base, n_edge)
                    if not MIN_ANGLE_DEG <= angle <= MAX_ANGLE_DEG:
                        continue
                    # The flush test: the base face goes on past the edge on the free side.
                    along = n_edge - (n_edge @ n_base) * n_base
                    if not on_face(base_face, mid + _PAST_EDGE_M * _unit(along)):
                        continue
                    segments = _segments(piece_edge, base_face, edge_face, fit_m)
                    if segments:
                        found.append(_Piece(base_idx, edge_idx, segments, angle))
    return found


def _chained(pieces: list[_Piece]) -> list[list[_Piece]]:
    """Pieces of the same two parts joined end to start with the same tangent."""
    chains = [[p] for p in pieces]
    merged = True
    while merged:
        merged = False
        for i, a in enumerate(chains):
            for j, b in enumerate(chains):
                if i == j or (a[-1].base, a[-1].edge) != (b[0].base, b[0].edge):
                    continue
                pa, ta = a[-1].end[0][0], a[-1].end[1][0]
                pb, tb = b[0].start[0][0], b[0].start[1][0]
                if np.linalg.norm(pa - pb) < _MATCH_M and ta @ tb > _G1_COS and a[0] is not b[-1]:
                    chains[i] = a + b
                    del chains[j]
                    merged = True
                    break
            if merged:
                break
    return chains


def _same(a: list[_Piece], b: list[_Piece]) -> bool:
    return (a[0].base, a[0].edge) == (b[0].base, b[0].edge) \
        and np.linalg.norm(a[0].start[0][0] - b[0].start[0][0]) < _MATCH_M \
        and np.linalg.norm(a[-1].end[0][0] - b[-1].end[0][0]) < _MATCH_M \
        and np.linalg.norm(a[0].start[2][0] - b[0].start[2][0]) < 1e-6 \
        and np.linalg.norm(a[0].start[3][0] - b[0].start[3][0]) < 1e-6


def _kind(segments: list) -> str:
    kinds = {type(s) for s in segments}
    if kinds == {Line}:
        return "line" if len(segments) == 1 else "polyline"
    if kinds == {Arc} and len(segments) == 1:
        return "circle" if abs(abs(segments[0].sweep) - 2 * math.pi) < 1e-9 else "arc"
    if kinds == {Arc} and abs(sum(abs(s.sweep) for s in segments) - 2 * math.pi) < 1e-9:
        return "circle"
    return "chain"


def find_seams(parts: list[Part], min_length_m: float = MIN_LENGTH_M, fit_m: float = FIT_M,
               every_pair: bool = False) -> list[SeamCandidate]:
    """The candidate fillet seams between the parts (module docstring), in the order of the
    parts, those shorter than ``min_length_m`` left out. Only pairs of parts whose bounding
    boxes touch are searched; ``every_pair`` searches them all (the benchmark's baseline,
    benchmarks/bench_cad.py: the same seams, slower)."""
    boxes = [bounding_box(p.solid) for p in parts]
    pieces: list[_Piece] = []
    for i, base in enumerate(parts):
        for j, edge in enumerate(parts):
            if i != j and (every_pair or not boxes[i].IsOut(boxes[j])):
                pieces += _pieces_on(i, j, base.solid, edge.solid, fit_m)
    chains: list[list[_Piece]] = []
    for chain in _chained(pieces):
        if not any(_same(chain, c) for c in chains):
            chains.append(chain)
    occupancy = Occupancy(parts)
    out = []
    for chain in sorted(chains, key=lambda c: (c[0].base, c[0].edge)):
        whole = Seam("whole", tuple(s for p in chain for s in p.segments))
        stretches = free_stretches(whole, occupancy)
        if not stretches:  # a third part fills the corner all along: kept whole, inaccessible
            pieces_of = [(whole, False)]
        elif len(stretches) == 1 and stretches[0] == (0.0, whole.length):
            pieces_of = [(whole, True)]
        else:  # cut where a third part fills the corner (a gusset at an upright's foot)
            pieces_of = [(whole.part(a, b), True) for a, b in stretches if b - a > _MATCH_M]
        for seam, accessible in pieces_of:
            if seam.length < min_length_m:
                continue
            name = f"S{len(out) + 1}"
            angles = [_wedge_angle(*seg.evaluate(seg.length / 2)[2:4]) for seg in seam.segments]
            mean = float(np.average(angles, weights=seam.lengths))
            out.append(SeamCandidate(name, parts[chain[0].base].name, parts[chain[0].edge].name,
                                     Seam(name, seam.segments), _kind(list(seam.segments)), mean, accessible,
                                     side(seam, 0.0), (min(angles), max(angles))))
    return out
