"""The study's aggregation (spec/welding.md "Criteria of the application cases"): per base
of one (case, robot), the criterion with the camera kept (front or behind) and free, from
the run and posture records; then the summary: the best base and posture, and for criteria
4 and 5 the bases that do every criterion seam and the fewest that together do."""

from __future__ import annotations

import itertools
import math

from ..cases import Case
from .plan import CAMERAS, KEPT, SINGLE_SEAM, criterion_seams


def _feasible_labels(records_by_run, key_prefix, cameras) -> set[str]:
    return {r["posture"] for cam in cameras for r in records_by_run.get(key_prefix + (cam,), []) if r["feasible"]}


def fewest_bases(done: dict[str, set], needed: list[str]) -> list[str] | None:
    """The fewest bases (the first such combination in name order) whose done seams
    (``done``: base -> seams) together cover ``needed``; None if no combination does."""
    for k in range(1, len(done) + 1):
        for combo in itertools.combinations(sorted(done), k):
            if set(needed) <= set().union(*(done[b] for b in combo)):
                return list(combo)
    return None


def aggregate(case: Case, robot: str, runs: list[dict], records: list[dict]) -> tuple[list[dict], dict]:
    """Per base of one (case, robot): the criterion with the camera kept and free; then the
    summary (best base). ``runs`` and ``records`` are those of this (case, robot)."""
    name = case.criterion.name
    seams = [s for s in criterion_seams(case) if any(r["seam"] == s for r in runs)]
    by_run = {}
    for r in records:
        by_run.setdefault((r["base"], r["seam"], r["camera"]), []).append(r)
    run_at = {(r["base"], r["seam"], r["camera"]): r for r in runs}
    bases_out = []
    for base in [b for b in case.bases if any(r["base"] == b for r in runs)]:
        entry = {"case": case.id, "robot": robot, "base": base, "criterion": name, "seams": seams}
        for mode, cams in (("kept", KEPT), ("free", CAMERAS)):
            cand = [run_at[(base, s, c)] for s in seams for c in cams if (base, s, c) in run_at]
            if name in SINGLE_SEAM:
                # The best run: highest value, then lowest torques and speeds of its best posture.
                def rank(r):
                    best = next((x for x in by_run.get((r["base"], r["seam"], r["camera"]), []) if x["best"]), None)
                    tau = best["tau_mean_pct"] if best and best["tau_mean_pct"] is not None else math.inf
                    qd = best["qd_mean_pct"] if best and best["qd_mean_pct"] is not None else math.inf
                    return (-r["value"], tau, qd, CAMERAS.index(r["camera"]), r["seam"])
                top = min(cand, key=rank) if cand else None
                entry[mode] = {"value": top["value"] if top else 0.0, "seam": top and top["seam"],
                               "camera": top and top["camera"], "posture": top and top["best_posture"],
                               "similar": top["similar"] if top else 0}
            else:
                per_seam = {s: sorted(_feasible_labels(by_run, (base, s), cams)) for s in seams}
                done = [s for s in seams if per_seam[s]]
                postures = sum(len(v) for v in per_seam.values())
                entry[mode] = {
                    # Criterion 4: quarters feasible; criterion 5: feasible postures summed
                    # over the seams (the spec counts postures per seam per base).
                    "value": float(len(done) if name == "feasible_quarters" else postures),
                    "seams_done": done, "postures_per_seam": {s: len(v) for s, v in per_seam.items()},
                    "feasible_postures": per_seam, "similar": postures,
                    "posture": " ".join(f"{s}:{v[0]}" for s, v in per_seam.items() if v) or None,
                    "camera": None, "seam": None}
        bases_out.append(entry)

    def base_rank(e):
        k = e["kept"]
        return (-len(k.get("seams_done", [])), -k["value"], -e["free"]["value"], e["base"])
    best = min(bases_out, key=base_rank) if bases_out else None
    summary = {"case": case.id, "robot": robot, "criterion": name, "unit": runs[0]["unit"] if runs else "",
               "best_base": best and best["base"], "best_posture": best and best["kept"]["posture"],
               "best_camera": best and best["kept"]["camera"], "best_seam": best and best["kept"]["seam"],
               "criterion_value": best["kept"]["value"] if best else 0.0,
               "similar": best["kept"]["similar"] if best else 0,
               "criterion_value_free": max((e["free"]["value"] for e in bases_out), default=0.0)}
    if name not in SINGLE_SEAM:
        for mode in ("kept", "free"):
            done = {e["base"]: set(e[mode]["seams_done"]) for e in bases_out}
            summary[f"one_base_does_all_{mode}"] = sorted(b for b, d in done.items() if set(seams) <= d)
            summary[f"fewest_bases_{mode}"] = fewest_bases(done, seams)
    return bases_out, summary


__all__ = ["aggregate", "fewest_bases"]
