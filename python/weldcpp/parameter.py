"""An uncertain parameter (docs/sensitivity.md "Uncertain parameters"), whether a case
file declares it (weldcpp.case_expressions) or a robot group (weldcpp.robot_uncertainty)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Parameter:
    """A declared parameter: its nominal value, its range [low, high] and why it is uncertain."""

    name: str
    nominal: float
    low: float
    high: float
    reason: str


__all__ = ["Parameter"]
