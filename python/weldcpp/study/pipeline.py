"""The study, top to bottom (spec/welding.md "Criteria of the application cases"): plan the
runs (weldcpp.study.plan), evaluate them (run), aggregate each (case, robot) into its base
entries and summary (aggregate), add the dynamic-minus-static torques (dynamics) and the
closest feasible parameters with the relaxed counts (relaxed), then the morphology
comparison (compare). :class:`Study` holds what study.json holds."""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from ..workers import worker_pool
from .aggregate import aggregate
from .compare import choose_reference, compare
from .dynamics import add_dynamics
from .plan import CAMERAS, StudyError, load_case_cached, plan
from .relaxed import add_relaxed
from .run import execute


@dataclass
class Study:
    settings: dict
    records: list[dict]
    runs: list[dict]
    bases: list[dict]
    summary: list[dict]
    closest: list[dict] = field(default_factory=list)  # study.relaxed: closest parameters per failing seam
    dynamics: list[dict] = field(default_factory=list)  # study.dynamics: dynamic-minus-static per (case, robot)
    placement: dict | None = None  # weldcpp.placement.study_section (study --placement only)
    profiles: dict = field(default_factory=dict)  # run key -> profile of its best posture
    case_paths: dict = field(default_factory=dict)  # case id -> case file (not in study.json)
    # robot name -> what the engine loads it by (a user's URDF path; not in study.json)
    robot_refs: dict = field(default_factory=dict)
    comparison: list[dict] = field(default_factory=list)  # study.compare.rank: the robots ranked per case
    sensitivity: dict | None = None  # weldcpp.sensitivity.study_section (study --sensitivity only)

    def to_json(self) -> dict:
        out = {"settings": self.settings, "records": self.records, "runs": self.runs, "bases": self.bases,
               "summary": self.summary, "closest": self.closest, "dynamics": self.dynamics,
               "comparison": self.comparison}
        if self.placement is not None:  # only with --placement: the default study.json is unchanged
            out["placement"] = self.placement
        if self.sensitivity is not None:  # likewise with --sensitivity
            out["sensitivity"] = self.sensitivity
        return out

    # Issue 28: the tables as pandas DataFrames (weldcpp.frames; pandas is the "frames" extra).
    TABLES = ("summary", "records", "runs", "bases", "comparison", "closest", "dynamics")

    def to_dataframe(self, table: str = "summary"):
        """A study.json table as a pandas DataFrame, one row per JSON row, the columns named
        as its keys (default: the summary, one row per (case, robot); see TABLES)."""
        from ..frames import frame

        if table not in self.TABLES:
            raise ValueError(f"table: expected one of {', '.join(self.TABLES)}, got {table!r}")
        return frame(getattr(self, table))

    def records_frame(self):
        """The posture records (one row per posture of every run) as a DataFrame."""
        return self.to_dataframe("records")

    def _repr_html_(self) -> str:
        # A notebook shows the verdict: per case the ranking and winner (weldcpp.notebook).
        from ..notebook import study_html

        return study_html(self)


def _sort_key(r: dict) -> tuple:
    return (r["case"], r["robot"], r["base"], r["seam"], CAMERAS.index(r["camera"]), r.get("posture", ""))


def run_study(cases=None, robots=None, bases=None, seams=None, cameras=None, *, jobs: int = 1,
              spin_step_deg: float = 10.0, relaxed: bool = True, progress=None, relaxed_progress=None, pool=None,
              torque_model: str = "static", reference: str | None = None, threads: int | None = None) -> Study:
    """Plan, run and aggregate a study; see :func:`plan` for the arguments (``robots``: names,
    'all', 'paper' or URDF paths; default the paper's three morphologies). ``reference``: the
    robot the others are compared with (default the PUMA-like arm, as in the paper, when it
    is in the study; study.compare.choose_reference). With ``relaxed``
    (the default), also the closest feasible parameters of every failing criterion seam and
    the relaxed counts of criteria 4 and 5 (weldcpp.study.relaxed). The dynamic-minus-static
    torques of each (case, robot)'s best posture go into ``dynamics`` (weldcpp.study.dynamics).
    With ``jobs`` > 1 every stage runs in one pool of worker processes (``pool``, or one
    made here). ``threads``: the engine's threads per evaluation (default every core with
    ``jobs`` 1, else 1 per worker; a caller that is itself one of many workers, as a
    sensitivity task, passes 1)."""
    if pool is None and jobs > 1:
        with worker_pool(jobs) as own:
            return run_study(cases, robots, bases, seams, cameras, jobs=jobs, spin_step_deg=spin_step_deg,
                             relaxed=relaxed, progress=progress, relaxed_progress=relaxed_progress, pool=own,
                             torque_model=torque_model, reference=reference, threads=threads)
    # 1. plan, 2. run: the records of every posture and run, in a fixed order.
    specs = plan(cases, robots, bases, seams, cameras, spin_step_deg, torque_model)
    try:
        reference = choose_reference(sorted({s.robot for s in specs}), reference)
    except ValueError as e:
        raise StudyError(str(e)) from None
    records, runs, profiles = [], [], {}
    for spec, (recs, run, prof) in zip(specs, execute(specs, jobs, progress, pool, threads)):
        records += recs
        runs.append(run)
        if prof is not None:
            profiles[spec.key] = prof
    records.sort(key=_sort_key)
    runs.sort(key=_sort_key)
    # 3. aggregate: per (case, robot), its base entries and summary.
    files = {s.case: s.case_file for s in specs}
    robots_used = sorted({s.robot for s in specs})
    bases_out, summary = [], []
    for cid in sorted(files):
        case = load_case_cached(files[cid])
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
                "reference": reference,
                "case_files": {cid: os.path.basename(f) for cid, f in sorted(files.items())}}
    study = Study(settings, records, runs, bases_out, summary, profiles=profiles,
                  case_paths=dict(sorted(files.items())), robot_refs={s.robot: s.engine_robot for s in specs})
    # 4. the dynamic-minus-static torques of the best postures; 5. the closest parameters
    # and relaxed counts; 6. the morphology comparison, on the values each case uses, and
    # the robots ranked per case.
    add_dynamics(study)
    if relaxed:
        add_relaxed(study, jobs, relaxed_progress, pool, threads)
    study.comparison = compare(study.summary, reference)
    return study


__all__ = ["Study", "run_study"]
