"""Placement tasks (spec/placement.md "Scale"): one evaluation of one seam, with one camera,
by one robot whose base is at one placement on its mount. A task is plain data (it crosses
to Dask workers by pickle) and its key is a hash of everything its result depends on, so
that a stored result is reused exactly when it would be recomputed the same."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from functools import cache
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version
from pathlib import Path

from .. import robots
from ..cases import Case, load_case
from .mount import base_overlaps, mount_of

try:
    PACKAGE_VERSION = _version("weldcpp")
except PackageNotFoundError:  # a source tree that is not installed
    PACKAGE_VERSION = "source"


@dataclass(frozen=True)
class PlacementTask:
    """(case, robot, placement, seam, camera) and the evaluation's parameters. ``u``, ``v``:
    the placement on the base's mount (weldcpp.placement.mount: metres, or metres and degrees
    around a tube)."""

    case_file: str
    robot: str  # what the engine loads: a bundled name or a URDF path (weldcpp.robots.RobotInfo.ref)
    base: str
    u: float
    v: float
    seam: str
    camera: str
    torque_model: str = "static"
    spin_step_deg: float = 10.0


def file_digest(path: str) -> str:
    st = Path(path).stat()  # a file changed in place is hashed again
    return _digest(str(path), st.st_mtime_ns, st.st_size)


@cache
def _digest(path: str, mtime_ns: int, size: int) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def case_digest(case_file: str) -> str:
    """The case file's contents and the mesh files it names (a changed mesh changes the
    scene as much as a changed case file)."""
    case = load_case_cached(case_file)
    meshes = sorted(str(o.path) for o in case.scene_objects.values() if o.path is not None)
    return hashlib.sha256("".join([file_digest(case_file), *map(file_digest, meshes)]).encode()).hexdigest()


def task_key(task: PlacementTask) -> str:
    """The store key: a SHA-256 of the case file's contents (and meshes), the robot's name and
    URDF contents, the placement, the parameters and the package version; not of the case
    file's path, nor of a user's URDF path (``task.robot`` may be one: weldcpp.robots), so
    that a moved file keeps its results and a changed one gets new keys."""
    fields = asdict(task)
    fields.pop("case_file")
    info = robots.info(task.robot)
    fields.update(case=case_digest(task.case_file), robot=info.name, robot_file=file_digest(str(info.path)),
                  version=PACKAGE_VERSION, u=round(task.u, 9) + 0.0, v=round(task.v, 9) + 0.0)
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()


def load_case_cached(case_file: str) -> Case:
    """One Case (so one collision scene, evaluation.scene_of) per worker process and case
    file version: a long-lived Dask worker reads a changed case file again."""
    return _load(str(case_file), file_digest(case_file))


@cache
def _load(case_file: str, digest: str) -> Case:
    return load_case(case_file)


def mount_cached(case_file: str, base: str, robot: str):
    return _mount_of(str(case_file), file_digest(case_file), base, robot)


@cache
def _mount_of(case_file: str, digest: str, base: str, robot: str):
    return mount_of(_load(case_file, digest), base, robot)


def run_task(task: PlacementTask) -> dict:
    """Evaluate one task: {"value", "unit", "reason", "feasible_postures", "best_posture"}.
    ``reason`` is "base" (value 0, nothing evaluated) when the base leaves its face or
    overlaps another object within the margin (spec/placement.md), else None."""
    from ..evaluation import evaluate

    case = load_case_cached(task.case_file)
    mount = mount_cached(task.case_file, task.base, task.robot)
    if not mount.on_face(task.u, task.v):
        return _infeasible(case, "base", "off the face of " + mount.object)
    pose = mount.pose(task.u, task.v)
    hit = base_overlaps(case, task.robot, mount, pose)
    if hit is not None:
        return _infeasible(case, "base", f"overlaps {hit}")
    # Only the criterion and the postures' verdicts are kept: no exact pair distances, no
    # dynamic torques (EvaluationRequest::verdicts_only).
    res = evaluate(case, task.robot, task.base, task.seam, task.camera, base_pose=pose, threads=1,
                   torque_model=task.torque_model, spin_step_deg=task.spin_step_deg, verdicts_only=True)
    return {"value": float(res.criterion.value), "unit": res.criterion.unit, "reason": None, "why": None,
            "feasible_postures": sorted(p.label for p in res.postures if p.feasible),
            "best_posture": res.best.label if res.best is not None else None}


def _infeasible(case: Case, reason: str, why: str) -> dict:
    from ..evaluation import criterion_unit

    return {"value": 0.0, "unit": criterion_unit(case.criterion.name), "reason": reason, "why": why,
            "feasible_postures": [], "best_posture": None}


def run_batch(batch: list[tuple[str, PlacementTask]]) -> list[tuple[str, dict, float]]:
    """Run a batch of (key, task): (key, result, seconds) each. Dask runs batches, not single
    tasks, so that its per-future overhead stays a small share of the work."""
    import time

    out = []
    for key, task in batch:
        t0 = time.perf_counter()
        out.append((key, run_task(task), time.perf_counter() - t0))
    return out


__all__ = ["PACKAGE_VERSION", "PlacementTask", "case_digest", "file_digest", "run_batch", "run_task", "task_key"]
