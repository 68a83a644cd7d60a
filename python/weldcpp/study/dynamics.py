"""How large are the torques the paper neglects? (issue 15.) Per (case, robot) of a study,
the best posture's largest dynamic-minus-static torque difference, at the case's welding
speed (90 cm/min) and, for case 3's criterion (the largest Cartesian speed v_max), at v_max.

The paper checks static torques only, "speeds being low and reductions ~100"
(spec/robots.md "Masses"). The engine reports both torques for every posture
(weldcpp.evaluate: ``tau``, ``tau_dyn`` and the ``tau_diff_max_*`` figures, over the
posture's longest feasible interval); this module picks the best posture of each (case,
robot) and tables it.

Which posture is "the best": for criteria 1-3, the summary's (base, seam, camera, posture);
for criteria 4 and 5, on the summary's best base, per criterion seam the best posture of
the better kept-camera run (front or behind), and the seam with the largest difference. At
v_max, criterion 3's best posture; where no base welds the criterion seam (v_max = 0: case
3's seam "1", whose contour no posture gets round), the fastest run of the case's other
seams with the camera kept (its straight parts), named in the row.

At v_max: the path's joint positions do not depend on the travel speed (it is sampled by
arc length), so at v_max = k v the times shrink by k, the central-difference speeds grow by
k and the accelerations by k^2 (exactly, as differences). The dynamic torques at v_max are
therefore ``robot.inverse_dynamics(q, k qd, k^2 qdd)`` on the best posture's track at v,
over every sample (at v_max the posture keeps every rule on the whole seam; that is what
v_max means). The case files cap the speed at 90 cm/min, so this is not re-evaluated as a
case with a higher speed.
"""

from __future__ import annotations

import math

import numpy as np

from .. import robots as _robots
from ..evaluation import evaluate
from ..rounding import round_float
from .plan import KEPT, load_case_cached

COLUMNS = ["case", "robot", "base", "seam", "camera", "posture", "at", "speed_cm_min", "tau_max_pct",
           "tau_dyn_max_pct", "tau_diff_max_nm", "tau_diff_max_pct", "tau_diff_max_joint"]
_FIGURES = ("tau_max_pct", "tau_dyn_max_pct", "tau_diff_max_nm", "tau_diff_max_pct", "tau_diff_max_joint")


def _best_records(study, s: dict) -> list[dict]:
    """The best posture's record(s) of one summary (module docstring)."""
    mine = [r for r in study.records if r["case"] == s["case"] and r["robot"] == s["robot"] and r["best"]]
    if s.get("best_seam") is not None:  # criteria 1-3
        return [r for r in mine if (r["base"], r["seam"], r["camera"], r["posture"])
                == (s["best_base"], s["best_seam"], s["best_camera"], s["best_posture"])][:1]
    seams = next((e["seams"] for e in study.bases if (e["case"], e["robot"]) == (s["case"], s["robot"])), [])
    out = []
    for seam in seams:
        kept = [r for r in mine if r["base"] == s["best_base"] and r["seam"] == seam and r["camera"] in KEPT]
        if kept:
            out.append(min(kept, key=lambda r: (not r["feasible"], -(r["criterion_value"] or 0.0),
                                                r["tau_mean_pct"] if r["tau_mean_pct"] is not None else math.inf,
                                                KEPT.index(r["camera"]))))
    return out


def _row(r: dict, at: str, speed: float, figures: dict) -> dict:
    return {"case": r["case"], "robot": r["robot"], "base": r["base"], "seam": r["seam"], "camera": r["camera"],
            "posture": r["posture"], "at": at, "speed_cm_min": speed, **figures}


def at_speed(case, robot: str, base: str, seam: str, camera: str, posture: str, speed_cm_min: float) -> dict:
    """The largest dynamic-minus-static torque difference of one posture over the whole seam
    with the travel speed rescaled to ``speed_cm_min`` (module docstring): tau_max_pct,
    tau_dyn_max_pct, tau_diff_max_nm, tau_diff_max_pct and tau_diff_max_joint (1-based)."""
    c = load_case_cached(str(case)) if not hasattr(case, "bases") else case
    res = evaluate(c, robot, base, seam, camera)
    p = next(x for x in res.postures if x.label == posture)
    k = speed_cm_min / res.path.params.speed_cm_min
    ok = np.isfinite(p.q).all(axis=1)
    r = _robots.load(robot)
    pose = c.bases[base].pose
    q, qd, qdd = p.q[ok], p.qd[ok], p.qdd[ok]
    tau = r.gravity_torques(q, base_pose=pose)
    dyn = r.inverse_dynamics(q, k * qd, k * k * qdd, base_pose=pose)
    limits = r.torque_limits
    diff = np.abs(dyn - tau)
    pct = 100 * diff / limits
    return {"tau_max_pct": round_float(np.max(100 * np.abs(tau) / limits)),
            "tau_dyn_max_pct": round_float(np.max(100 * np.abs(dyn) / limits)),
            "tau_diff_max_nm": round_float(diff.max()), "tau_diff_max_pct": round_float(pct.max()),
            "tau_diff_max_joint": int(np.unravel_index(pct.argmax(), pct.shape)[1]) + 1}


def add_dynamics(study) -> list[dict]:
    """The rows of the dynamic-minus-static table into ``study.dynamics`` (and returned)."""
    rows = []
    for s in study.summary:
        recs = _best_records(study, s)
        if not recs:
            continue
        r = max(recs, key=lambda x: x["tau_diff_max_pct"] or 0.0)
        speed = load_case_cached(study.case_paths[s["case"]]).welding.speed_cm_min.default
        rows.append(_row(r, "default", speed, {k: r[k] for k in _FIGURES}))
        if s["criterion"] != "max_cartesian_speed":
            continue
        v_max, r = s["criterion_value"], (r if s["criterion_value"] else None)
        if not v_max:
            # No base welds the criterion seam (case 3's "1", the contour included): the
            # fastest run of the case's other seams (its straight parts), camera kept.
            runs = [x for x in study.runs if (x["case"], x["robot"]) == (s["case"], s["robot"])
                    and x["camera"] in KEPT and x["value"] and math.isfinite(x["value"])]
            top = max(runs, key=lambda x: x["value"], default=None)
            v_max = top and top["value"]
            r = top and next((x for x in study.records if x["best"] and all(
                x[k] == top[k] for k in ("case", "robot", "base", "seam", "camera"))), None)
        if r is not None and v_max and math.isfinite(v_max):
            figures = at_speed(study.case_paths[s["case"]], study.robot_refs.get(r["robot"], r["robot"]), r["base"],
                               r["seam"], r["camera"], r["posture"], v_max)
            rows.append(_row(r, "v_max", v_max, figures))
    study.dynamics = rows
    return rows


__all__ = ["COLUMNS", "add_dynamics", "at_speed"]
