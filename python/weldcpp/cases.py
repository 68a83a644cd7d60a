"""Application cases: YAML case files, validated (weldcpp.case_schema), turned into
world poses, a collision scene and sampled torch paths.

>>> case = weldcpp.load_case(weldcpp.cases.bundled()[0])
>>> case.bases["A"].pose, case.seams, case.path(case.seams[0], camera="front")

A case file may declare parameters (the dimensions it had to guess) and use them in
expressions in its scene, bases and seams (weldcpp.case_expressions):

>>> weldcpp.cases.declared_parameters(path)          # name -> Parameter, without building the case
>>> case = weldcpp.load_case(path, parameters={"rib_t_m": 0.03})   # others at their nominal
>>> case.parameters["rib_t_m"].high, case.parameter_values["rib_t_m"]

An override outside the parameter's range, or of a name the file does not declare, is a
:class:`CaseError` naming the file and the parameter.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import ValidationError
from scipy.spatial.transform import Rotation

from .case_checks import check_seams, geometry_warnings
from .case_expressions import Parameter, substitute, values_of
from .case_input import (
    MAX_ERROR_LINES,
    MAX_VALUE_CHARS,
    CaseError,
    bounded,
    check_mesh_file,
    read_case_data,
    short_repr,
)
from .case_meshes import extrusion, mesh_file
from .case_schema import BoxSpec, CaseSpec, CylinderSpec, ExtrusionSpec, MeshSpec, ParametersSpec, PoseSpec
from .file_names import NameClash, check_distinct
from .path import MAX_PATH_SAMPLES, WeldParams, memory_estimate, sample_count, sample_path
from .path import Path as TorchPath
from .seams import Seam
from .torch import CAMERAS

_PACKAGE_CASES = Path(__file__).resolve().parent / "data" / "cases"  # installed by pyproject.toml
_SOURCE_CASES = Path(__file__).resolve().parents[2] / "cases"  # a source checkout


def _path_bytes(path: TorchPath) -> int:
    return sum(a.nbytes for a in (path.poses, path.contact_tips, path.times, path.s, path.segment, path.speeds))


# Welding parameters a path may override, checked against the case's ranges.
_RANGED = ("tilt_deg", "drag_deg", "stick_out_m", "speed_cm_min", "corner_transition_m", "end_transition_m")
_BOUNDED = {"max_step_m": 0.002, "max_rotation_deg": 0.5}  # spec/welding.md: finer only
# Case.path: sampled paths kept per case, up to this many bytes of arrays. A closest-parameter
# search asks ~200 paths of one seam for each (robot, base), the same ones each time: its
# Python sampling took more time than the engine (case 3: 1.2 s of 2.2 s per search).
# 48 MB holds case 3's whole search (0.27 MB a path).
_PATHS_BYTES = 48 << 20
_PATHS_LOCK = threading.Lock()  # issue 16: Python threads evaluate one case at once


def placement(xyz, rpy) -> np.ndarray:
    """4x4 pose of (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md)."""
    T = np.eye(4)
    # Intrinsic Z-Y-X Euler angles (yaw, pitch, roll) are exactly Rz(yaw) Ry(pitch) Rx(roll).
    T[:3, :3] = Rotation.from_euler("ZYX", [rpy[2], rpy[1], rpy[0]]).as_matrix()
    T[:3, 3] = xyz
    return T


def _pose(spec: PoseSpec) -> np.ndarray:
    return placement(spec.xyz_m, spec.rpy)


@dataclass(frozen=True)
class Base:
    """A named base placement: its 4x4 world ``pose`` and the scene object it is bolted to."""

    name: str
    pose: np.ndarray
    mounted_on: str


@dataclass(frozen=True)
class SceneObject:
    """One object of a case's scene: ``kind`` "box" (``size``), "cylinder" (``radius``,
    ``length``, along local z, centred) or "mesh" (``path``, ``scale``); ``pose`` 4x4 world;
    ``workpiece`` false for a fixture the nozzle may not touch."""

    name: str
    kind: str
    pose: np.ndarray
    size: tuple | None = None
    radius: float | None = None
    length: float | None = None
    path: Path | None = None
    scale: float = 1.0
    workpiece: bool = True


def _loc(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part == "[key]":
            out += " (the name)"
        elif part in ("line", "arc", "box", "cylinder", "mesh", "extrusion"):
            continue  # the tag pydantic adds for a discriminated union: not a key of the file
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def _format(file: Path, err: ValidationError) -> str:
    lines = [f"{file}: invalid case file:"]
    errors = err.errors()
    for e in errors[:MAX_ERROR_LINES]:
        msg = e["msg"].removeprefix("Value error, ")
        where = _loc(e["loc"])
        if not e["loc"]:  # a check across fields: its message names them
            lines.append(f"  {msg}")
        elif e["type"] == "extra_forbidden":
            lines.append(f"  {where}: unknown key")
        elif e["type"] == "missing":
            lines.append(f"  {where}: missing field")
        elif e["type"] == "invalid_key":  # a key YAML read as a number or null; loc ends in the key
            lines.append(f"  {_loc(e['loc'][:-1])}: key {short_repr(e['loc'][-1])} is not a string (quote it)")
        else:
            # Bounded: the input may be huge, deep or a YAML alias bomb (issue 16).
            lines.append(f"  {where}: {bounded(msg, MAX_VALUE_CHARS * 4)} (got {short_repr(e.get('input'))})")
    if len(errors) > MAX_ERROR_LINES:
        lines.append(f"  ... and {len(errors) - MAX_ERROR_LINES} more errors")
    if any(e["loc"][-1:] == ("[key]",) for e in errors):
        # YAML reads an unquoted 1.1 as a number.
        lines.append("  (names of seams, bases and objects are strings: quote them, e.g. \"1.1\":)")
    return bounded("\n".join(lines))


class Case:
    """An application case loaded from a case file (see :func:`load_case`)."""

    def __init__(self, spec: CaseSpec, file: Path, parameter_values: dict | None = None):
        self.spec, self.file = spec, file
        # The declared parameters (name -> Parameter, in file order) and the values this case
        # was built with (the nominals unless load_case was given overrides).
        self.parameters = OrderedDict((n, Parameter(n, p.nominal, p.min, p.max, p.reason))
                                      for n, p in spec.parameters.items())
        self.parameter_values = dict(parameter_values or {n: p.nominal for n, p in self.parameters.items()})
        self.id, self.title, self.criterion, self.welding = spec.id, spec.title, spec.criterion, spec.welding
        self.bases = {n: Base(n, _pose(b), b.mounted_on) for n, b in spec.bases.items()}
        self.seams = tuple(spec.seams)
        for what, names in (("bases", self.bases), ("seams", self.seams)):  # issue 30: they become file names
            try:
                check_distinct(names, what, f"{file}: ")
            except NameClash as e:
                raise CaseError(str(e)) from None
        self.scene_objects = {n: self._object(n, o) for n, o in spec.scene.items()}
        self._paths: OrderedDict = OrderedDict()  # see path()
        self._seams = {}
        for name, s in spec.seams.items():
            try:
                self._seams[name] = Seam(name, tuple(seg.build() for seg in s.segments))
            except ValueError as e:
                raise CaseError(f"{file}: seams.{name}.segments: {e}") from None
            self._check_samples(name)
        check_seams(self)
        # One line each (a floating base, a scene in mm): the CLI prints them on stderr.
        self.warnings = tuple(geometry_warnings(self))

    def _check_samples(self, name: str) -> None:
        """issue 16: a long seam or a tiny max_step_m must fail here, not ask numpy for
        gigabytes later. The path has at least length / max_step_m samples (the exact
        count, rotations included, is checked by weldcpp.path.sample_path)."""
        length, step = self._seams[name].length, self.welding.max_step_m
        if length / step + 1 > MAX_PATH_SAMPLES:  # no ceil: the ratio may be infinite
            raise CaseError(f"{self.file}: seams.{name}: {length:.6g} m at welding.max_step_m = {step:g} m needs "
                            f"more than {MAX_PATH_SAMPLES} path samples (the cap; {memory_estimate(length / step)}); "
                            f"raise welding.max_step_m or split the seam")
        # The exact count, the torch's rotation included (audit gap 7: max_rotation_deg =
        # 1e-9 passed here and failed at evaluate, naming neither the file nor the field).
        # One camera stands for all: "behind" is "front" turned half round the tool axis,
        # which turns every frame alike, and "free" samples the "front" frames.
        n = sample_count(self._seams[name], self.params(), "front")
        if n.samples > MAX_PATH_SAMPLES:
            shown = str(n.samples) if n.samples <= 10**15 else "over 1e+15"
            raise CaseError(f"{self.file}: seams.{name}: {shown} path samples ({length:.6g} m at welding.max_step_m = "
                            f"{step:g} m, {n.turned_deg:.6g} deg of torch rotation at welding.max_rotation_deg = "
                            f"{self.welding.max_rotation_deg:g}) exceed the cap of {MAX_PATH_SAMPLES} "
                            f"({memory_estimate(n.samples)}); raise "
                            f"welding.{'max_rotation_deg' if n.by_rotation else 'max_step_m'} or split the seam")

    def _object(self, name: str, o) -> SceneObject:
        pose = _pose(o.pose)
        if isinstance(o, BoxSpec):
            return SceneObject(name, "box", pose, size=tuple(o.size_m), workpiece=o.workpiece)
        if isinstance(o, CylinderSpec):
            return SceneObject(name, "cylinder", pose, radius=o.radius_m, length=o.length_m, workpiece=o.workpiece)
        if isinstance(o, ExtrusionSpec):
            try:
                path = mesh_file(*extrusion(o.outline_m, o.along, o.span_m))
            except OSError as e:
                raise CaseError(bounded(f"{self.file}: scene.{name}: {e}")) from None
            return SceneObject(name, "mesh", pose, path=path, workpiece=o.workpiece)
        assert isinstance(o, MeshSpec)
        path = check_mesh_file(self.file, f"scene.{name}.path", o.path)
        return SceneObject(name, "mesh", pose, path=path, scale=o.scale, workpiece=o.workpiece)

    def __repr__(self) -> str:
        return f"<Case {self.id}: {self.title}; bases {', '.join(self.bases)}; seams {', '.join(self.seams)}>"

    def seam(self, name: str) -> Seam:
        """The seam geometry (weldcpp.seams.Seam) of a named seam."""
        if name not in self._seams:
            raise ValueError(f"case {self.id}: no seam {name!r}; seams: {', '.join(self.seams)}")
        return self._seams[name]

    def params(self, **overrides) -> WeldParams:
        """Welding parameters: the case's defaults, with ``overrides`` checked against its ranges."""
        w = self.welding
        values = {k: getattr(w, k).default for k in _RANGED}
        values.update(contour_speed_factor=w.contour_speed_factor, max_step_m=w.max_step_m,
                      max_rotation_deg=w.max_rotation_deg)
        for key, value in overrides.items():
            if key not in values:
                raise ValueError(f"unknown welding parameter {key!r}; known: {', '.join(values)}")
            value = float(value)
            if key in _RANGED:
                r = getattr(w, key)
                if not (r.min <= value <= r.max):
                    raise ValueError(f"case {self.id}: {key} = {value} is outside its range [{r.min}, {r.max}]")
            elif not (value > 0 and (key not in _BOUNDED or value <= _BOUNDED[key])):
                bound = f" and at most {_BOUNDED[key]}" if key in _BOUNDED else ""
                raise ValueError(f"case {self.id}: {key} = {value} must be positive{bound}")
            values[key] = value
        return WeldParams(**values)

    def path(self, seam: str, camera: str = "front", **overrides) -> TorchPath:
        """The sampled torch path of a seam (weldcpp.path.Path): ``camera`` "front",
        "behind" or "free"; ``overrides`` of welding parameters by name (``tilt_deg=42``)."""
        if camera not in CAMERAS:
            raise ValueError(f"camera: expected one of {', '.join(CAMERAS)}, got {camera!r}")
        params = self.params(**overrides)
        # The path is on the workpiece, whatever the base: a placement sweep asks the same
        # one for every placement (issue 12). Kept per case for the last _PATHS_BYTES
        # (seam, camera, parameters), its arrays read-only since every caller shares them.
        key = (seam, camera, params)
        with _PATHS_LOCK:
            hit = self._paths.get(key)
            if hit is not None:
                self._paths.move_to_end(key)
                return hit
        path = sample_path(self.seam(seam), params, camera)
        for a in (path.poses, path.contact_tips, path.times, path.s, path.segment, path.speeds):
            a.setflags(write=False)
        with _PATHS_LOCK:
            self._paths[key] = path
            kept = sum(_path_bytes(p) for p in self._paths.values())
            while len(self._paths) > 1 and kept > _PATHS_BYTES:
                kept -= _path_bytes(self._paths.popitem(last=False)[1])
        return path

    def scene(self):
        """The collision scene (weldcpp.Scene) of the case's objects."""
        from . import _core

        if not hasattr(_core, "Scene"):
            raise RuntimeError("this build of weldcpp has no collision scene (weldcpp.Scene)")
        scene = _core.Scene()
        for o in self.scene_objects.values():
            # The workpiece flag is passed only when it is not the Scene's default (True).
            kw = {} if o.workpiece else {"workpiece": False}
            if o.kind == "box":
                scene.add_box(o.name, np.array(o.size), o.pose, **kw)
            elif o.kind == "cylinder":
                scene.add_cylinder(o.name, o.radius, o.length, o.pose, **kw)
            else:
                try:
                    scene.add_mesh(o.name, str(o.path), pose=o.pose, scale=o.scale, **kw)
                except (ValueError, RuntimeError) as e:  # assimp cannot read it, or no triangles
                    raise CaseError(bounded(f"{self.file}: scene.{o.name}.path: {e}")) from None
        return scene


def _read(path) -> tuple[Path, dict]:
    try:
        file = Path(path).resolve()
    except (OSError, RuntimeError, ValueError) as e:  # a symlink loop, a NUL byte
        raise CaseError(f"{short_repr(str(path))}: cannot read the case file ({e})") from None
    data = read_case_data(file)  # CaseError naming the file: unreadable, not text, not YAML
    if not isinstance(data, dict):
        raise CaseError(f"{file}: expected a mapping of keys (id, title, scene, ...), got {type(data).__name__}")
    return file, data


def _declared(file: Path, data: dict) -> OrderedDict:
    if data.get("parameters") is None:
        return OrderedDict()
    try:
        spec = ParametersSpec.model_validate({"parameters": data["parameters"]})
    except ValidationError as e:
        raise CaseError(_format(file, e)) from None
    return OrderedDict((n, Parameter(n, p.nominal, p.min, p.max, p.reason)) for n, p in spec.parameters.items())


def declared_parameters(path: str | Path) -> OrderedDict:
    """The parameters a case file declares (name -> :class:`Parameter`, in file order),
    read and validated without building the case; empty if it declares none."""
    return _declared(*_read(path))


def load_case(path: str | Path, parameters: dict | None = None) -> Case:
    """Read and validate a case file; raises :class:`CaseError` naming the file and field.

    ``parameters``: name -> value for some of the file's declared parameters (the others
    stay nominal); each is checked against its declared range."""
    file, data = _read(path)
    declared = _declared(file, data)
    values = values_of(file, declared, parameters)
    if declared:  # a file without parameters is read as it always was: no expressions
        try:
            data = substitute(file, data, values)
        except RecursionError:  # a very deep self-nesting through aliases
            raise CaseError(f"{file}: invalid case file: a value refers to itself (a YAML alias loop)") from None
    try:
        spec = CaseSpec.model_validate(data)
    except ValidationError as e:
        raise CaseError(_format(file, e)) from None
    except RecursionError:  # a self-referencing YAML value (&a [*a]) where a list is expected
        raise CaseError(f"{file}: invalid case file: a value refers to itself (a YAML alias loop)") from None
    return Case(spec, file, values)


def bundled() -> list:
    """Paths of the bundled case files (case1 ... case5), in order."""
    folder = _PACKAGE_CASES if _PACKAGE_CASES.is_dir() else _SOURCE_CASES
    return sorted(folder.glob("case*.yaml"))


__all__ = ["Base", "Case", "CaseError", "Parameter", "SceneObject", "bundled", "declared_parameters", "load_case",
           "placement"]
