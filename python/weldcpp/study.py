"""The study: every (case, robot, base, seam, camera) evaluated, then aggregated into the
case criteria, the best base and posture per (case, robot), and the morphology comparison
(spec/welding.md "Criteria of the application cases").

>>> study = weldcpp.study.run_study(["case1"], jobs=1)
>>> study.summary[0]["best_base"], study.summary[0]["relative_pct"]

Conventions (stated in the README):
- "camera kept" is the best of the front and behind options (spec/welding.md: the camera
  kept in line, in front of or behind the weld pool); "free" is the best of all three
  options (front, behind, free spin): without the constraint any spin is allowed.
- The criterion seams: for criteria 1-3 the seam welded in one go (a chain that contains
  other seams, e.g. case 3's "1" around the rib's end), else the case's seams (value: the
  best); for criteria 4 and 5 every seam that is not a chain of others (a chain is
  reported but not counted).
- Joints are numbered from 1 in the study's records and tables, as in failure reasons.
"""

from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass, field
from functools import cache, partial
from pathlib import Path

import numpy as np

from . import interrupts
from . import robots as _robots
from .cases import Case, bundled, load_case
from .comparison import CANDIDATE, REFERENCE, compare, compared_value, relative_pct
from .evaluation import TORQUE_MODELS, bundled_robot, evaluate
from .workers import worker_pool

CAMERAS = ("front", "behind", "free")
KEPT = ("front", "behind")
SINGLE_SEAM = ("max_weldable_height", "max_weldable_length", "max_cartesian_speed")
# issue 16: the free spin's candidate step. Above 180 deg there is no second candidate (the
# engine's bound); below 0.5 deg, the path's own rotation limit (spec/welding.md
# max_rotation_deg), a finer grid only multiplies the work (1e-6 deg would never end).
SPIN_STEP_RANGE_DEG = (0.5, 180.0)
DIGITS = 6  # floats in study.json are rounded so that the file reads well and diffs cleanly


class StudyError(ValueError):
    """A bad study argument (unknown case, robot, base, seam or camera); one line."""


def _round(x):
    if x is None:
        return None
    x = float(x)
    if not math.isfinite(x):
        return None  # JSON has no NaN or infinity
    return round(x, DIGITS) + 0.0  # + 0.0 turns -0.0 into 0.0


# --- cases -----------------------------------------------------------------------------

def case_ids() -> dict[str, Path]:
    """Bundled case ids (case1 ... case5) -> case file."""
    return {p.name.split("_")[0]: p for p in bundled()}


def resolve_case(name: str) -> Path:
    """A bundled case id or an existing case file; StudyError otherwise."""
    ids = case_ids()
    if name in ids:
        return ids[name]
    if Path(name).is_file():
        return Path(name).resolve()
    raise StudyError(f"unknown case {name!r}; bundled cases: {', '.join(ids)} (or a case file path)")


@cache
def _load(path: str) -> Case:
    # One Case (and so one collision scene, see evaluation.scene_of) per process.
    return load_case(path)


def _endpoints(seg) -> tuple:
    pts = seg.evaluate(np.array([0.0, seg.length]))[0]
    return tuple(np.round(pts, 9).ravel())


def chains(case: Case) -> set[str]:
    """Seams that are chains of other seams: they hold every segment of another seam."""
    segs = {n: [_endpoints(s) for s in case.seam(n).segments] for n in case.seams}
    return {n for n in case.seams
            if len(segs[n]) > 1 and any(m != n and all(e in segs[n] for e in segs[m]) for m in case.seams)}


def criterion_seams(case: Case) -> list[str]:
    """The seams a case's criterion is judged on (module docstring)."""
    ch = chains(case)
    if case.criterion.name in SINGLE_SEAM:
        return [s for s in case.seams if s in ch] or list(case.seams)
    return [s for s in case.seams if s not in ch]


# --- runs ------------------------------------------------------------------------------

@dataclass(frozen=True)
class RunSpec:
    case_file: str
    case: str
    robot: str
    base: str
    seam: str
    camera: str
    spin_step_deg: float = 10.0
    torque_model: str = "static"  # weldcpp.evaluate: which torques the torque rule checks

    @property
    def key(self) -> tuple:
        return (self.case, self.robot, self.base, self.seam, self.camera)


def plan(cases=None, robots=None, bases=None, seams=None, cameras=None, spin_step_deg: float = 10.0,
         torque_model: str = "static") -> list[RunSpec]:
    """Every run of the study, in a fixed order; unknown names raise StudyError. ``bases``
    and ``seams`` filter each case's (a name must exist in at least one selected case)."""
    lo, hi = SPIN_STEP_RANGE_DEG
    if not (isinstance(spin_step_deg, (int, float)) and lo <= spin_step_deg <= hi):  # NaN fails too
        raise StudyError(f"spin_step_deg: expected a step in [{lo:g}, {hi:g}] degrees, got {spin_step_deg!r}")
    if torque_model not in TORQUE_MODELS:
        raise StudyError(f"unknown torque model {torque_model!r}; torque models: {', '.join(TORQUE_MODELS)}")
    files = [resolve_case(c) for c in (cases or list(case_ids()))]
    robots = list(robots or (REFERENCE, CANDIDATE))
    for r in robots:
        if r not in _robots.names():
            raise StudyError(f"unknown robot {r!r}; bundled robots: {', '.join(_robots.names())}")
    cameras = list(cameras or CAMERAS)
    for c in cameras:
        if c not in CAMERAS:
            raise StudyError(f"unknown camera {c!r}; cameras: {', '.join(CAMERAS)}")
    loaded = [_load(str(f)) for f in files]
    for what, names, have in (("base", bases, lambda c: c.bases), ("seam", seams, lambda c: c.seams)):
        for n in names or ():
            if not any(n in have(c) for c in loaded):
                known = sorted({x for c in loaded for x in have(c)})
                raise StudyError(f"unknown {what} {n!r}; {what}s of the selected cases: {', '.join(known)}")
    specs = []
    for f, c in zip(files, loaded):
        for r, b, s, cam in itertools.product(robots, c.bases, c.seams, cameras):
            if (bases and b not in bases) or (seams and s not in seams):
                continue
            specs.append(RunSpec(str(f), c.id, r, b, s, cam, spin_step_deg, torque_model))
    return specs


def _failure(f) -> dict | None:
    """The first failure: its rule, what it concerns (``what`` as weldcpp.evaluation words
    it: "joint 2", "link2 - pedestal", "elbow"; also split into ``joint``, 1-based, for the
    joint limit, speed and torque rules and ``pair`` for a collision) and its arc length."""
    if f is None:
        return None
    joint = int(f.what.split()[-1]) if f.rule in ("joint limit", "speed", "torque") else None
    pair = f.what.split(" - ") if f.rule == "collision" else None
    return {"rule": f.rule, "what": f.what, "joint": joint, "pair": pair, "s_m": _round(f.s)}


def _joint(j) -> int | None:
    return None if j is None or j < 0 else int(j) + 1


def posture_record(spec: RunSpec, res, p) -> dict:
    """One study.json record: a posture of one run (the issue's fields, plus its feasible
    fraction, the arc-length interval it keeps, and whether it is the run's best)."""
    s = res.path.s
    return {
        "case": spec.case, "robot": spec.robot, "base": spec.base, "seam": spec.seam, "camera": spec.camera,
        "posture": p.label, "feasible": bool(p.feasible), "criterion": res.criterion.name,
        "criterion_value": _round(p.criterion_value), "best": res.best is p,
        "feasible_fraction": _round(p.feasible_fraction),
        "interval_s_m": None if p.interval is None else [_round(s[p.interval[0]]), _round(s[p.interval[1]])],
        "qd_mean_pct": _round(p.qd_mean_pct), "tau_mean_pct": _round(p.tau_mean_pct),
        "qd_max_pct": _round(p.qd_max_pct), "qd_max_joint": _joint(p.qd_max_joint),
        "tau_max_pct": _round(p.tau_max_pct), "tau_max_joint": _joint(p.tau_max_joint),
        "first_failure": _failure(p.first_failure),
        # issue 15: the dynamic torques over the same samples, and the largest dynamic-minus-
        # static difference (N·m; % of the joint's limit, and its joint).
        "tau_dyn_mean_pct": _round(p.tau_dyn_mean_pct), "tau_dyn_max_pct": _round(p.tau_dyn_max_pct),
        "tau_dyn_max_joint": _joint(p.tau_dyn_max_joint), "tau_diff_max_nm": _round(p.tau_diff_max_nm),
        "tau_diff_max_pct": _round(p.tau_diff_max_pct), "tau_diff_max_joint": _joint(p.tau_diff_max_joint),
    }


def run_record(spec: RunSpec, res) -> dict:
    """One run: its criterion (the best posture's value and the similar count)."""
    c = res.criterion
    return {
        "case": spec.case, "robot": spec.robot, "base": spec.base, "seam": spec.seam, "camera": spec.camera,
        "criterion": c.name, "value": _round(c.value), "unit": c.unit, "similar": int(c.similar),
        "postures": len(res.postures), "feasible_postures": sum(p.feasible for p in res.postures),
        "best_posture": res.best.label if res.best else None,
        "details": {k: (_round(v) if isinstance(v, (float, np.floating)) else v) for k, v in sorted(c.details.items())},
        "seam_length_m": _round(res.path.s[-1]) if len(res.path.s) else 0.0,
    }


def profile_of(res, p) -> dict:
    """Joint speeds and torques of a posture in % of the limits along the arc length, for
    the plots (not stored in study.json)."""
    r = bundled_robot(res.robot, "contact_tip")  # the evaluation's own, loaded once per process
    return {"s": np.asarray(res.path.s), "qd_pct": 100 * np.abs(p.qd) / r.speed_limits,
            "tau_pct": 100 * np.abs(p.tau) / r.torque_limits, "rules": np.asarray(p.rules),
            "label": p.label, "failure": None if p.first_failure is None else str(p.first_failure)}


def run_one(spec: RunSpec, threads: int = 0) -> tuple[list[dict], dict, dict | None]:
    """Evaluate one run: (posture records, run record, best posture's profile)."""
    res = evaluate(_load(spec.case_file), spec.robot, spec.base, spec.seam, spec.camera,
                   spin_step_deg=spec.spin_step_deg, threads=threads, torque_model=spec.torque_model)
    records = [posture_record(spec, res, p) for p in res.postures]
    return records, run_record(spec, res), (profile_of(res, res.best) if res.best is not None else None)


# --- aggregation -----------------------------------------------------------------------

def _feasible_labels(records_by_run, key_prefix, cameras) -> set[str]:
    return {r["posture"] for cam in cameras for r in records_by_run.get(key_prefix + (cam,), []) if r["feasible"]}


def _fewest_bases(done: dict[str, set], needed: list[str]) -> list[str] | None:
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
            summary[f"fewest_bases_{mode}"] = _fewest_bases(done, seams)
    return bases_out, summary


# --- the study -------------------------------------------------------------------------

@dataclass
class Study:
    settings: dict
    records: list[dict]
    runs: list[dict]
    bases: list[dict]
    summary: list[dict]
    closest: list[dict] = field(default_factory=list)  # weldcpp.relaxed: closest parameters per failing seam
    dynamics: list[dict] = field(default_factory=list)  # weldcpp.dynamics: dynamic-minus-static per (case, robot)
    placement: dict | None = None  # weldcpp.placement.study_section (study --placement only)
    profiles: dict = field(default_factory=dict)  # run key -> profile of its best posture
    case_paths: dict = field(default_factory=dict)  # case id -> case file (not in study.json)

    def to_json(self) -> dict:
        out = {"settings": self.settings, "records": self.records, "runs": self.runs, "bases": self.bases,
               "summary": self.summary, "closest": self.closest, "dynamics": self.dynamics}
        if self.placement is not None:  # only with --placement: the default study.json is unchanged
            out["placement"] = self.placement
        return out


def _sort_key(r: dict) -> tuple:
    return (r["case"], r["robot"], r["base"], r["seam"], CAMERAS.index(r["camera"]), r.get("posture", ""))


def pool_map(fn, items: list, jobs: int, pool=None, chunksize: int = 1):
    """fn over items, in order: in this process when jobs <= 1, else in ``pool`` (a
    ProcessPoolExecutor shared by the study's stages, so that its workers keep the cases and
    scenes they have loaded) or a pool of its own."""
    # interrupts.checked: a stop whose KeyboardInterrupt was swallowed ends the loop.
    if jobs <= 1:
        yield from interrupts.checked(map(fn, items))
    elif pool is not None:
        yield from interrupts.checked(pool.map(fn, items, chunksize=chunksize))
    else:
        with worker_pool(jobs) as own:  # stops its workers on an interrupt (weldcpp.workers)
            yield from interrupts.checked(own.map(fn, items, chunksize=chunksize))


def execute(specs: list[RunSpec], jobs: int = 1, progress=None, pool=None):
    """Run the specs (in worker processes when jobs > 1), yielding results in spec order."""
    # Chunks keep one case per worker for a while (its scene is loaded once per process);
    # each worker evaluates on one thread, the processes share the cores.
    fn = run_one if jobs <= 1 else partial(run_one, threads=1)
    for out in pool_map(fn, specs, jobs, pool, chunksize=max(1, len(specs) // (8 * jobs))):
        yield out
        if progress:
            progress(1)


def run_study(cases=None, robots=None, bases=None, seams=None, cameras=None, *, jobs: int = 1,
              spin_step_deg: float = 10.0, relaxed: bool = True, progress=None, relaxed_progress=None, pool=None,
              torque_model: str = "static") -> Study:
    """Plan, run and aggregate a study; see :func:`plan` for the arguments. With ``relaxed``
    (the default), also the closest feasible parameters of every failing criterion seam and
    the relaxed counts of criteria 4 and 5 (weldcpp.relaxed). The dynamic-minus-static
    torques of each (case, robot)'s best posture go into ``dynamics`` (weldcpp.dynamics).
    With ``jobs`` > 1 every stage runs in one pool of worker processes (``pool``, or one
    made here)."""
    if pool is None and jobs > 1:
        with worker_pool(jobs) as own:
            return run_study(cases, robots, bases, seams, cameras, jobs=jobs, spin_step_deg=spin_step_deg,
                             relaxed=relaxed, progress=progress, relaxed_progress=relaxed_progress, pool=own,
                             torque_model=torque_model)
    specs = plan(cases, robots, bases, seams, cameras, spin_step_deg, torque_model)
    records, runs, profiles = [], [], {}
    for spec, (recs, run, prof) in zip(specs, execute(specs, jobs, progress, pool)):
        records += recs
        runs.append(run)
        if prof is not None:
            profiles[spec.key] = prof
    records.sort(key=_sort_key)
    runs.sort(key=_sort_key)
    files = {s.case: s.case_file for s in specs}
    robots_used = sorted({s.robot for s in specs})
    bases_out, summary = [], []
    for cid in sorted(files):
        case = _load(files[cid])
        for robot in robots_used:
            rr = [r for r in runs if r["case"] == cid and r["robot"] == robot]
            if not rr:
                continue
            b, s = aggregate(case, robot, rr, [r for r in records if r["case"] == cid and r["robot"] == robot])
            bases_out += b
            summary.append(s)
    settings = {"cases": sorted(files), "robots": robots_used,
                "cameras": sorted({s.camera for s in specs}, key=CAMERAS.index),
                "bases": sorted(set(bases)) if bases else "all", "seams": sorted(set(seams)) if seams else "all",
                "spin_step_deg": spin_step_deg, "collisions": True, "relaxed": False, "torque_model": torque_model,
                "case_files": {cid: os.path.basename(f) for cid, f in sorted(files.items())}}
    study = Study(settings, records, runs, bases_out, summary, profiles=profiles, case_paths=dict(sorted(files.items())))
    from .dynamics import add_dynamics  # it builds on this module

    add_dynamics(study)
    if relaxed:
        from .relaxed import add_relaxed  # it builds on this module

        add_relaxed(study, jobs, relaxed_progress, pool)
    compare(study.summary)
    return study


__all__ = ["CAMERAS", "KEPT", "RunSpec", "Study", "StudyError", "aggregate", "chains", "compare", "compared_value",
           "criterion_seams", "plan", "relative_pct", "run_one", "run_study"]
