"""The study's "Robustness and best placement" section (``weldcpp study --placement``):
for every (case, base) the neighbourhood grid and optimum of every robot of the study on
the camera kept (front and behind, as the study's "kept" verdict), then per case and robot
the three figures, each robot's verdicts against the study's reference robot, and the
robots ranked at the paper's bases and at their optima (spec/placement.md, spec/cases.md
"Robustness of each case's verdict"): real robots are compared at each robot's optimal
placement as well as at the paper's bases, since those were chosen for 0.8 m arms.

``study.placement`` (study.json "placement"):
- "sweeps": one weldcpp.placement.report.record per (case, base);
- "cases": one row per (case, robot): at_base, median, p10, p90, fragile, optimum and the
  base each is read from;
- "verdicts": one row per (case, robot other than the reference): "robot", "reference",
  the verdicts "at_base", "neighbourhood" and "optimum", the robot's "win_share",
  "tie_share" and "loss_share" over the neighbourhood of "share_base", and "fragile";
- "ranking": one entry per case: "reference" and, under "at_base" and "optimum", the
  robots' "values", "ranks", "ranking" (best first), "winners" and "relative_pct"
  against the reference (weldcpp.study.compare.ranks and relative_pct)."""

from __future__ import annotations

from pathlib import Path

from ..rounding import round_float
from ..study.compare import ranking_text, ranks, relative_pct
from ..study.plan import KEPT
from ..tables import Table
from . import neighbourhood as nb
from .report import heat_map, placement_stem, record
from .sweep import sweep

# The case figures of each robot, from the best base for each (a case's criterion is judged
# from its best base, weldcpp.study.aggregate).
FIGURES = {"at_base": lambda s, r: s.robots[r].figures["at_base"],
           "median": lambda s, r: s.robots[r].figures["median"],
           "optimum": lambda s, r: s.robots[r].optimum_rechecked}


def _best(sweeps: list, robot: str) -> dict:
    """{figure: (value, the sweep of the base it is read from)} of one robot."""
    out = {}
    for what, get in FIGURES.items():
        s = max(sweeps, key=lambda x: get(x, robot))
        out[what] = (get(s, robot), s)
    return out


def _robot_row(case: str, robot: str, fig: dict, sweeps: list) -> dict:
    o = fig["optimum"][1]
    opt = o.robots[robot].optimum
    du, dv = o.mount.units
    med = fig["median"][1].robots[robot].figures
    return {"case": case, "robot": robot, "criterion": o.criterion, "unit": o.unit,
            "at_base": round_float(fig["at_base"][0]), "at_base_base": fig["at_base"][1].base,
            "median": round_float(fig["median"][0]), "median_base": fig["median"][1].base,
            "p10": round_float(med["p10"]), "p90": round_float(med["p90"]),
            "fragile": any(s.robots[robot].figures["fragile"] for s in sweeps),
            "optimum": round_float(fig["optimum"][0]), "optimum_base": o.base,
            "optimum_offsets": f"u {opt.u:+.3f} {du}, v {opt.v:+.3f} {dv}",
            "optimum_xyz_m": [round_float(x) for x in o.robots[robot].optimum_xyz]}


def case_rows(case: str, sweeps: list, reference: str) -> tuple[list[dict], list[dict], dict]:
    """The case's rows (one per robot, its figures over the case's bases), verdicts (one per
    robot other than ``reference``, against it) and ranking (at the paper's bases and at
    the optima) from its sweeps, one per base, each of the same robots, all optimised."""
    names = list(sweeps[0].robots)
    best = {r: _best(sweeps, r) for r in names}
    rows = [_robot_row(case, r, best[r], sweeps) for r in names]
    # The shares over the neighbourhood of the base where the reference is best at the
    # paper's base: the one a case verdict is read from.
    share_sweep = max(sweeps, key=lambda s: s.robots[reference].figures["at_base"])
    verdicts = [_case_verdict(case, r, reference, best, share_sweep, sweeps) for r in names if r != reference]
    values = {what: {r: best[r][what][0] for r in names} for what in ("at_base", "optimum")}
    ranking = {"case": case, "criterion": sweeps[0].criterion, "unit": sweeps[0].unit, "reference": reference,
               **{what: standing(v, reference) for what, v in values.items()}}
    return rows, verdicts, ranking


def _case_verdict(case: str, robot: str, reference: str, best: dict, share_sweep, sweeps: list) -> dict:
    mine, ref = best[robot], best[reference]
    return {"case": case, "robot": robot, "reference": reference,
            "at_base": nb.verdict(mine["at_base"][0], ref["at_base"][0]),
            "neighbourhood": nb.verdict(mine["median"][0], ref["median"][0]),
            "optimum": nb.verdict(mine["optimum"][0], ref["optimum"][0]),
            "share_base": share_sweep.base,
            **{f"{k}_share": round_float(x) for k, x in share_sweep.share[robot].items()},
            "fragile": _case_verdict_fragile(sweeps, robot, reference)}


def standing(values: dict[str, float], reference: str) -> dict:
    """The robots ranked by ``values`` (higher first, equal values share a rank: the study's
    ranking, weldcpp.study.compare.ranks), the winners (none when no robot welds anything)
    and each robot's value relative to the reference's, ratio - 1 in %."""
    r = ranks(values)
    order = sorted(values, key=lambda n: (r[n], n))
    top = values[order[0]]
    return {"values": {n: round_float(values[n]) for n in order}, "ranks": {n: r[n] for n in order},
            "ranking": order, "winners": [n for n in order if r[n] == 1] if top > 0 else [],
            "relative_pct": {n: relative_pct(values[n], values[reference]) for n in order}}


def _case_verdict_fragile(sweeps, robot: str, reference: str) -> bool:
    """Whether moving one base a single grid step (both robots on the same placement, the
    other bases kept) flips the robot's case verdict against the reference at the paper's
    bases."""
    def case_verdict(values):  # values: {(base, robot): value}
        return nb.verdict(max(values[(s.base, robot)] for s in sweeps),
                          max(values[(s.base, reference)] for s in sweeps))

    pair = (robot, reference)
    at = {(s.base, r): s.robots[r].figures["at_base"] for s in sweeps for r in pair}
    base_verdict = case_verdict(at)
    for s in sweeps:
        i, j = s.centre
        for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
            if 0 <= a < len(s.u) and 0 <= b < len(s.v):
                moved = dict(at)
                for r in pair:
                    moved[(s.base, r)] = s.robots[r].values[a, b]
                if case_verdict(moved) != base_verdict:
                    return True
    return False


def add_placement(study, *, jobs: int = 1, scheduler=None, store=None, progress=None, out_dir=None,
                  span_m: float = nb.SPAN_M, step_m: float = nb.STEP_M, client=None) -> None:
    """Add ``study.placement`` ({"sweeps", "cases", "verdicts", "ranking"}) for every robot
    of the study (settings "robots", loaded by ``study.robot_refs``), each optimised, against
    its reference (settings "reference"); with ``out_dir``, the heat maps in out_dir/plots/.
    Tasks run on ``client`` (the caller's, left open), else on a client of ``jobs`` and
    ``scheduler`` made and closed here."""
    from ..execution import client_for, close_client
    from .tasks import load_case_cached

    refs = [study.robot_refs.get(r, r) for r in study.settings["robots"]]
    reference = study.settings["reference"]
    sweeps, rows, verdicts, ranking = [], [], [], []
    own = client is None
    if own:
        client = client_for(jobs, scheduler) if jobs > 0 or scheduler is not None else None  # one cluster for every sweep
    try:
        for case, case_file in study.case_paths.items():
            mine = []
            for base in load_case_cached(case_file).bases:
                s = sweep(case_file, base, refs, reference=reference, cameras=KEPT, span_m=span_m, step_m=step_m,
                          optimise=refs, store=store, jobs=jobs, client=client, progress=progress)
                mine.append(s)
                sweeps.append(record(s))
                if out_dir is not None:
                    heat_map(s, Path(out_dir) / "plots" / f"{placement_stem(s.case, s.base)}.png", Path(out_dir))
            r, v, k = case_rows(case, mine, reference)
            rows += r
            verdicts += v
            ranking.append(k)
    finally:
        if own and client is not None:
            close_client(client)
    study.placement = {"sweeps": sweeps, "cases": rows, "verdicts": verdicts, "ranking": ranking}


def placement_tables(data: dict) -> list[Table]:
    """The section's tables (study.md and tables/placement*.csv)."""
    p = data["placement"]
    cols = ["case", "robot", "criterion", "unit", "at_base", "at_base_base", "median", "median_base", "p10", "p90",
            "fragile", "optimum", "optimum_base", "optimum_offsets"]
    t1 = Table("placement", "Robustness and best placement: per case and robot", cols,
               [[r[c] for c in cols] for r in p["cases"]],
               [("at_base: the criterion at the paper's best base; median, p10, p90: over the +-0.2 m neighbourhood "
                "of the base with the best median; fragile: one grid step from a case's base changes the criterion "
                "by more than 25 %; optimum: CMA-ES on the whole mount face, re-checked (offsets along the mount: "
                "m, or m along and deg around a tube). Camera kept (front or behind).")])
    return [t1, verdict_table(p["verdicts"]), ranking_table(p.get("ranking", []))]


def verdict_table(verdicts: list[dict]) -> Table:
    """One row per (case, robot other than the reference): its verdicts against the reference."""
    cols = ["case", "robot", "reference", "at_base", "neighbourhood", "optimum", "share_base", "win_share",
            "tie_share", "loss_share", "fragile"]
    return Table("placement_verdicts", "Robustness and best placement: each robot against the reference", cols,
                 [[v[c] for c in cols] for v in verdicts],
                 [("win / tie / loss: the robot against the reference (ties within 1e-9); shares over the "
                   "neighbourhood of share_base, on the same placements; fragile: a single grid step of one base "
                   "flips the verdict at the case's bases.")])


def ranking_table(ranking: list[dict]) -> Table:
    """Per case: every robot's criterion at the paper's best base and at its optimum, ranked,
    with the winner at each."""
    robots = sorted({r for e in ranking for r in e["at_base"]["values"]})
    cols = ["case", "criterion", "unit", *[f"{r}_at_base" for r in robots], "ranking_at_base", "winner_at_base",
            *[f"{r}_optimum" for r in robots], "ranking_optimum", "winner_optimum"]
    rows = []
    for e in ranking:
        row = [e["case"], e["criterion"], e["unit"]]
        for what in ("at_base", "optimum"):
            st = e[what]
            row += [st["values"].get(r) for r in robots]
            row += [ranking_text(st), ", ".join(st["winners"]) or None]
        rows.append(row)
    return Table("placement_ranking", "Robustness and best placement: the robots ranked at the case's bases and at "
                 "their optima", cols, rows,
                 [("ROBOT_at_base: the criterion at the paper's best base; ROBOT_optimum: at the robot's own optimum "
                   "(CMA-ES on the whole mount face, re-checked). ranking: best first, '=' a tie; no winner where no "
                   "robot welds any of it.")])


__all__ = ["FIGURES", "add_placement", "case_rows", "placement_tables", "ranking_table", "standing", "verdict_table"]
