"""The study's records (study.json "records" and "runs"): one per posture of a run and one
per run, with the figures of spec/welding.md "Figures", floats rounded (weldcpp.rounding);
and the best posture's joint profile for the plots.

Joints are numbered from 1 in the study's records and tables, as in failure reasons.
"""

from __future__ import annotations

import numpy as np

from ..evaluation import bundled_robot
from ..rounding import round_float
from .plan import RunSpec


def _failure(f) -> dict | None:
    """The first failure: its rule, what it concerns (``what`` as weldcpp.evaluation words
    it: "joint 2", "link2 - pedestal", "elbow"; also split into ``joint``, 1-based, for the
    joint limit, speed and torque rules and ``pair`` for a collision) and its arc length."""
    if f is None:
        return None
    joint = int(f.what.split()[-1]) if f.rule in ("joint limit", "speed", "torque") else None
    pair = f.what.split(" - ") if f.rule == "collision" else None
    return {"rule": f.rule, "what": f.what, "joint": joint, "pair": pair, "s_m": round_float(f.s)}


def _joint(j) -> int | None:
    return None if j is None or j < 0 else int(j) + 1


def posture_record(spec: RunSpec, res, p) -> dict:
    """One study.json record: a posture of one run (the issue's fields, plus its feasible
    fraction, the arc-length interval it keeps, and whether it is the run's best)."""
    s = res.path.s
    return {
        "case": spec.case, "robot": spec.robot, "base": spec.base, "seam": spec.seam, "camera": spec.camera,
        "posture": p.label, "feasible": bool(p.feasible), "criterion": res.criterion.name,
        "criterion_value": round_float(p.criterion_value), "best": res.best is p,
        "feasible_fraction": round_float(p.feasible_fraction),
        "interval_s_m": (None if p.interval is None
                         else [round_float(s[p.interval[0]]), round_float(s[p.interval[1]])]),
        "qd_mean_pct": round_float(p.qd_mean_pct), "tau_mean_pct": round_float(p.tau_mean_pct),
        "qd_max_pct": round_float(p.qd_max_pct), "qd_max_joint": _joint(p.qd_max_joint),
        "tau_max_pct": round_float(p.tau_max_pct), "tau_max_joint": _joint(p.tau_max_joint),
        "first_failure": _failure(p.first_failure),
        # issue 15: the dynamic torques over the same samples, and the largest dynamic-minus-
        # static difference (N·m; % of the joint's limit, and its joint).
        "tau_dyn_mean_pct": round_float(p.tau_dyn_mean_pct), "tau_dyn_max_pct": round_float(p.tau_dyn_max_pct),
        "tau_dyn_max_joint": _joint(p.tau_dyn_max_joint), "tau_diff_max_nm": round_float(p.tau_diff_max_nm),
        "tau_diff_max_pct": round_float(p.tau_diff_max_pct), "tau_diff_max_joint": _joint(p.tau_diff_max_joint),
    }


def run_record(spec: RunSpec, res) -> dict:
    """One run: its criterion (the best posture's value and the similar count)."""
    c = res.criterion
    return {
        "case": spec.case, "robot": spec.robot, "base": spec.base, "seam": spec.seam, "camera": spec.camera,
        "criterion": c.name, "value": round_float(c.value), "unit": c.unit, "similar": int(c.similar),
        "postures": len(res.postures), "feasible_postures": sum(p.feasible for p in res.postures),
        "best_posture": res.best.label if res.best else None,
        "details": {k: (round_float(v) if isinstance(v, (float, np.floating)) else v)
                    for k, v in sorted(c.details.items())},
        "seam_length_m": round_float(res.path.s[-1]) if len(res.path.s) else 0.0,
    }


def profile_of(res, p) -> dict:
    """Joint speeds and torques of a posture in % of the limits along the arc length, for
    the plots (not stored in study.json)."""
    r = bundled_robot(res.robot, "contact_tip")  # the evaluation's own, loaded once per process
    return {"s": np.asarray(res.path.s), "qd_pct": 100 * np.abs(p.qd) / r.speed_limits,
            "tau_pct": 100 * np.abs(p.tau) / r.torque_limits, "rules": np.asarray(p.rules),
            "label": p.label, "failure": None if p.first_failure is None else str(p.first_failure)}


__all__ = ["posture_record", "profile_of", "run_record"]
