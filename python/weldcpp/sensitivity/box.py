"""The uncertainty box of a case (spec/uncertainty.md "Uncertain parameters"): the robot
model's parameters (weldcpp.robot_uncertainty, the same names for every robot) and the
case's own (its file's ``parameters:`` block), each a :class:`Factor` with its nominal
value and range."""

from __future__ import annotations

from dataclasses import dataclass

from .. import robot_uncertainty


class SensitivityError(ValueError):
    """A bad sensitivity argument (unknown parameter, method, sample count); one line."""


@dataclass(frozen=True)
class Factor:
    """One uncertain parameter of a case's box: ``scope`` "robot" (applied to every robot's
    model) or "case" (the case file's parameters)."""

    name: str
    scope: str
    nominal: float
    low: float
    high: float
    reason: str

    def as_json(self) -> dict:
        return {"name": self.name, "scope": self.scope, "nominal": self.nominal, "range": [self.low, self.high],
                "reason": self.reason}


def robot_factors(robot_refs: list[str]) -> list[Factor]:
    """The robot parameters, declared alike by every robot of the analysis (a robot whose
    group declares another range is refused: one box must hold for all the robots compared)."""
    first = robot_uncertainty.parameters(robot_refs[0])
    for ref in robot_refs[1:]:
        other = robot_uncertainty.parameters(ref)
        for name, p in first.items():
            q = other[name]
            if (q.nominal, q.low, q.high) != (p.nominal, p.low, p.high):
                raise SensitivityError(f"robot parameter {name}: {robot_refs[0]} declares {p.nominal} in "
                                       f"[{p.low}, {p.high}], {ref} {q.nominal} in [{q.low}, {q.high}]; "
                                       "compare robots of one group or leave it out (--parameters)")
    return [Factor(p.name, "robot", p.nominal, p.low, p.high, p.reason) for p in first.values()]


def case_factors(case) -> list[Factor]:
    """The case file's declared parameters (none for a case without a parameters block)."""
    return [Factor(p.name, "case", p.nominal, p.low, p.high, p.reason)
            for p in case.parameters.values()]


def box(case, robot_refs: list[str]) -> list[Factor]:
    """The factors of one case: the robot's then the case's (weldcpp.sensitivity.plan keeps
    the ones asked for, each known to some case)."""
    factors = robot_factors(robot_refs) + case_factors(case)
    names = [f.name for f in factors]
    if len(set(names)) != len(names):
        raise SensitivityError(f"case {case.id}: a case parameter has the name of a robot parameter "
                               f"({', '.join(sorted({n for n in names if names.count(n) > 1}))}); rename it")
    return factors


__all__ = ["Factor", "SensitivityError", "box", "case_factors", "robot_factors"]
