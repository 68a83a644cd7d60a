"""The study's "What each verdict depends on" section (``weldcpp study --sensitivity
METHOD``, spec/uncertainty.md): the sensitivity analysis of the study's cases and robots,
against the study's reference robot, in study.json ("sensitivity": what sensitivity.json
holds), a table per case in study.md and study.html with the plots, and in each case's
ranking (study.json "comparison") the winners at nominal, their share of the box and the
first parameter that flips them."""

from __future__ import annotations

from pathlib import Path

from ..tables import Table
from . import Plan, Sensitivity, plan
from .report import draw_case, plot_name


def study_plan(study, method: str = "oat", samples: int | None = None, seed: int = 0) -> Plan:
    """The analysis of the study's cases and robots against its reference robot (a case
    without parameters of its own still has the robot's)."""
    return plan(list(study.case_paths.values()), list(study.robot_refs.values()), None, method, samples, seed,
                study.settings["reference"], study.settings["spin_step_deg"], study.settings["torque_model"])


def add_sensitivity(study, s: Sensitivity, out_dir=None) -> list[Path]:
    """Put the analysis ``s`` (weldcpp.sensitivity.run of :func:`study_plan`) into
    ``study.sensitivity`` and the comparison entries; draw the plots into ``out_dir``/plots
    (none without it); returns them."""
    study.sensitivity = s.to_json()
    by_case = {e["case"]: e for e in s.cases}
    for entry in study.comparison:
        e = by_case.get(entry["case"])
        if e is None:
            continue
        w = e["nominal"]["winners"]
        entry["winner_at_nominal"] = w
        entry["winner_share"] = min((e["share"][r] for r in w), default=None)
        entry["flipped_by"] = e.get("flip")
    drawn = []
    if out_dir is not None:
        for e in s.cases:
            path = Path(out_dir) / "plots" / plot_name(e["case"])
            draw_case(e, path, Path(out_dir))
            drawn.append(path)
    return drawn


def sensitivity_tables(data: dict) -> list[Table]:
    """The section's table: per case the winners at nominal, their share of the box and
    what flips them first."""
    sec = data["sensitivity"]
    rows = []
    for e in sec["cases"]:
        w = e["nominal"]["winners"]
        flip = e.get("flip")
        rows.append([e["case"], e["criterion"], " = ".join(w) or "none",
                     min((e["share"][r] for r in w), default=None), e["points"],
                     f"{flip['parameter']} = {flip['value']:g}" if flip else None,
                     " = ".join(flip["winners"]) or "none" if flip else None,
                     flip["change_of_range"] if flip else None])
    return [Table("sensitivity", f"What each verdict depends on ({sec['settings']['method']}, reference "
                                 f"{sec['settings']['reference']}; docs/sensitivity.md)",
                  ["case", "criterion", "winner at nominal", "winner's share of the box", "points",
                   "flipped first by", "winner then", "change (share of range)"], rows,
                  notes=[("A verdict that holds over the whole box is robust; one that flips inside it names the "
                         "assumption it depends on.")])]


__all__ = ["add_sensitivity", "sensitivity_tables", "study_plan"]
