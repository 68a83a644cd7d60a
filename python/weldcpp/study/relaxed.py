"""The study's closest achievable parameters and relaxed counts (spec/welding.md, last
paragraphs): wherever the defaults make a criterion seam infeasible from a base, the
closest feasible parameters (weldcpp.closest); criteria 4 and 5 counted again with each
seam at those parameters ("relaxed"); case 5's comparison uses the relaxed counts.

Which seams: criteria 3-5 need a whole feasible seam, so every (robot, base, criterion
seam) that no posture welds with the camera kept (front or behind) and the defaults.
Criteria 1 and 2 measure the longest feasible part of a seam longer than the arm's reach,
so they have no "infeasible seam" to relax.
"""

from __future__ import annotations

from functools import partial
from typing import TYPE_CHECKING

from ..closest import closest_feasible
from ..rounding import round_float
from .aggregate import fewest_bases
from .plan import KEPT, load_case_cached
from .run import pool_map

if TYPE_CHECKING:  # the pipeline, which holds the Study, runs this stage
    from .pipeline import Study

WHOLE_SEAM = ("max_cartesian_speed", "feasible_quarters", "postures_per_seam")
COUNTS = ("feasible_quarters", "postures_per_seam")
# spec/welding.md: the morphology comparison of case 5 uses the relaxed counts, that of
# case 4 the defaults (the other criteria have no relaxed value).
COMPARED_ON = {"postures_per_seam": "relaxed"}


def targets(study: Study) -> list[tuple]:
    """(case file, case, robot, the engine's robot, base, seam) for each criterion seam of
    criteria 3-5 that no posture welds from that base with the defaults and the camera kept
    (the engine's robot: Study.robot_refs, a user's URDF path)."""
    value = {(r["case"], r["robot"], r["base"], r["seam"], r["camera"]): r["value"] for r in study.runs}
    out = []
    for e in study.bases:
        if e["criterion"] not in WHOLE_SEAM:
            continue
        for seam in e["seams"]:
            if e["criterion"] in COUNTS:
                failed = seam not in e["kept"]["seams_done"]
            else:
                failed = all(value.get((e["case"], e["robot"], e["base"], seam, c), 0.0) == 0 for c in KEPT)
            if failed:
                out.append((study.case_paths[e["case"]], e["case"], e["robot"],
                            study.robot_refs.get(e["robot"], e["robot"]), e["base"], seam))
    return out


def closest_one(target: tuple, threads: int = 0) -> dict:
    case_file, case, robot, engine_robot, base, seam = target
    r = closest_feasible(load_case_cached(case_file), engine_robot, base, seam, "front", threads=threads)
    out = {"case": case, "robot": robot, "base": base, "seam": seam, "found": r is not None}
    if r is not None:
        out.update(camera=r.camera, tilt_deg=round_float(r.tilt_deg), drag_deg=round_float(r.drag_deg),
                   speed_cm_min=round_float(r.speed_cm_min), corner_transition_m=round_float(r.corner_transition_m),
                   end_transition_m=round_float(r.end_transition_m),
                   changed=list(r.changed), distance=round_float(r.distance),
                   criterion_value=round_float(r.result.criterion.value), feasible_postures=sorted(r.feasible_postures))
    return out


def _run(tasks: list[tuple], jobs: int, progress, pool=None, threads: int | None = None):
    fn = partial(closest_one, threads=(0 if jobs <= 1 else 1) if threads is None else threads)
    for x in pool_map(fn, tasks, jobs if len(tasks) > 1 else 1, pool):
        # Counted before the yield, as in study.run.execute: a consumer that stops at
        # the last result never resumes the generator.
        if progress:
            progress(1)
        yield x


def relax_entry(e: dict, found: dict) -> dict:
    """A base entry of criteria 4 and 5 counted with each seam at its closest feasible
    parameters (the defaults where they work): the same fields as e["kept"]."""
    per_seam = {}
    for s in e["seams"]:
        if s in e["kept"]["seams_done"]:
            per_seam[s] = e["kept"]["feasible_postures"][s]
        else:
            f = found.get((e["case"], e["robot"], e["base"], s))
            per_seam[s] = f["feasible_postures"] if f and f["found"] else []
    done = [s for s in e["seams"] if per_seam[s]]
    postures = sum(len(v) for v in per_seam.values())
    return {"value": float(len(done) if e["criterion"] == "feasible_quarters" else postures), "seams_done": done,
            "postures_per_seam": {s: len(v) for s, v in per_seam.items()}, "feasible_postures": per_seam,
            "similar": postures, "posture": " ".join(f"{s}:{v[0]}" for s, v in per_seam.items() if v) or None,
            "camera": None, "seam": None}


def add_relaxed(study: Study, jobs: int = 1, progress=None, pool=None, threads: int | None = None) -> list[dict]:
    """Search the closest parameters for :func:`targets` (into study.closest), add the
    relaxed counts to the base entries and summaries of criteria 4 and 5, and say in each
    summary which counts the morphology comparison uses (``compared_on``)."""
    found = sorted(_run(targets(study), jobs, progress, pool, threads),
                   key=lambda x: (x["case"], x["robot"], x["base"], x["seam"]))
    study.closest = found
    by_key = {(x["case"], x["robot"], x["base"], x["seam"]): x for x in found}
    for e in study.bases:
        if e["criterion"] in COUNTS:
            e["relaxed"] = relax_entry(e, by_key)
    for s in study.summary:
        s["compared_on"] = COMPARED_ON.get(s["criterion"], "defaults")
        if s["criterion"] not in COUNTS:
            continue
        mine = [e for e in study.bases if (e["case"], e["robot"]) == (s["case"], s["robot"])]
        best = min(mine, key=lambda e: (-len(e["relaxed"]["seams_done"]), -e["relaxed"]["value"], e["base"]),
                   default=None)
        s["best_base_relaxed"] = best and best["base"]
        s["criterion_value_relaxed"] = best["relaxed"]["value"] if best else 0.0
        done = {e["base"]: set(e["relaxed"]["seams_done"]) for e in mine}
        seams = mine[0]["seams"] if mine else []
        s["one_base_does_all_relaxed"] = sorted(b for b, d in done.items() if set(seams) <= d)
        s["fewest_bases_relaxed"] = fewest_bases(done, seams)
    study.settings["relaxed"] = True
    return found


__all__ = ["COMPARED_ON", "add_relaxed", "closest_one", "relax_entry", "targets"]
