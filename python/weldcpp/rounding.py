"""How the study's outputs round their floats (study.json, the placement records): to
DIGITS decimals, so that the files read well and diff cleanly, and JSON-safe."""

from __future__ import annotations

import math

DIGITS = 6


def round_float(x) -> float | None:
    """``x`` rounded to DIGITS decimals; None for None and for NaN or infinity (JSON has
    neither)."""
    if x is None:
        return None
    x = float(x)
    if not math.isfinite(x):
        return None  # JSON has no NaN or infinity
    return round(x, DIGITS) + 0.0  # + 0.0 turns -0.0 into 0.0


__all__ = ["DIGITS", "round_float"]
