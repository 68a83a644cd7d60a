"""Where a sensitivity analysis evaluates (spec/uncertainty.md "The analysis"): the points
of one case's box for each method, as dicts of factor values.

- ``oat``: the nominal point, then each factor at ``OAT_LEVELS`` values evenly across its
  range with the others nominal;
- ``morris``: SALib's Morris trajectories (``samples`` of them, 4 levels);
- ``sobol``: SALib's Saltelli-Sobol' design of ``samples`` base points (a power of 2),
  first and total orders.
Values are rounded to 1e-9 so that a point, its task key and the file it gives are the same
in every run."""

from __future__ import annotations

import warnings

import numpy as np

from .box import Factor, SensitivityError

METHODS = ("oat", "morris", "sobol")
OAT_LEVELS = 5
MORRIS_LEVELS = 4
DEFAULT_SAMPLES = {"oat": OAT_LEVELS, "morris": 10, "sobol": 32}
MAX_POINTS = 100_000  # a design beyond this is a typo, not a study


def problem(factors: list[Factor]) -> dict:
    """SALib's problem of the factors."""
    return {"num_vars": len(factors), "names": [f.name for f in factors],
            "bounds": [[f.low, f.high] for f in factors]}


def _rounded(point: dict) -> dict:
    return {k: round(float(v), 9) + 0.0 for k, v in point.items()}


def nominal_point(factors: list[Factor]) -> dict:
    """Every factor at its nominal value."""
    return _rounded({f.name: f.nominal for f in factors})


def oat_points(factors: list[Factor]) -> list[dict]:
    nominal = nominal_point(factors)
    out = [nominal]
    for f in factors:
        for v in np.linspace(f.low, f.high, OAT_LEVELS):
            out.append(_rounded({**nominal, f.name: v}))
    return out


def salib_matrix(method: str, factors: list[Factor], samples: int, seed: int) -> np.ndarray:
    """SALib's sample matrix (rows: points, columns: factors) of ``method``."""
    with warnings.catch_warnings():  # SALib warns about sizes it then handles
        warnings.simplefilter("ignore")
        if method == "morris":
            from SALib.sample import morris

            return morris.sample(problem(factors), samples, num_levels=MORRIS_LEVELS, seed=seed)
        from SALib.sample import sobol

        return sobol.sample(problem(factors), samples, calc_second_order=False, seed=seed)


def points(method: str, factors: list[Factor], samples: int | None = None, seed: int = 0) -> list[dict]:
    """The points of ``method`` in the box of ``factors``; SensitivityError for a bad method
    or sample count."""
    if method not in METHODS:
        raise SensitivityError(f"unknown method {method!r}; methods: {', '.join(METHODS)}")
    if not factors:
        raise SensitivityError("no parameters to vary")
    if method == "oat":
        return oat_points(factors)
    samples = DEFAULT_SAMPLES[method] if samples is None else samples
    if method == "sobol" and (samples < 2 or samples & (samples - 1)):
        raise SensitivityError(f"--samples: Sobol needs a power of 2 base points (e.g. 16, 32), got {samples}")
    if method == "morris" and samples < 2:
        raise SensitivityError(f"--samples: Morris needs at least 2 trajectories, got {samples}")
    size = samples * (len(factors) + (1 if method == "morris" else 2))
    if size > MAX_POINTS:
        raise SensitivityError(f"--samples {samples}: {size} points per case and robot exceed the cap of {MAX_POINTS}")
    names = [f.name for f in factors]
    return [_rounded(dict(zip(names, row))) for row in salib_matrix(method, factors, samples, seed)]


__all__ = ["DEFAULT_SAMPLES", "METHODS", "OAT_LEVELS", "nominal_point", "oat_points", "points", "problem", "salib_matrix"]
