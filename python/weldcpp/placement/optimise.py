"""The optimum on the whole mount face (spec/placement.md "The three figures", 3): CMA-ES
(the ``cma`` package) over the placement (u, v), seeded at the best grid point.

The criterion is piecewise constant in the placement (counts, a feasible interval
sampled every 2 mm), so CMA-ES is used as it is meant for rugged landscapes: a fixed
seed, a small population, a budget of evaluations; the best placement it ever evaluates
is kept (the seed among them, so the optimum is never below the best grid point)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# A budget that lets CMA-ES run ~8 generations of 8 around a seed (each generation's
# placements go out as one round of tasks).
BUDGET = 64
POPSIZE = 8
SEED = 20261216
# Placements are rounded to 1 micrometre (and 1e-4 deg) so that their task keys are stable.
ROUND = 6


@dataclass
class Optimum:
    """The best placement found, its criterion and how many placements were evaluated."""

    u: float
    v: float
    value: float
    evaluations: int
    generations: int


def search_bounds(mount, seam_points: np.ndarray, reach_m: float) -> tuple[tuple, tuple]:
    """The optimiser's box in (u, v): the mount face (weldcpp.placement.mount.Mount's
    bounds), within ``reach_m`` of the seam (a base farther from every seam point than the
    arm reaches welds nothing). Around a tube the whole turn is searched."""
    (u0, u1), (v0, v1) = mount.u_bounds, mount.v_bounds
    rel = seam_points - mount.base_pose[:3, 3]
    if mount.kind == "plane":
        su, sv = rel @ mount.base_pose[:3, 0], rel @ mount.base_pose[:3, 1]
        u0, u1 = max(u0, su.min() - reach_m), min(u1, su.max() + reach_m)
        v0, v1 = max(v0, sv.min() - reach_m), min(v1, sv.max() + reach_m)
    else:
        sa = rel @ mount.axis
        u0, u1 = max(u0, sa.min() - reach_m), min(u1, sa.max() + reach_m)
    return (float(u0), float(u1)), (float(v0), float(v1))


def cma_optimum(values_at, seed_uv: tuple[float, float], seed_value: float, bounds: tuple, steps: tuple,
                budget: int = BUDGET, centre=(0.0, 0.0)) -> Optimum:
    """Maximise the criterion with CMA-ES: ``values_at(list of (u, v))`` returns their
    criteria (one round of tasks); ``steps`` (the grid steps in u and v) scale the search
    so that its initial spread is one grid step. Ties keep the placement nearest ``centre``
    (the paper's base: no needless move)."""
    import cma

    scale = np.asarray(steps, float)
    lo = np.array([bounds[0][0], bounds[1][0]]) / scale
    hi = np.array([bounds[0][1], bounds[1][1]]) / scale
    x0 = np.clip(np.asarray(seed_uv, float) / scale, lo, hi)
    opts = {"bounds": [lo.tolist(), hi.tolist()], "seed": SEED, "popsize": POPSIZE, "maxfevals": budget,
            "verbose": -9, "tolflatfitness": 3}
    es = cma.CMAEvolutionStrategy(x0.tolist(), 1.0, opts)

    def dist(uv):
        return float(np.hypot((uv[0] - centre[0]) / scale[0], (uv[1] - centre[1]) / scale[1]))

    best = (float(seed_value), -dist(seed_uv), tuple(map(float, seed_uv)))
    evaluations = generations = 0
    while not es.stop() and evaluations + POPSIZE <= budget:
        X = es.ask()
        uv = [tuple(round(float(a), ROUND) for a in x * scale) for x in X]
        vals = values_at(uv)
        evaluations += len(uv)
        generations += 1
        es.tell(X, [-v for v in vals])
        for p, val in zip(uv, vals):
            best = max(best, (float(val), -dist(p), p))
    value, _, (u, v) = best
    return Optimum(u, v, value, evaluations, generations)


__all__ = ["BUDGET", "Optimum", "cma_optimum", "search_bounds"]
