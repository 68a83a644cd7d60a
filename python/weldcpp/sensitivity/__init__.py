"""How much of each verdict is the robot, and how much our model (spec/uncertainty.md;
docs/sensitivity.md): the study's criterion of every (case, robot) evaluated over the box
of the uncertain parameters, one-at-a-time, Morris or Sobol.

The pipeline, top to bottom: :func:`plan` (each case's box, weldcpp.sensitivity.box; its
points, .design; one task per point and robot, .tasks), :func:`run` (the tasks on
weldcpp.execution, with the result store: a killed run resumes where it stopped), then
per case the analysis (.analyse). :class:`Sensitivity` holds what sensitivity.json holds.

>>> p = weldcpp.sensitivity.plan(["case4"], ["puma_like", "ur_like"], method="oat")
>>> s = weldcpp.sensitivity.run(p, jobs=2)
>>> s.cases[0]["nominal"]["winners"], s.cases[0]["flip"]
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .. import robots as registry
from ..execution import RunStats, run_tasks
from ..file_names import NameClash, check_distinct
from .analyse import analyse
from .box import Factor, SensitivityError, box
from .design import METHODS, nominal_point, points
from .tasks import SensitivityTask, run_batch, task_key


@dataclass
class CasePlan:
    case: str  # the case id
    case_file: str
    criterion: str
    factors: list[Factor]
    points: list[dict]
    nominal: dict
    keys: dict = field(default_factory=dict)  # (point index or "nominal", robot) -> task key


@dataclass
class Plan:
    settings: dict
    robots: list[str]  # names
    reference: str
    cases: list[CasePlan]
    tasks: dict  # key -> SensitivityTask


@dataclass
class Sensitivity:
    settings: dict
    cases: list[dict]
    stats: RunStats | None = None

    def to_json(self) -> dict:
        return {"settings": self.settings, "cases": self.cases}


def _task(case_file: str, robot_ref: str, factors: list[Factor], point: dict, settings: dict) -> SensitivityTask:
    scope = {f.name: f.scope for f in factors}
    return SensitivityTask(case_file, robot_ref,
                           tuple(sorted((n, v) for n, v in point.items() if scope[n] == "case")),
                           tuple(sorted((n, v) for n, v in point.items() if scope[n] == "robot")),
                           settings["spin_step_deg"], settings["torque_model"])


def plan(cases=None, robots=None, parameters=None, method: str = "oat", samples: int | None = None, seed: int = 0,
         reference: str | None = None, spin_step_deg: float = 10.0, torque_model: str = "static") -> Plan:
    """The tasks of an analysis: ``cases`` (ids or files; default the bundled five),
    ``robots`` (names, 'all', 'paper' or URDF paths; default the paper's two arms, whose
    comparison the paper makes), ``parameters`` (names; default every factor of each box).
    SensitivityError (or StudyError) for a bad argument, before any evaluation."""
    from ..study import StudyError, case_ids, choose_reference, load_case_cached, resolve_case

    if method not in METHODS:
        raise SensitivityError(f"unknown method {method!r}; methods: {', '.join(METHODS)}")
    try:
        chosen = registry.select(list(robots) if robots else ["puma_like", "ur_like"])
    except registry.RobotError as e:
        raise StudyError(str(e)) from None
    names = [r.name for r in chosen]
    try:
        reference = choose_reference(sorted(names), reference)
    except ValueError as e:
        raise SensitivityError(str(e)) from None
    settings = {"method": method, "samples": samples, "seed": seed, "robots": sorted(names), "reference": reference,
                "parameters": sorted(parameters) if parameters else "all", "spin_step_deg": spin_step_deg,
                "torque_model": torque_model}
    refs = [r.ref for r in chosen]
    try:  # issue 30: a case's plot is named by its id
        check_distinct([load_case_cached(str(resolve_case(n))).id for n in cases or list(case_ids())], "cases")
    except NameClash as e:
        raise SensitivityError(str(e)) from None
    out, tasks, known = [], {}, set()
    for name in cases or list(case_ids()):
        file = str(resolve_case(name))
        case = load_case_cached(file)
        factors = box(case, refs)
        known |= {f.name for f in factors}
        if parameters:
            factors = [f for f in factors if f.name in parameters]
        if not factors:
            continue
        cp = CasePlan(case.id, file, case.criterion.name, factors, points(method, factors, samples, seed),
                      nominal_point(factors))
        for i, point in [("nominal", cp.nominal), *enumerate(cp.points)]:
            for r in chosen:
                t = _task(file, r.ref, factors, point, settings)
                key = task_key(t)
                tasks[key] = t
                cp.keys[(i, r.name)] = key
        out.append(cp)
    for p in parameters or ():
        if p not in known:
            raise SensitivityError(f"unknown parameter {p!r}; parameters of the selected cases: "
                                   f"{', '.join(sorted(known))}")
    if not out:
        raise SensitivityError("no case has a parameter to vary")
    settings["cases"] = [cp.case for cp in out]
    return Plan(settings, sorted(names), reference, out, tasks)


def run(p: Plan, *, jobs: int = 0, scheduler: str | None = None, client=None, store=None,
        progress=None) -> Sensitivity:
    """Evaluate the plan's tasks (weldcpp.execution.run_tasks: ``jobs`` 0 in this process,
    else a Dask LocalCluster or ``scheduler``; results from and into ``store``) and analyse
    each case. The result does not depend on where or in which order the tasks ran."""
    # One task a batch: a task is a whole study of a case (0.1-10 s), so Dask's few ms per
    # future do not matter, and single tasks let the workers share out the slow ones (the
    # relaxed counts of case 5) instead of one worker getting a batch of them.
    results, stats = run_tasks(p.tasks, run_batch, store=store, jobs=jobs, scheduler=scheduler, client=client,
                               progress=progress, batch_size=1)
    cases = []
    def at(cp: CasePlan, i) -> dict:
        return {r: results[cp.keys[(i, r)]]["value"] for r in p.robots}

    for cp in p.cases:
        first = results[cp.keys[("nominal", p.robots[0])]]
        cases.append(analyse(cp.case, first["criterion"], first["unit"], p.settings["method"], cp.factors,
                             cp.points, [at(cp, i) for i in range(len(cp.points))], at(cp, "nominal"), p.robots,
                             p.reference, p.settings["seed"]))
    return Sensitivity(dict(p.settings), cases, stats)


__all__ = ["CasePlan", "Factor", "Plan", "Sensitivity", "SensitivityError", "plan", "run"]
