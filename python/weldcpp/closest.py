"""The closest achievable welding parameters (spec/welding.md, last paragraphs): where the
defaults make a seam infeasible, the parameters nearest to them, within the case's ranges
(drag, tilt, speed, corner transition, end transition, camera option), that make it
feasible for some posture."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .end_transition import contour_arcs
from .evaluation import RULE_BITS, EvaluationResult, bundled_robot, case_of, evaluate, rank_key, starts_feasible

KEPT = ("front", "behind")
# The free spin costs 5-18 fixed spins per evaluation (benchmarks/bench_free_spin.txt): by
# default its tier tries the default tilt, drag and transition only (free_grid=True searches
# them on a 5 degree grid).
FREE_STEP_DEG = 5.0
# Corner transition lengths tried (m), when the seam has a corner (spec/welding.md: the
# length is a parameter in [0.02, 0.20]; the closest-feasible search may shorten it).
TRANSITION_STEP_M = 0.03
# End transition lengths tried (m), when the seam has a contour arc (spec/welding.md
# "contour": varied over [0, 0.20] like the corner transition): 0.20 to 0 by this step,
# both the spread turn and the arc's own rule frames among them.
END_TRANSITION_STEP_M = 0.05


@dataclass(frozen=True)
class ClosestParameters:
    """The nearest welding parameters (within the case's ranges) that make a seam feasible
    for some posture, how far they are from the defaults, and the evaluation there."""

    camera: str
    tilt_deg: float
    drag_deg: float
    speed_cm_min: float
    corner_transition_m: float
    end_transition_m: float
    changed: tuple[str, ...]
    distance: float
    result: EvaluationResult

    @property
    def feasible_postures(self) -> list[str]:
        """The labels of the postures that weld the whole seam with these parameters."""
        return [p.label for p in self.result.postures if p.feasible]


def _grid(r, x0: float, step: float) -> list[float]:
    n = round((r.max - r.min) / step) + 1
    return sorted({float(np.clip(x0 + k * step, r.min, r.max)) for k in range(-n, n + 1)})


def candidates(case, seam: str, camera: str = "front", *, step_deg: float = 2.5, cameras=None,
               free_grid: bool = False):
    """The parameter sets in the order they are tried: (tier, distance, camera, tilt, drag,
    transition, end transition). Tier 0 keeps the camera in line (front, behind; the
    requested one first), tier 1 is the free spin (spec/welding.md, "the camera kept where it can be"), at the
    defaults only unless ``free_grid`` (then on a grid of FREE_STEP_DEG). The
    distance is |d drag| / range + |d tilt| / range + |d transition| / range + |d end
    transition| / range; the transition length is searched only where the seam has a
    corner, the end transition's only where it has a contour arc (elsewhere they change
    nothing)."""
    c = case_of(case)
    w = c.welding
    options = tuple(dict.fromkeys(cameras or (camera, *KEPT, "free")))
    span = lambda r: max(r.max - r.min, 1e-9)
    x0 = {"tilt_deg": w.tilt_deg.default, "drag_deg": w.drag_deg.default,
          "corner_transition_m": w.corner_transition_m.default, "end_transition_m": w.end_transition_m.default}
    corners = bool(c.path(seam, camera="front").transitions)
    contour = bool(contour_arcs(c.seam(seam)))
    out = []
    for cam in options:
        tier = 1 if cam == "free" else 0
        step = max(step_deg, FREE_STEP_DEG) if tier else step_deg
        search = not tier or free_grid
        tilts = _grid(w.tilt_deg, x0["tilt_deg"], step) if search else [x0["tilt_deg"]]
        drags = _grid(w.drag_deg, x0["drag_deg"], step) if search else [x0["drag_deg"]]
        trans = (_grid(w.corner_transition_m, x0["corner_transition_m"], TRANSITION_STEP_M) if corners and search
                 else [x0["corner_transition_m"]])
        ends = (_grid(w.end_transition_m, x0["end_transition_m"], END_TRANSITION_STEP_M) if contour and search
                else [x0["end_transition_m"]])
        for t, d, tr, e in itertools.product(tilts, drags, trans, ends):
            dist = (abs(d - x0["drag_deg"]) / span(w.drag_deg) + abs(t - x0["tilt_deg"]) / span(w.tilt_deg)
                    + abs(tr - x0["corner_transition_m"]) / span(w.corner_transition_m)
                    + abs(e - x0["end_transition_m"]) / span(w.end_transition_m))
            out.append((tier, dist, cam, t, d, tr, e))
    return sorted(out, key=lambda x: (x[0], x[1], options.index(x[2]), x[3], x[4], -x[5], -x[6]))


def closest_feasible(case, robot: str = "ur_like", base: str = "A", seam: str = "1", camera: str = "front",
                     *, step_deg: float = 2.5, cameras: tuple[str, ...] | None = None, collisions: bool = True,
                     spin_step_deg: float = 10.0, threads: int = 0, base_pose=None,
                     free_grid: bool = False) -> ClosestParameters | None:
    """Search the allowed ranges (spec/welding.md: drag -10..+15 deg, tilt 40..50 deg, speed
    15..90 cm/min, corner transition 0.02..0.20 m, end transition 0..0.20 m, camera front /
    behind / free) for the parameters nearest to the defaults that make the seam feasible for some posture, or
    None. Candidates are tried in the order of :func:`candidates`, coarse to fine (below).
    Joint speeds scale
    linearly with travel speed along a fixed path, so the speed is not searched but
    computed: the fastest speed, not above the default, whose joint speeds stay under the
    limits (the free spin then minimises the peak speed ratio, as for criterion 3). Each
    candidate is screened (``whole_seam``) before it is evaluated in full."""
    c = case_of(case)
    w = c.welding
    limits = bundled_robot(robot, "contact_tip").speed_limits
    v0, span_v = w.speed_cm_min.default, max(w.speed_cm_min.max - w.speed_cm_min.min, 1e-9)
    defaults = {"camera": camera, "tilt_deg": w.tilt_deg.default, "drag_deg": w.drag_deg.default,
                "corner_transition_m": w.corner_transition_m.default,
                "end_transition_m": w.end_transition_m.default, "speed_cm_min": v0}
    others = ~np.uint8(RULE_BITS["speed"])
    kw = {"collisions": collisions, "spin_step_deg": spin_step_deg, "threads": threads, "base_pose": base_pose,
          "spin_objective": "lowest_speed_ratio"}

    tried: dict = {}
    # The first sample's pose, and so starts_feasible, does not depend on the end transition
    # when no end transition reaches it: windows are centred on their contour arc's middle
    # and grow with end_transition_m, so the longest allowed one decides for all of them.
    # Then the candidates that differ only in it share one first-sample check (case 3's
    # search tried each of 5 end transitions on the same first pose).
    first_apart = not contour_arcs(c.seam(seam)) or all(
        w0 > 0 for w0, _ in c.path(seam, camera=camera, end_transition_m=w.end_transition_m.max).end_transitions)
    starts: dict = {}

    def starts_ok(cam, overrides) -> bool:
        key = (cam, *(v for k, v in overrides.items() if not (first_apart and k == "end_transition_m")))
        if key not in starts:
            starts[key] = starts_feasible(c, robot, base, seam, cam, **overrides, **kw)
        return starts[key]

    def attempt(candidate) -> ClosestParameters | None:
        if candidate not in tried:
            tried[candidate] = evaluate_candidate(candidate)
        return tried[candidate]

    def evaluate_candidate(candidate) -> ClosestParameters | None:
        _, dist, cam, tilt, drag, trans, end = candidate
        # Screened first (each posture checked up to its first failure, verdicts only: no
        # exact pair distances or dynamic torques, the rules as usual), evaluated in full
        # where a posture welds the whole seam. Before the screen, its first sample alone
        # (starts_feasible, a necessary condition): most candidates fail there.
        overrides = {"tilt_deg": tilt, "drag_deg": drag, "corner_transition_m": trans, "end_transition_m": end}
        if not starts_ok(cam, overrides):
            return None
        res = evaluate(c, robot, base, seam, cam, whole_seam=True, verdicts_only=True, **overrides, **kw)
        if not any(not (p.rules & others).any() for p in res.postures):
            return None
        res = evaluate(c, robot, base, seam, cam, **overrides, **kw)
        for p in sorted(res.postures, key=rank_key):
            if (p.rules & others).any():
                continue
            ratio = float(np.max(np.abs(p.qd) / limits))
            # The fastest speed strictly under the limits, not above the default.
            speed = v0 if ratio < 1 else v0 / ratio * (1 - 1e-9)
            if speed < w.speed_cm_min.min:
                continue
            values = {"camera": cam, **overrides, "speed_cm_min": speed}
            changed = tuple(k for k in defaults if values[k] != defaults[k])
            if speed != v0:
                res = evaluate(c, robot, base, seam, cam, **overrides, speed_cm_min=speed, **kw)
            return ClosestParameters(cam, tilt, drag, speed, trans, end, changed, dist + abs(speed - v0) / span_v, res)
        return None

    fine = candidates(c, seam, camera, step_deg=step_deg, cameras=cameras, free_grid=free_grid)
    coarse = set(candidates(c, seam, camera, step_deg=2 * step_deg, cameras=cameras, free_grid=free_grid))
    for tier in (0, 1):
        # Coarse to fine: the grid of twice the step (a subset of the fine grid) first; once
        # a candidate of it works, the fine candidates before it, in order, give exactly
        # the fine grid's nearest. Where no coarse candidate works the search stops: a
        # feasible region narrower than two steps is missed (it saves ~3/4 of the
        # evaluations of a seam that nothing welds).
        mine = [x for x in fine if x[0] == tier]
        hit = next((i for i, x in enumerate(mine) if x in coarse and attempt(x)), None)
        if hit is not None:
            return next(r for r in map(attempt, mine[:hit + 1]) if r is not None)
    return None


__all__ = ["ClosestParameters", "candidates", "closest_feasible"]
