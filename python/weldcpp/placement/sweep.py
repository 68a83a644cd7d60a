"""One (case, base): the neighbourhood grid of each robot, the optimum of each asked for,
and each robot's verdicts against a reference robot (spec/placement.md). Every placement's
seams and cameras are tasks (weldcpp.placement.tasks) run through weldcpp.execution,
stored in a ResultStore.

Robots are bundled names or URDF paths (weldcpp.robots); the sweep names them by
``robots.info(r).name`` (``PlacementSweep.robots``, ``share``, ``verdicts``) and gives the
engine ``RobotPlacement.ref``. With the reference among the robots, every other robot has
``share[robot]`` ({"win", "tie", "loss"}: over the grid, against the reference on the same
placements) and ``verdicts[robot]`` ({"at_base", "neighbourhood", "fragile"} and, where both
were optimised, "optimum"); with one robot, or the reference not swept, both are empty.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import robots as _robots
from ..evaluation import criterion_unit
from ..execution import client_for, close_client, run_tasks
from ..study.compare import choose_reference
from ..study.plan import criterion_seams
from . import neighbourhood as nb
from .mount import Mount
from .optimise import BUDGET, Optimum, cma_optimum, search_bounds
from .tasks import PlacementTask, load_case_cached, mount_cached, run_batch, run_task, task_key


@dataclass
class RobotPlacement:
    """One robot's three figures at one base: ``values[i, j]`` is the criterion at placement
    (u[i], v[j]); ``reasons[i, j]`` "base" where the placement itself is infeasible."""

    robot: str
    values: np.ndarray
    reasons: np.ndarray
    figures: dict
    optimum: Optimum | None = None
    optimum_rechecked: float | None = None
    optimum_xyz: list | None = None
    ref: str = ""  # what the engine loads (a user's URDF path); "" : the name

    def __post_init__(self):
        self.ref = self.ref or self.robot


@dataclass
class PlacementSweep:
    case: str
    title: str
    base: str
    criterion: str
    unit: str
    mount: Mount
    seams: list[str]
    cameras: list[str]
    u: np.ndarray
    v: np.ndarray
    robots: dict[str, RobotPlacement]
    reference: str | None = None  # the robot the others are compared with, when it was swept
    share: dict = field(default_factory=dict)  # robot -> {"win", "tie", "loss"} against the reference
    verdicts: dict = field(default_factory=dict)  # robot -> {"at_base", "neighbourhood", "optimum", "fragile"}
    stats: list = field(default_factory=list)  # one weldcpp.execution.RunStats per round of tasks

    @property
    def centre(self) -> tuple[int, int]:
        return (len(self.u) // 2, len(self.v) // 2)

    @property
    def evaluated(self) -> int:
        return sum(s.evaluated for s in self.stats)

    @property
    def from_store(self) -> int:
        return sum(s.from_store for s in self.stats)


def _reach(robot: str) -> float:
    """An upper bound of the arm's reach from its base origin: the DH lengths |d| + |a|, the
    flange-to-contact-tip distance and the longest stick-out the cases allow (0.02 m)."""
    r = _robots.load(robot, tool="contact_tip")
    flange = _robots.load(robot, tool="flange")
    q = np.zeros(6)
    tip = float(np.linalg.norm((np.linalg.inv(flange.fk(q)) @ r.fk(q))[:3, 3]))
    dh = r.dh()
    return float(np.abs(dh[:, 0]).sum() + np.abs(dh[:, 1]).sum() + tip + 0.02)


class _Runner:
    """Rounds of placement tasks on one client and one store; results by placement."""

    def __init__(self, case_file, base, seams, cameras, store, jobs, scheduler, progress, torque_model, client=None):
        self.case_file, self.base, self.seams, self.cameras = case_file, base, seams, cameras
        self.store, self.progress, self.torque_model = store, progress, torque_model
        self.jobs, self.scheduler = jobs, scheduler
        self.own = client is None and (jobs > 0 or scheduler is not None)
        self.client = client_for(jobs, scheduler) if self.own else client
        self.stats = []
        self.criterion = load_case_cached(case_file).criterion.name

    def values(self, robot: str, placements: list[tuple[float, float]]) -> list[tuple[float, str | None]]:
        tasks = {}
        where = {}
        for p in placements:
            for s in self.seams:
                for c in self.cameras:
                    t = PlacementTask(self.case_file, robot, self.base, p[0], p[1], s, c, self.torque_model)
                    k = task_key(t)
                    tasks[k] = t
                    where[k] = (p, s, c)
        results, stats = run_tasks(tasks, run_batch, store=self.store, jobs=self.jobs, client=self.client,
                                   progress=self.progress)
        self.stats.append(stats)
        per = {p: {} for p in placements}
        for k, (p, s, c) in where.items():
            per[p][(s, c)] = results[k]
        return [nb.placement_value(self.criterion, per[p]) for p in placements]

    def close(self):
        if self.own:
            close_client(self.client)


def sweep(case_file: str, base: str, robots, *, reference: str | None = None, seams=None, cameras=("front",),
          span_m: float = nb.SPAN_M, step_m: float = nb.STEP_M, around_deg: float = nb.AROUND_DEG,
          optimise=(), budget: int = BUDGET, store=None, jobs: int = 1, scheduler: str | None = None, client=None,
          progress=None, torque_model: str = "static") -> PlacementSweep:
    """The neighbourhood grid of each robot in ``robots`` (names or URDF paths) at ``base``,
    the optimum of each robot in ``optimise`` and each other robot's share and verdicts
    against ``reference`` (default: the paper's PUMA-like arm when swept, else the first by
    name, as weldcpp.study.compare.choose_reference; none when it is not among ``robots``).
    ``seams`` default: the case's criterion seams (weldcpp.study.criterion_seams). Tasks run
    on ``client`` (a dask.distributed Client), else as weldcpp.execution.run_tasks runs them
    for ``jobs`` and ``scheduler``."""
    # Two robots of one name are a RobotError: results are keyed by it.
    infos = _robots.select([robots] if isinstance(robots, str) else robots)
    refs = {r.name: r.ref for r in infos}
    case = load_case_cached(case_file)
    seams = list(seams or criterion_seams(case))
    mount = mount_cached(case_file, base, infos[0].ref)
    u, v = nb.axes(mount.kind, span_m, step_m, around_deg)
    grid = [(float(a), float(b)) for a in u for b in v]
    runner = _Runner(case_file, base, seams, list(cameras), store, jobs, scheduler, progress, torque_model, client)
    out = PlacementSweep(case.id, case.title, base, case.criterion.name, criterion_unit(case.criterion.name), mount,
                         seams, list(cameras), u, v, {})
    try:
        for name, ref in refs.items():
            vals = runner.values(ref, grid)
            values = np.array([x for x, _ in vals]).reshape(len(u), len(v))
            reasons = np.array([r or "" for _, r in vals], dtype=object).reshape(len(u), len(v))
            out.robots[name] = RobotPlacement(name, values, reasons, nb.summary(values, out.centre), ref=ref)
        for name in _names(optimise, refs):
            _optimise(out, out.robots[name], runner, case, budget)
    finally:
        runner.close()
    out.stats = runner.stats
    out.reference = _reference(reference, refs)
    if out.reference is not None:
        _verdicts(out)
    return out


def _names(items, refs: dict[str, str]) -> list[str]:
    """Robots given by name or by what the engine loads (a URDF path) as the sweep's names."""
    by_ref = {ref: name for name, ref in refs.items()}
    return [x if x in refs else by_ref.get(x) or _robots.info(x).name for x in items]


def _reference(reference: str | None, refs: dict[str, str]) -> str | None:
    """The reference's name when it was swept (a study's reference, or the default one)."""
    if reference is None:
        return choose_reference(sorted(refs), None)
    name = _names([reference], refs)[0]
    return name if name in refs else None


def _optimise(out: PlacementSweep, rp: RobotPlacement, runner: _Runner, case, budget: int) -> None:
    """CMA-ES from the best grid point (ties: the one nearest the paper's base), then the
    optimum re-checked by evaluating it afresh in this process, outside the store."""
    steps = (float(out.u[1] - out.u[0]) if len(out.u) > 1 else nb.STEP_M,
             float(out.v[1] - out.v[0]) if len(out.v) > 1 else nb.STEP_M)
    cells = sorted(np.ndindex(rp.values.shape),
                   key=lambda ij: (-rp.values[ij], (out.u[ij[0]] / steps[0]) ** 2 + (out.v[ij[1]] / steps[1]) ** 2))
    i, j = cells[0]
    seed = (float(out.u[i]), float(out.v[j]))
    points = np.concatenate([case.path(s, camera="front").poses[:, :3, 3] for s in out.seams])
    bounds = search_bounds(out.mount, points, _reach(rp.ref))

    def values_at(placements):
        return [x for x, _ in runner.values(rp.ref, placements)]

    rp.optimum = cma_optimum(values_at, seed, float(rp.values[i, j]), bounds, steps, budget)
    # The re-check at full sampling: the optimum's tasks evaluated again here, every seam
    # and camera, so the reported value never rests on a stored result alone.
    res = {(s, c): run_task(PlacementTask(runner.case_file, rp.ref, out.base, rp.optimum.u, rp.optimum.v, s, c,
                                          runner.torque_model))
           for s in out.seams for c in out.cameras}
    rp.optimum_rechecked = nb.placement_value(out.criterion, res)[0]
    rp.optimum_xyz = [float(x) for x in out.mount.pose(rp.optimum.u, rp.optimum.v)[:3, 3]]


def _verdicts(out: PlacementSweep) -> None:
    """Each robot's share and verdicts against the reference (spec/placement.md)."""
    ref = out.robots[out.reference]
    for name, rp in out.robots.items():
        if name != out.reference:
            out.share[name] = nb.share(rp.values, ref.values)
            out.verdicts[name] = _verdict(out, rp, ref)


def _verdict(out: PlacementSweep, rp: RobotPlacement, ref: RobotPlacement) -> dict:
    c = out.centre
    # The neighbourhood verdict compares the medians; the optimum verdict the optima (where
    # both robots were optimised).
    verdicts = {"at_base": nb.verdict(rp.values[c], ref.values[c]),
                "neighbourhood": nb.verdict(rp.figures["median"], ref.figures["median"])}
    if rp.optimum is not None and ref.optimum is not None:
        verdicts["optimum"] = nb.verdict(rp.optimum_rechecked, ref.optimum_rechecked)
    # The verdict is fragile when one grid step from the paper's base flips it.
    i, j = c
    flips = [nb.verdict(rp.values[a, b], ref.values[a, b]) != verdicts["at_base"]
             for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
             if 0 <= a < len(out.u) and 0 <= b < len(out.v)]
    verdicts["fragile"] = bool(any(flips))
    return verdicts


__all__ = ["PlacementSweep", "RobotPlacement", "sweep"]
