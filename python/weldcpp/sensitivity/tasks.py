"""One sensitivity evaluation (spec/uncertainty.md "The analysis"): a case and a robot at
one point of the box, a task on the execution layer placement uses (weldcpp.execution:
Dask, the SQLite store, resumable). It runs the study's own pipeline (weldcpp.study) on the
varied case (a case reference, weldcpp.study.plan.case_ref) and the varied robot
(weldcpp.robot_uncertainty.variant), so that its value is what ``weldcpp study`` would
report for them: the criterion value the comparison uses."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass

from .. import robot_uncertainty, robots
from ..placement.tasks import PACKAGE_VERSION, case_digest, file_digest


@dataclass(frozen=True)
class SensitivityTask:
    case_file: str
    robot: str  # a bundled name or a URDF path (weldcpp.robots.RobotInfo.ref)
    case_values: tuple  # ((name, value), ...) of the case's parameters
    robot_values: tuple  # ((name, value), ...) of the robot's
    spin_step_deg: float = 10.0
    torque_model: str = "static"


def task_key(task: SensitivityTask) -> str:
    """A SHA-256 of what decides the result: the case file's and its meshes' contents, the
    robot's name and URDF contents, the values and the package version (not the paths)."""
    fields = asdict(task)
    fields.pop("case_file")
    info = robots.info(task.robot)
    fields.update(kind="sensitivity", case=case_digest(task.case_file), robot=info.name,
                  robot_file=file_digest(str(info.path)), version=PACKAGE_VERSION)
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()


def run_task(task: SensitivityTask) -> dict:
    """{"value", "criterion", "unit"} of the task's case and robot (the study's summary row)."""
    from ..study import KEPT, case_ref, compared_value, load_case_cached, run_study
    from ..study.relaxed import COMPARED_ON

    robot = robot_uncertainty.variant(task.robot, dict(task.robot_values))
    ref = case_ref(task.case_file, dict(task.case_values))

    # The relaxed counts only where the comparison uses them (spec/welding.md: case 5), and
    # only the camera kept: the compared value needs no free spin.
    relaxed = load_case_cached(ref).criterion.name in COMPARED_ON
    # One engine thread: the tasks run side by side in the workers, which share the cores
    # (with every core each, two workers ran each task 1.46x slower: a 1.39x speed-up).
    study = run_study([ref], [robot.ref], cameras=list(KEPT), jobs=1, relaxed=relaxed,
                      spin_step_deg=task.spin_step_deg, torque_model=task.torque_model, threads=1)
    row = study.summary[0]
    return {"value": float(compared_value(row)), "criterion": row["criterion"], "unit": row["unit"]}


def run_batch(batch: list) -> list:
    """(key, result, seconds) of each (key, task): Dask runs batches (weldcpp.execution)."""
    import time

    out = []
    for key, task in batch:
        t0 = time.perf_counter()
        out.append((key, run_task(task), time.perf_counter() - t0))
    return out


__all__ = ["SensitivityTask", "run_batch", "run_task", "task_key"]
