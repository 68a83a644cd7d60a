"""The study's tables, built from the study.json content (records, runs, bases, summary)
and rendered as Markdown (study.md) and CSV: one Table object per table, so that both
renderings hold the same values. The placement section's tables are its own
(weldcpp.placement.study_section.placement_tables; weldcpp.report puts them beside these)."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field

from .file_names import joined, safe_name
from .study.compare import ranking_text

CAMERA_ORDER = ("front", "behind", "free")


@dataclass
class Table:
    """``name`` is the CSV file stem; ``rows`` hold raw values (the CSV writes them as they
    are in study.json; the Markdown formats them)."""

    name: str
    title: str
    columns: list[str]
    rows: list[list]
    notes: list[str] = field(default_factory=list)

    def csv(self) -> str:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.columns)
        for r in self.rows:
            w.writerow(["" if v is None else v for v in r])
        return buf.getvalue()

    def markdown(self) -> str:
        lines = [f"**{self.title}**", "", "| " + " | ".join(self.columns) + " |",
                 "|" + "|".join("---" for _ in self.columns) + "|"]
        for r in self.rows:
            lines.append("| " + " | ".join(format_cell(c, v) for c, v in zip(self.columns, r)) + " |")
        lines += [""] + [f"{n}" for n in self.notes]
        return "\n".join(lines).rstrip() + "\n"


def format_cell(column: str, v) -> str:
    """A raw value as the Markdown (and study.html) show it in ``column``."""
    if v is None or v == "":
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:+.1f}" if column.startswith("relative") else (f"{v:.1f}" if column.endswith("_pct") else f"{v:.3f}")
    if isinstance(v, list):
        return ", ".join(map(str, v)) or "none"
    return str(v).replace("|", "/")


def _failure(f) -> str | None:
    return None if f is None else f"{f['rule']} ({f['what']}) at s = {f['s_m']:.3f} m"


RUN_COLUMNS = ["seam", "camera", "best_posture", "criterion_value", "similar", "feasible_postures", "postures",
               "qd_mean_pct", "qd_max_pct", "qd_max_joint", "tau_mean_pct", "tau_max_pct", "tau_max_joint",
               "first_failure"]


def base_tables(data: dict, case: str) -> list[Table]:
    """Per robot and base of a case: one row per (seam, camera) with the best posture's
    figures (spec/welding.md "Figures") and the count of similar postures."""
    best = {(r["robot"], r["base"], r["seam"], r["camera"]): r for r in data["records"]
            if r["case"] == case and r["best"]}
    runs = [r for r in data["runs"] if r["case"] == case]
    tables = []
    for robot in sorted({r["robot"] for r in runs}):
        for base in sorted({r["base"] for r in runs if r["robot"] == robot}):
            rows = []
            mine = [r for r in runs if r["robot"] == robot and r["base"] == base]
            for run in sorted(mine, key=lambda r: (r["seam"], CAMERA_ORDER.index(r["camera"]))):
                b = best.get((robot, base, run["seam"], run["camera"]), {})
                rows.append([run["seam"], run["camera"], run["best_posture"], run["value"], run["similar"],
                             run["feasible_postures"], run["postures"], b.get("qd_mean_pct"), b.get("qd_max_pct"),
                             b.get("qd_max_joint"), b.get("tau_mean_pct"), b.get("tau_max_pct"),
                             b.get("tau_max_joint"), _failure(b.get("first_failure"))])
            unit = mine[0]["unit"] if mine else ""
            tables.append(Table(joined(case, robot, base), f"{case}, {robot}, base {base} (criterion in {unit})",
                                list(RUN_COLUMNS), rows))
    return tables


def _relaxed(e: dict) -> dict:
    return e.get("relaxed") or {}


def quarter_table(data: dict, case: str) -> Table:
    """Criterion 4: quarters feasible from one base, camera kept (front or behind) and free,
    with the defaults; and relaxed (each quarter at its closest feasible parameters)."""
    rows = [[e["robot"], e["base"], int(e["kept"]["value"]), e["kept"]["seams_done"], int(e["free"]["value"]),
             e["free"]["seams_done"], _int(_relaxed(e).get("value")), _relaxed(e).get("seams_done")]
            for e in data["bases"] if e["case"] == case]
    return Table(f"{safe_name(case)}_quarters", f"{case}: quarters feasible from one base (defaults; relaxed)",
                 ["robot", "base", "quarters_camera_kept", "kept_done", "quarters_free", "free_done",
                  "quarters_relaxed", "relaxed_done"], rows,
                 [("- relaxed: each quarter that the defaults do not weld with the camera kept, at its closest "
                   "feasible parameters (table closest); the comparison of this case uses the defaults.")])


def _int(v):
    return None if v is None else int(v)


def postures_table(data: dict, case: str) -> Table:
    """Criterion 5: feasible postures per seam per base (camera kept / free with the
    defaults; relaxed: each seam at its closest feasible parameters), whether the base does
    every seam, and the fewest bases that together do."""
    entries = [e for e in data["bases"] if e["case"] == case]
    seams = entries[0]["seams"] if entries else []
    rows = []
    for e in entries:
        for mode in ("kept", "free", "relaxed"):
            if mode not in e:
                continue
            counts = e[mode]["postures_per_seam"]
            rows.append([e["robot"], e["base"], mode] + [counts[s] for s in seams]
                        + [set(seams) <= set(e[mode]["seams_done"])])
    notes = []
    for s in (x for x in data["summary"] if x["case"] == case):
        for mode in ("kept", "free", "relaxed"):
            if f"fewest_bases_{mode}" not in s:
                continue
            few = s[f"fewest_bases_{mode}"]
            notes.append(f"- {s['robot']}, {mode}: "
                         + (f"fewest bases that do seams {', '.join(seams)}: {', '.join(few)}" if few
                            else f"no combination of bases does seams {', '.join(seams)}"))
    # issue 28: a user's case reads no "paper" nor "case 5"; which counts compare is the criterion's rule.
    relaxed = any(s.get("compared_on") == "relaxed" for s in data["summary"] if s["case"] == case)
    notes.append("- kept / free: the defaults, camera kept / any spin; relaxed: each seam the defaults do not weld "
                 "with the camera kept, counted at its closest feasible parameters (table closest); "
                 + ("the robots are compared on the relaxed counts (criterion postures_per_seam)." if relaxed
                    else "the robots are compared on the kept counts."))
    return Table(f"{safe_name(case)}_postures", f"{case}: feasible postures per seam per base",
                 ["robot", "base", "counted"] + [f"seam_{s}" for s in seams] + ["does_all"], rows, notes)


def summary_table(data: dict) -> Table:
    rows = [[s["case"], s["robot"], s["criterion"], s["unit"], s["best_base"], s["best_posture"], s["best_camera"],
             s["criterion_value"], s["similar"], s["criterion_value_free"]] for s in data["summary"]]
    return Table("summary", "Best base and posture per case and robot (camera kept)",
                 ["case", "robot", "criterion", "unit", "best_base", "best_posture", "best_camera",
                  "criterion_value", "similar", "criterion_value_free"], rows)


def relative_table(data: dict) -> Table:
    """spec/welding.md: per case and robot, its performance relative to the reference robot
    (settings.reference; the paper's is the PUMA-like arm), criterion ratio minus one in
    percent, on the values the case's comparison uses (``compared_on``: the defaults with
    the camera kept, or case 5's relaxed counts); and free, and relaxed; with its rank."""
    reference = data["settings"].get("reference")
    rows = []
    for s in sorted(data["summary"], key=lambda s: (s["case"], s.get("rank") or 0, s["robot"])):
        on = s.get("compared_on", "defaults")
        rows.append([s["case"], s["criterion"], s["unit"], on, s["robot"], s.get("rank"),
                     s["criterion_value_relaxed"] if on == "relaxed" else s["criterion_value"], s["relative_pct"],
                     s["criterion_value_free"], s["relative_pct_free"], s.get("criterion_value_relaxed"),
                     s.get("relative_pct_relaxed")])
    return Table("relative", f"Relative performance against {reference} (criterion ratio - 1, %)",
                 ["case", "criterion", "unit", "compared_on", "robot", "rank", "value", "relative_pct", "value_free",
                  "relative_pct_free", "value_relaxed", "relative_pct_relaxed"],
                 rows,
                 [(f"- value and relative_pct: on the values the case is compared on, \"defaults\" (camera kept, "
                   f"front or behind) or \"relaxed\" (criterion postures_per_seam: each seam at its closest "
                   f"feasible parameters, table closest); *_free: any spin, defaults; *_relaxed: the counting "
                   f"criteria (feasible_quarters, postures_per_seam). rank: 1 is the best "
                   f"(equal values share a rank). – where {reference}'s value is 0 (no ratio).")])


def ranking_table(data: dict) -> Table:
    """Per case: the robots ranked by the compared criterion value, the winner and its
    margin over the runner-up (weldcpp.study.compare.rank)."""
    rows = [[e["case"], e["criterion"], e["unit"], e["compared_on"], ranking_text(e),
             ", ".join(e["winners"]) or None, e["values"][e["winners"][0]] if e["winners"] else None,
             e["runner_up_value"], e["margin_pct"]] for e in data.get("comparison", [])]
    return Table("ranking", "The robots ranked per case (winner and margin over the runner-up)",
                 ["case", "criterion", "unit", "compared_on", "ranking", "winner", "winner_value", "runner_up_value",
                  "margin_pct"], rows,
                 [("- ranking: best first, '=' a tie; margin_pct: the winner's value over the runner-up's, ratio - 1 "
                   "in %; no winner where no robot welds any of it; – margin where the runner-up's value is 0.")])


def dynamics_table(data: dict) -> Table:
    """issue 15: per case and robot, the best posture's largest dynamic-minus-static torque
    difference (weldcpp.study.dynamics), at the welding speed and, for criterion 3, at v_max."""
    from .study.dynamics import COLUMNS  # here: the other tables need neither the study nor the engine

    rows = [[x.get(c) for c in COLUMNS] for x in data.get("dynamics", [])]
    return Table("dynamics", "Dynamic minus static torques of the best postures (what the static torque "
                 "rule neglects)", list(COLUMNS), rows,
                 [("- at default: the case's speed, over the posture's longest feasible interval (as tau_max_pct); "
                   "at v_max: criterion 3's largest speed, over the whole seam (where no base welds the criterion "
                   "seam, the fastest of the case's other seams). tau_diff_max_nm / _pct: the largest "
                   "|tau_dyn - tau| over joints and samples, N·m and % of the joint's limit (joint: the % one's). "
                   "Dynamic torques: inverse dynamics with the inertia assumption of urdf/make_urdf.py; "
                   "accelerations by central second differences of the tracked joint angles. Where a seam's "
                   "joint speeds jump (the end of a contour), the second difference measures the jump over one "
                   "sample and grows as the sampling is refined.")])


CLOSEST_COLUMNS = ["case", "robot", "base", "seam", "found", "camera", "tilt_deg", "drag_deg", "speed_cm_min",
                   "corner_transition_m", "end_transition_m", "changed", "criterion_value", "feasible_postures"]


def closest_table(data: dict) -> Table:
    """spec/welding.md: where the defaults make a criterion seam infeasible from a base, the
    closest achievable welding parameters within the allowed ranges."""
    rows = [[x.get(c) for c in CLOSEST_COLUMNS] for x in data.get("closest", [])]
    return Table("closest", "Closest achievable parameters (criterion seams infeasible with the defaults and the "
                 "camera kept)", list(CLOSEST_COLUMNS), rows,
                 ["- found no: no parameters within the ranges weld the seam from that base" if rows else
                  "- every criterion seam of criteria 3-5 is feasible with the defaults from every base"])


def all_tables(data: dict) -> dict[str, list[Table]]:
    """Tables per case id, then "summary" (the summary and relative-performance tables);
    not the placement section's (weldcpp.report.study_tables adds them)."""
    out = {}
    for case in sorted({r["case"] for r in data["runs"]}):
        crit = next(r["criterion"] for r in data["runs"] if r["case"] == case)
        tables = base_tables(data, case)
        if crit == "feasible_quarters":
            tables.append(quarter_table(data, case))
        if crit == "postures_per_seam":
            tables.append(postures_table(data, case))
        out[case] = tables
    out["summary"] = [summary_table(data), ranking_table(data), relative_table(data)]
    if data.get("dynamics"):
        out["summary"].append(dynamics_table(data))
    if data["settings"].get("relaxed"):
        out["summary"].insert(1, closest_table(data))
    return out
