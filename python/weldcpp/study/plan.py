"""The study's plan (spec/welding.md "Criteria of the application cases"): which cases,
robots, bases, seams and cameras; every (case, robot, base, seam, camera) as one RunSpec,
in a fixed order; and which of a case's seams its criterion is judged on.

Conventions (stated in the README):
- "camera kept" is the best of the front and behind options (spec/welding.md: the camera
  kept in line, in front of or behind the weld pool); "free" is the best of all three
  options (front, behind, free spin): without the constraint any spin is allowed.
- The criterion seams: for criteria 1-3 the seam welded in one go (a chain that contains
  other seams, e.g. case 3's "1" around the rib's end), else the case's seams (value: the
  best); for criteria 4 and 5 every seam that is not a chain of others (a chain is
  reported but not counted).
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .. import robots as registry
from ..cases import Case, bundled, load_case
from ..evaluation import TORQUE_MODELS
from ..file_names import NameClash, check_stems, joined, run_stem, safe_name

CAMERAS = ("front", "behind", "free")
KEPT = ("front", "behind")
SINGLE_SEAM = ("max_weldable_height", "max_weldable_length", "max_cartesian_speed")
# issue 16: the free spin's candidate step. Above 180 deg there is no second candidate (the
# engine's bound); below 0.5 deg, the path's own rotation limit (spec/welding.md
# max_rotation_deg), a finer grid only multiplies the work (1e-6 deg would never end).
SPIN_STEP_RANGE_DEG = (0.5, 180.0)


class StudyError(ValueError):
    """A bad study argument (unknown case, robot, base, seam or camera); one line."""


# --- cases -----------------------------------------------------------------------------

def case_ids() -> dict[str, Path]:
    """Bundled case ids (case1 ... case5) -> case file."""
    return {p.name.split("_")[0]: p for p in bundled()}


# A case reference: a case file, or a case file and values of its parameters (a
# weldcpp.sensitivity point): "<file>#parameters=<JSON>". RunSpec.case_file holds one, so
# that every stage of a study that loads its case by file loads the varied case.
PARAMETERS_MARK = "#parameters="


def case_ref(path, values: dict | None = None) -> str:
    """The reference of a case file with ``values`` of its parameters (none: the file)."""
    if not values:
        return str(path)
    return f"{path}{PARAMETERS_MARK}{json.dumps(dict(sorted(values.items())), separators=(',', ':'))}"


def split_case_ref(ref: str) -> tuple[str, dict]:
    """(case file, parameter values) of a case reference (:func:`case_ref`)."""
    ref = str(ref)
    if PARAMETERS_MARK in ref and not Path(ref).is_file():
        path, values = ref.split(PARAMETERS_MARK, 1)
        return path, json.loads(values)
    return ref, {}


def resolve_case(name: str) -> Path:
    """A bundled case id, an existing case file or a case reference; StudyError otherwise."""
    ids = case_ids()
    if name in ids:
        return ids[name]
    if Path(name).is_file():
        return Path(name).resolve()
    path, values = split_case_ref(name)
    if values and Path(path).is_file():
        return Path(case_ref(Path(path).resolve(), values))
    raise StudyError(f"unknown case {name!r}; bundled cases: {', '.join(ids)} (or a case file path)")


# Bounded: a sensitivity run's worker loads one varied case per point.
@lru_cache(maxsize=64)
def load_case_cached(path: str) -> Case:
    """The case of a file (or a case reference), loaded once per process (so one collision
    scene, see evaluation.scene_of): every stage of the study shares it. Unlike
    weldcpp.placement.tasks.load_case_cached, a file changed meanwhile is not read again."""
    file, values = split_case_ref(path)
    return load_case(file, parameters=values) if values else load_case(file)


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
    # What the engine loads the robot by (weldcpp.robots.RobotInfo.ref): its URDF path for a
    # user's robot, "" for a bundled one (its name). Records name the robot by ``robot``.
    robot_ref: str = ""

    @property
    def key(self) -> tuple:
        return (self.case, self.robot, self.base, self.seam, self.camera)

    @property
    def engine_robot(self) -> str:
        return self.robot_ref or self.robot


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
    try:  # names, 'all', 'paper' or URDF paths (weldcpp.robots.select); default: the paper's three
        chosen = registry.select(list(robots) if robots else [registry.PAPER])
    except registry.RobotError as e:
        raise StudyError(str(e)) from None
    cameras = list(cameras or CAMERAS)
    for c in cameras:
        if c not in CAMERAS:
            raise StudyError(f"unknown camera {c!r}; cameras: {', '.join(CAMERAS)}")
    loaded = [load_case_cached(str(f)) for f in files]
    for what, names, have in (("base", bases, lambda c: c.bases), ("seam", seams, lambda c: c.seams)):
        for n in names or ():
            if not any(n in have(c) for c in loaded):
                known = sorted({x for c in loaded for x in have(c)})
                raise StudyError(f"unknown {what} {n!r}; {what}s of the selected cases: {', '.join(known)}")
    specs = []
    for f, c in zip(files, loaded):
        for r, b, s, cam in itertools.product(chosen, c.bases, c.seams, cameras):
            if (bases and b not in bases) or (seams and s not in seams):
                continue
            specs.append(RunSpec(str(f), c.id, r.name, b, s, cam, spin_step_deg, torque_model,
                                 "" if r.bundled else r.ref))
    check_file_names(specs)
    return specs


def check_file_names(specs: list[RunSpec]) -> None:
    """issue 30: names become file names (weldcpp.file_names); two cases, robots or runs
    whose files would share a name are refused before any work, naming both. Checked per
    folder of the outputs: plots/ (a run's profile, a case's pictures per robot, the
    placement heat maps), tables/ (a base's table, case 4's and 5's), 3d/ (a run's pages,
    one per camera, follow its plot's stem)."""
    cases = {}
    for s in specs:
        if cases.setdefault(s.case, s.case_file) != s.case_file:
            raise StudyError(f"two case files with id {s.case!r}: {cases[s.case]} and {s.case_file}; "
                             f"results are keyed by the id: change one")
    plots, tables = {}, {}
    for s in specs:
        plots[("case", s.case, "robot", s.robot, "base", s.base, "seam", s.seam)] = run_stem(
            s.case, s.robot, s.base, s.seam)
        plots[("case", s.case, "robot", s.robot)] = f"{joined(s.case, s.robot)}_bases"
        plots[("case", s.case, "base", s.base)] = f"placement_{joined(s.case, s.base)}"
        tables[("case", s.case, "robot", s.robot, "base", s.base)] = joined(s.case, s.robot, s.base)
        for what in ("quarters", "postures"):
            tables[("case", s.case, what)] = f"{safe_name(s.case)}_{what}"
    try:
        check_stems({("robot", s.robot): safe_name(s.robot) for s in specs}, "")
        check_stems({("case", s.case): safe_name(s.case) for s in specs}, "")
        check_stems(tables, "")
        check_stems(plots, "")
    except NameClash as e:
        raise StudyError(str(e)) from None


__all__ = ["CAMERAS", "KEPT", "SINGLE_SEAM", "SPIN_STEP_RANGE_DEG", "RunSpec", "StudyError", "case_ids", "case_ref",
           "chains", "criterion_seams", "load_case_cached", "plan", "resolve_case", "split_case_ref"]
