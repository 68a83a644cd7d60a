"""The study's "Robustness and best placement" section (``weldcpp study --placement``):
for every (case, base) both robots' neighbourhood grids and optima on the camera kept
(front and behind, as the study's "kept" verdict), then per case and robot the three
figures and the UR-vs-PUMA verdict at each (spec/placement.md, spec/cases.md
"Robustness of each case's verdict")."""

from __future__ import annotations

from pathlib import Path

from ..rounding import round_float
from ..study.compare import CANDIDATE, REFERENCE
from ..study.plan import KEPT
from ..tables import Table
from . import neighbourhood as nb
from .report import heat_map, record
from .sweep import sweep


def case_rows(case: str, sweeps: list) -> tuple[list[dict], dict]:
    """Per robot: the case's figures over its bases (the best base for each: a case's
    criterion is judged from its best base, weldcpp.study.aggregate), then the verdicts."""
    rows = []
    best = {}
    for robot in (REFERENCE, CANDIDATE):
        fig = {}
        for what, get in (("at_base", lambda s, r=robot: s.robots[r].figures["at_base"]),
                          ("median", lambda s, r=robot: s.robots[r].figures["median"]),
                          ("optimum", lambda s, r=robot: s.robots[r].optimum_rechecked)):
            s = max(sweeps, key=get)
            fig[what] = (get(s), s)
        o = fig["optimum"][1]
        opt = o.robots[robot].optimum
        du, dv = o.mount.units
        rows.append({"case": case, "robot": robot, "criterion": sweeps[0].criterion, "unit": sweeps[0].unit,
                     "at_base": round_float(fig["at_base"][0]), "at_base_base": fig["at_base"][1].base,
                     "median": round_float(fig["median"][0]), "median_base": fig["median"][1].base,
                     "p10": round_float(fig["median"][1].robots[robot].figures["p10"]),
                     "p90": round_float(fig["median"][1].robots[robot].figures["p90"]),
                     "fragile": any(s.robots[robot].figures["fragile"] for s in sweeps),
                     "optimum": round_float(fig["optimum"][0]), "optimum_base": o.base,
                     "optimum_offsets": f"u {opt.u:+.3f} {du}, v {opt.v:+.3f} {dv}",
                     "optimum_xyz_m": [round_float(x) for x in o.robots[robot].optimum_xyz]})
        best[robot] = {k: v[0] for k, v in fig.items()}
    ur, puma = best[CANDIDATE], best[REFERENCE]
    # The share over the neighbourhood of the base where the PUMA-like (the reference) is
    # best at the paper's base: the one a case verdict is read from.
    ref = max(sweeps, key=lambda s: s.robots[REFERENCE].figures["at_base"])
    verdict = {"case": case, "at_base": nb.verdict(ur["at_base"], puma["at_base"]),
               "neighbourhood": nb.verdict(ur["median"], puma["median"]),
               "optimum": nb.verdict(ur["optimum"], puma["optimum"]),
               "share_base": ref.base, **{f"ur_{k}_share": round_float(x) for k, x in ref.share.items()},
               "fragile": _case_verdict_fragile(sweeps)}
    return rows, verdict


def _case_verdict_fragile(sweeps) -> bool:
    """Whether moving one base a single grid step (both robots on the same placement, the
    other bases kept) flips the case's verdict at the paper's bases."""
    def case_verdict(values):  # values: {(base, robot): value}
        return nb.verdict(max(values[(s.base, CANDIDATE)] for s in sweeps),
                          max(values[(s.base, REFERENCE)] for s in sweeps))

    at = {(s.base, r): s.robots[r].figures["at_base"] for s in sweeps for r in (REFERENCE, CANDIDATE)}
    base_verdict = case_verdict(at)
    for s in sweeps:
        i, j = s.centre
        for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
            if 0 <= a < len(s.u) and 0 <= b < len(s.v):
                moved = dict(at)
                for r in (REFERENCE, CANDIDATE):
                    moved[(s.base, r)] = s.robots[r].values[a, b]
                if case_verdict(moved) != base_verdict:
                    return True
    return False


def add_placement(study, *, jobs: int = 1, scheduler=None, store=None, progress=None, out_dir=None,
                  span_m: float = nb.SPAN_M, step_m: float = nb.STEP_M, client=None) -> None:
    """Add ``study.placement`` ({"sweeps", "cases", "verdicts"}) and, with ``out_dir``, the
    heat maps in out_dir/plots/. Tasks run on ``client`` (the caller's, left open), else on
    a client of ``jobs`` and ``scheduler`` made and closed here."""
    from ..execution import client_for, close_client
    from .tasks import load_case_cached

    sweeps, rows, verdicts = [], [], []
    own = client is None
    if own:
        client = client_for(jobs, scheduler) if jobs > 0 or scheduler else None  # one cluster for every sweep
    try:
        for case, case_file in study.case_paths.items():
            mine = []
            for base in load_case_cached(case_file).bases:
                s = sweep(case_file, base, (REFERENCE, CANDIDATE), cameras=KEPT, span_m=span_m, step_m=step_m,
                          optimise=(REFERENCE, CANDIDATE), store=store, jobs=jobs, client=client, progress=progress)
                mine.append(s)
                sweeps.append(record(s))
                if out_dir is not None:
                    heat_map(s, Path(out_dir) / "plots" / f"placement_{s.case}_{s.base}.png")
            r, v = case_rows(case, mine)
            rows += r
            verdicts.append(v)
    finally:
        if own and client is not None:
            close_client(client)
    study.placement = {"sweeps": sweeps, "cases": rows, "verdicts": verdicts}


def placement_tables(data: dict) -> list[Table]:
    """The section's tables (study.md and tables/placement*.csv)."""
    p = data["placement"]
    cols = ["case", "robot", "criterion", "unit", "at_base", "at_base_base", "median", "median_base", "p10", "p90",
            "fragile", "optimum", "optimum_base", "optimum_offsets"]
    t1 = Table("placement", "Robustness and best placement: per case and robot", cols,
               [[r[c] for c in cols] for r in p["cases"]],
               [("at_base: the criterion at the paper's best base; median, p10, p90: over the +-0.2 m neighbourhood "
                "of the base with the best median; fragile: one grid step from a paper's base changes the criterion "
                "by more than 25 %; optimum: CMA-ES on the whole mount face, re-checked (offsets along the mount: "
                "m, or m along and deg around a tube). Camera kept (front or behind).")])
    vcols = ["case", "at_base", "neighbourhood", "optimum", "share_base", "ur_win_share", "ur_tie_share",
             "ur_loss_share", "fragile"]
    t2 = Table("placement_verdicts", "Robustness and best placement: UR-like vs PUMA-like", vcols,
               [[v[c] for c in vcols] for v in p["verdicts"]],
               [("win / tie / loss: the UR-like against the PUMA-like (ties within 1e-9); shares over the "
                "neighbourhood of share_base, on the same placements; fragile: a single grid step of one base flips "
                "the verdict at the paper's bases.")])
    return [t1, t2]


__all__ = ["add_placement", "case_rows", "placement_tables"]
