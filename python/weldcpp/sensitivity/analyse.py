"""What the evaluations of one case say (spec/uncertainty.md "The analysis" and "What a
verdict then says"), for any number of robots compared with a reference robot:

- the winners at each point (the robots of the highest criterion value; none where no robot
  welds anything), at nominal, and each robot's share of the points it wins;
- one-at-a-time: per factor, each robot's criterion at each value, the winners there, and
  the smallest change from nominal that flips the winners (on the grid of values);
- Morris (mu*, sigma) and Sobol (first and total orders) through SALib, of each robot's
  criterion and of each robot's margin over the reference.

The margin is ``(v - v_ref) / max(v, v_ref)`` (0 when neither welds anything): the
criterion ratio minus one where the robot is behind, bounded where the reference welds
nothing, so that SALib's estimators see no infinity. The tornado plot shows its swing."""

from __future__ import annotations

import warnings

import numpy as np

from ..rounding import round_float
from ..study import relative_pct
from .box import Factor
from .design import MORRIS_LEVELS, nominal_point, problem


def margin(v: float, ref: float) -> float:
    """The bounded relative margin of a criterion value over the reference's (module docstring)."""
    top = max(v, ref)
    return 0.0 if top <= 0 else (v - ref) / top


def winners(values: dict[str, float]) -> list[str]:
    top = max(values.values())
    return sorted(r for r, v in values.items() if v == top) if top > 0 else []


def _share(all_winners: list[list[str]], robots: list[str]) -> dict[str, float]:
    n = len(all_winners)
    out = {r: round_float(sum(r in w for w in all_winners) / n) for r in robots}
    out["none"] = round_float(sum(not w for w in all_winners) / n)
    return out


def _oat(factors: list[Factor], points: list[dict], values: list[dict], robots: list[str], reference: str,
         nominal_winners: list[str]) -> tuple:
    at = {tuple(sorted(p.items())): v for p, v in zip(points, values)}
    nominal = nominal_point(factors)
    rows, flip = [], None
    for f in factors:
        xs = sorted({p[f.name] for p in points if all(p[g.name] == nominal[g.name] for g in factors if g is not f)})
        vals = [at[tuple(sorted({**nominal, f.name: x}.items()))] for x in xs]
        row = {"parameter": f.name, "scope": f.scope, "values": [round_float(x) for x in xs],
               "criterion": {r: [round_float(v[r]) for v in vals] for r in robots},
               "relative_pct": {r: [relative_pct(v[r], v[reference]) for v in vals] for r in robots if r != reference},
               "margin": {r: [round_float(margin(v[r], v[reference])) for v in vals] for r in robots if r != reference},
               "winners": [winners(v) for v in vals]}
        rows.append(row)
        span = f.high - f.low
        for x, v in zip(xs, vals):
            if winners(v) != nominal_winners:
                change = abs(x - f.nominal) / span if span > 0 else 0.0
                if flip is None or change < flip["change_of_range"]:
                    flip = {"parameter": f.name, "value": round_float(x), "nominal": round_float(f.nominal),
                            "change_of_range": round_float(change), "winners": winners(v)}
    return rows, flip


def _indices(method: str, factors: list[Factor], matrix: np.ndarray, y: np.ndarray, seed: int) -> dict:
    names = [f.name for f in factors]
    if np.ptp(y) == 0:  # a constant output: no parameter has any influence
        zero = {"morris": {"mu_star": 0.0, "sigma": 0.0, "mu_star_conf": 0.0},
                "sobol": {"S1": 0.0, "S1_conf": 0.0, "ST": 0.0, "ST_conf": 0.0}}[method]
        return {n: dict(zero) for n in names}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if method == "morris":
            from SALib.analyze import morris

            res = morris.analyze(problem(factors), matrix, y, num_levels=MORRIS_LEVELS, seed=seed)
            keys = ("mu_star", "sigma", "mu_star_conf")
        else:
            from SALib.analyze import sobol

            res = sobol.analyze(problem(factors), y, calc_second_order=False, seed=seed)
            keys = ("S1", "S1_conf", "ST", "ST_conf")
    return {n: {k: round_float(res[k][i]) for k in keys} for i, n in enumerate(names)}


def analyse(case_id: str, criterion: str, unit: str, method: str, factors: list[Factor], points: list[dict],
            values: list[dict], nominal_values: dict, robots: list[str], reference: str, seed: int = 0) -> dict:
    """The case's entry of sensitivity.json (module docstring). ``values[i]``: robot ->
    criterion value at ``points[i]``; ``nominal_values`` at the nominal point."""
    all_winners = [winners(v) for v in values]
    out = {"case": case_id, "criterion": criterion, "unit": unit, "method": method, "reference": reference,
           "parameters": [f.as_json() for f in factors], "points": len(points),
           "share": _share(all_winners, robots)}
    nominal_winners = winners(nominal_values)
    out["nominal"] = {"values": {r: round_float(nominal_values[r]) for r in robots}, "winners": nominal_winners,
                      "relative_pct": {r: relative_pct(nominal_values[r], nominal_values[reference])
                                       for r in robots if r != reference}}
    if method == "oat":
        rows, flip = _oat(factors, points, values, robots, reference, nominal_winners)
        out.update(oat=rows, flip=flip)
    else:
        matrix = np.array([[p[f.name] for f in factors] for p in points])
        outputs = {f"criterion:{r}": [v[r] for v in values] for r in robots}
        outputs.update({f"margin:{r}": [margin(v[r], v[reference]) for v in values] for r in robots if r != reference})
        out[method] = {k: _indices(method, factors, matrix, np.array(y, dtype=float), seed) for k, y in outputs.items()}
    return out


__all__ = ["analyse", "margin", "winners"]
