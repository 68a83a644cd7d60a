"""The neighbourhood figures (spec/placement.md "The three figures", 2): the grid of
placements around the paper's base, the criterion of a placement from its tasks, the
median and 10th-90th percentiles, a robot's share against the reference and fragility."""

from __future__ import annotations

import numpy as np

from ..study.plan import SINGLE_SEAM

# spec/placement.md: +-0.2 m every 0.05 m (81 placements); on a tube +-0.2 m along and
# +-30 deg around, with as many steps around as along.
SPAN_M, STEP_M, AROUND_DEG = 0.2, 0.05, 30.0
# spec/placement.md: values within 1e-9 are a tie; fragile past a 25 % change.
TIE = 1e-9
FRAGILE_REL = 0.25
# issue 16: the most placements one grid may have, checked before any array is made. The
# spec's grid has 81; 100,000 is about an hour of tasks per robot on two cores (about
# 5,000 placements a minute, benchmarks/bench_placement.txt). `place --grid-step 1e-9`
# asked for 4e8 x 4e8 placements and was killed for want of memory.
MAX_GRID_CELLS = 100_000


def axes(kind: str, span_m: float = SPAN_M, step_m: float = STEP_M, around_deg: float = AROUND_DEG):
    """The grid's u and v values: offsets in m, or (tube) along in m and around in deg."""
    if not (span_m >= 0 and step_m > 0):
        raise ValueError(f"--span-m must be >= 0 and --grid-step > 0 (got {span_m} and {step_m})")
    half = span_m / step_m  # inf when the step underflows the ratio
    side = 2 * round(half) + 1 if half <= 1e15 else None  # None: too many to count (and to round, if inf)
    if side is None or side * side > MAX_GRID_CELLS:
        size = f"{side:,} x {side:,}" if side else "more than 1e15 x 1e15"
        raise ValueError(f"--span-m {span_m:g} and --grid-step {step_m:g} give {size} placements, above the limit "
                         f"of {MAX_GRID_CELLS:,}; use a larger --grid-step or a smaller --span-m")
    n = round(half)
    u = np.round(np.arange(-n, n + 1) * step_m, 9)
    if kind == "tube":
        v = np.round(np.linspace(-around_deg, around_deg, 2 * n + 1), 9) if n else np.zeros(1)
        return u, v
    return u, u.copy()


def placement_value(criterion: str, results: dict) -> tuple[float, str | None]:
    """The case criterion at one placement from its task results {(seam, camera): result}
    (the study's aggregation, weldcpp.study.aggregate): criteria 1-3 the best task; 4 the
    seams welded by some posture with some camera; 5 the feasible postures per seam (over
    the cameras) summed. The reason is "base" when the placement itself is infeasible."""
    if any(r["reason"] == "base" for r in results.values()):
        return 0.0, "base"
    if criterion in SINGLE_SEAM:
        return max((r["value"] for r in results.values()), default=0.0), None
    seams = sorted({s for s, _ in results})
    labels = {s: set().union(*(set(r["feasible_postures"]) for (t, _), r in results.items() if t == s))
              for s in seams}
    if criterion == "feasible_quarters":
        return float(sum(1 for s in seams if labels[s])), None
    return float(sum(len(x) for x in labels.values())), None


def fragile_cells(values: np.ndarray) -> np.ndarray:
    """True where a single grid step (in u or v) changes the criterion by more than 25 % of
    the cell's value (so also from > 0 to 0, and from 0 to anything)."""
    out = np.zeros(values.shape, bool)
    for axis in (0, 1):
        for shift in (-1, 1):
            other = np.roll(values, shift, axis)
            valid = np.ones(values.shape, bool)
            idx = [slice(None)] * 2
            idx[axis] = 0 if shift == 1 else -1
            valid[tuple(idx)] = False  # np.roll wraps round: the edge has no neighbour there
            out |= valid & (np.abs(other - values) > FRAGILE_REL * np.abs(values) + TIE)
    return out


def verdict(robot: float, reference: float) -> str:
    """A robot against the reference (the paper's: the UR-like against the PUMA-like):
    "win", "tie" or "loss" (spec/placement.md)."""
    if abs(robot - reference) <= TIE:
        return "tie"
    return "win" if robot > reference else "loss"


def share(robot: np.ndarray, reference: np.ndarray) -> dict:
    """The share of the placements where the robot wins, ties or loses against the reference."""
    v = [verdict(a, b) for a, b in zip(np.ravel(robot), np.ravel(reference))]
    return {k: v.count(k) / len(v) for k in ("win", "tie", "loss")}


def summary(values: np.ndarray, centre: tuple[int, int]) -> dict:
    """Median, 10th and 90th percentiles of the grid, the value at the paper's base and
    whether it is fragile."""
    return {"at_base": float(values[centre]), "median": float(np.median(values)),
            "p10": float(np.percentile(values, 10)), "p90": float(np.percentile(values, 90)),
            "fragile": bool(fragile_cells(values)[centre])}


__all__ = ["AROUND_DEG", "MAX_GRID_CELLS", "SPAN_M", "STEP_M", "axes", "fragile_cells", "placement_value", "share", "summary",
           "verdict"]
