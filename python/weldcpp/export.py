"""What a welding controller is handed (README "Controller files"): a posture's joint
trajectory (CSV or JSON), and the scene JSON and path CSV of a run, which the C++ seam
check (weldcpp/evaluation/seam_check.hpp, examples/cpp/check_seam) reads back. The files are
written here and nowhere else in Python; each one atomically (weldcpp.atomic)."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from . import robots
from .atomic import atomic_path, write_text
from .cases import Case
from .evaluation import SPIN_OBJECTIVE, EvaluationResult, PostureResult
from .file_names import safe_name

SCENE_FORMAT = "weldcpp-scene/1"
PATH_HEADER = "t,x,y,z,qx,qy,qz,qw"
# The tool frame the paths are tracked at (weldcpp.evaluate: the stick-out is a welding
# parameter, so the contact tip is the robot's fixed tool, spec/robots.md "Torch").
TOOL = "contact_tip"
MESH_FOLDER = "meshes"  # the controller folder's copies of the scene's mesh files


def _g(x: float) -> str:
    return repr(float(x))  # shortest text that reads back to the same double


def _pose(T: np.ndarray) -> dict:
    return {"xyz_m": [float(v) for v in T[:3, 3]],
            "quat_xyzw": [float(v) for v in Rotation.from_matrix(T[:3, :3]).as_quat()]}


def trajectory_columns() -> list[str]:
    return (["t"] + [f"{n}{j}" for n in ("q", "qd", "tau") for j in range(1, 7)]
            + ["x_m", "y_m", "z_m", "feasible"])


def trajectory_rows(res: EvaluationResult, p: PostureResult) -> np.ndarray:
    """(N, 23): t, q1..q6, qd1..qd6, tau1..tau6, the welding point (the wire tip on the
    seam, world frame), feasible (1/0) per sample."""
    path = res.path
    return np.column_stack([path.times, p.q, p.qd, p.tau, path.poses[:, :3, 3], (p.rules == 0).astype(float)])


def write_trajectory(file: str | Path, res: EvaluationResult, p: PostureResult) -> Path:
    """The posture's joint trajectory: CSV, or JSON (columns and rows) when ``file`` ends in
    .json. NaN (untracked samples) is written as an empty CSV cell / JSON null."""
    file = Path(file)
    rows = trajectory_rows(res, p)
    cols = trajectory_columns()
    if file.suffix.lower() == ".json":
        data = {"case": res.case, "robot": res.robot, "base": res.base, "seam": res.seam, "camera": res.camera,
                "posture": p.label, "feasible": bool(p.feasible), "columns": cols,
                "rows": [[None if not np.isfinite(v) else (int(v) if c == "feasible" else float(v))
                          for c, v in zip(cols, row)] for row in rows]}
        return write_text(file, json.dumps(data, indent=1) + "\n")
    lines = [",".join(cols)]
    for row in rows:
        cells = ["" if not np.isfinite(v) else _g(v) for v in row[:-1]] + [str(int(row[-1]))]
        lines.append(",".join(cells))
    return write_text(file, "\n".join(lines) + "\n")


def scene_document(case: Case, base: str, camera: str = "front", spin_step_deg: float = 10.0,
                   threads: int = 0) -> dict:
    """The scene JSON of a case seen from one base: every object of the case, the base and
    its mount, the tool frame paths are given at, and the check's parameters (those of
    weldcpp.evaluate; ``threads`` 0: one per core)."""
    objects = []
    for o in case.scene_objects.values():
        d = {"name": o.name, "kind": o.kind, "pose": _pose(o.pose), "workpiece": bool(o.workpiece)}
        if o.kind == "box":
            d["size_m"] = [float(v) for v in o.size]
        elif o.kind == "cylinder":
            d.update(radius_m=float(o.radius), length_m=float(o.length))
        else:
            d.update(path=str(Path(o.path).resolve()), scale=float(o.scale))
        objects.append(d)
    b = case.bases[base]
    return {"format": SCENE_FORMAT,
            "robot": {"base": _pose(b.pose), "mount": b.mounted_on, "tool": TOOL},
            "objects": objects,
            "check": {"margin_m": 0.01, "singularity_margin_deg": 6.0, "jump_tol_deg": 10.0,
                      "free_spin": camera == "free", "spin_step_deg": float(spin_step_deg),
                      "spin_objective": SPIN_OBJECTIVE.get(case.criterion.name, "longest_run"), "threads": threads}}


def write_path(file: str | Path, times: np.ndarray, poses: np.ndarray, root: str | Path | None = None) -> Path:
    """A path file: times (N,) and tool poses (N, 4, 4) in the world (under ``root``, if given)."""
    quat = Rotation.from_matrix(poses[:, :3, :3]).as_quat()
    lines = [PATH_HEADER] + [",".join(_g(v) for v in (t, *poses[i, :3, 3], *quat[i])) for i, t in enumerate(times)]
    return write_text(file, "\n".join(lines) + "\n", root)


def write_controller_files(folder: str | Path, case: Case, res: EvaluationResult,
                           spin_step_deg: float = 10.0) -> list[Path]:
    """robot.urdf (the robot's URDF), scene.json, its meshes (in meshes/) and path.csv (the
    run's contact-tip poses and times) in ``folder``: ``check_seam robot.urdf scene.json
    path.csv`` replays the run, wherever the folder is moved."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    document = scene_document(case, res.base, res.camera, spin_step_deg)
    copies: dict[str, Path] = {}  # source file -> its copy in folder/meshes
    urdf, robot_meshes = _write_robot(folder, robots.urdf_path(res.robot), copies)
    meshes = _copy_meshes(folder, document["objects"], copies)
    scene = write_text(folder / "scene.json", json.dumps(document, indent=1) + "\n", folder)
    return [urdf, *robot_meshes, *meshes, scene,
            write_path(folder / "path.csv", res.path.times, res.path.contact_tips, folder)]


def _write_robot(folder: Path, source: Path, copies: dict[str, Path]) -> tuple[Path, list[Path]]:
    """folder/robot.urdf: the robot's URDF with its collision meshes copied into
    folder/meshes and named relative to it (issue 28: a maker's URDF with meshes, whose
    cache copy names them by absolute paths, stays relocatable). Visual meshes, which
    check_seam never reads, are left as written."""
    root = ET.parse(source).getroot()
    written = []
    for mesh in (m for c in root.iter("collision") for m in c.iter("mesh")):
        name = mesh.get("filename", "")
        path = Path(name.removeprefix("file://"))
        path = path if path.is_absolute() else source.parent / path
        if str(path) not in copies:
            written += _copy_mesh_file(folder, path, copies)
        mesh.set("filename", f"{MESH_FOLDER}/{copies[str(path)].name}")
    urdf = write_text(folder / "robot.urdf", ET.tostring(root, encoding="unicode") + "\n", folder)
    return urdf, written


def _copy_mesh_file(folder: Path, source: Path, copies: dict[str, Path]) -> list[Path]:
    """One mesh file into folder/meshes under a name no other copy has, with the files an OBJ
    or glTF reads beside it (its .mtl, .bin) when they exist; the copies written."""
    name, n = safe_name(source.name), 1
    while any(c.name == name for c in copies.values()):
        name, n = f"{n}_{safe_name(source.name)}", n + 1
    copies[str(source)] = folder / MESH_FOLDER / name
    written = []
    for companion in [source] + [source.with_suffix(x) for x in (".mtl", ".bin")]:
        if companion.is_file() and (companion == source or source.suffix.lower() in (".obj", ".gltf")):
            target = copies[str(source)].with_suffix(companion.suffix) if companion != source else copies[str(source)]
            with atomic_path(target, folder) as tmp:
                shutil.copyfile(companion, tmp)
            written.append(target)
    return written


def _copy_meshes(folder: Path, objects: list[dict], copies: dict[str, Path]) -> list[Path]:
    """Each mesh object's file copied into folder/meshes and its path made relative to the
    scene file (check_seam reads it so), so that the folder can be moved to a controller
    whole. Two different files of one name are told apart by a prefix."""
    written = []
    for o in objects:
        if o["kind"] != "mesh":
            continue
        source = Path(o["path"])
        if str(source) not in copies:
            written += _copy_mesh_file(folder, source, copies)
        o["path"] = f"{MESH_FOLDER}/{copies[str(source)].name}"
    return written


# --- robot programs (issue 28: weldcpp export --format urscript|rapid; weldcpp.programs) ---

# Each format's file suffixes; --out's suffix picks the format when --format is not given.
SUFFIXES = {"csv": (".csv",), "json": (".json",), "urscript": (".script",), "rapid": (".mod", ".modx")}


def output_format(out: str | Path, fmt: str | None = None) -> str:
    """The format ``out`` is written in: ``fmt``, whose suffix ``out`` must have, or the one
    its suffix names. ValueError naming --out otherwise."""
    suffix = Path(out).suffix.lower()
    if fmt is None:
        fmt = next((f for f, sx in SUFFIXES.items() if suffix in sx), None)
        if fmt is None:
            raise ValueError(f"--out {out}: expected a .csv or .json file, or a robot program (.script URScript, "
                             ".mod RAPID)")
    elif fmt not in SUFFIXES:
        raise ValueError(f"--format {fmt}: expected one of {', '.join(SUFFIXES)}")
    elif suffix not in SUFFIXES[fmt]:
        raise ValueError(f"--out {out}: --format {fmt} writes a {' or '.join(SUFFIXES[fmt])} file")
    return fmt


def check_apart(out: str | Path, folder: str | Path, fmt: str) -> None:
    """issue 30: ``export --out`` (and a program's .csv beside it) and ``--controller-files``
    may not be one file or one inside the other: the controller files (robot.urdf,
    scene.json, path.csv, meshes/) would overwrite --out, or --out the folder. ValueError."""
    outs = [Path(out)] + ([Path(out).with_suffix(".csv")] if fmt in ("urscript", "rapid") else [])
    try:
        top = Path(folder).resolve()
        for o in outs:
            r = o.resolve()
            where = ("is the folder itself" if r == top else "is inside the folder" if r.is_relative_to(top)
                     else "holds the folder" if top.is_relative_to(r) else None)
            if where:
                raise ValueError(f"--out {out} and --controller-files {folder}: {o} {where} the controller files "
                                 f"are written to (robot.urdf, scene.json, path.csv, meshes/); name a file outside it")
    except (OSError, RuntimeError) as e:  # a symlink loop
        raise ValueError(f"--out {out} and --controller-files {folder}: not usable names ({e})") from None


def write_program(file: str | Path, fmt: str, res: EvaluationResult, p: PostureResult,
                  period: float | None = None) -> list[Path]:
    """The posture as a robot program (weldcpp.programs) in ``file``, and beside it, with the
    same name and .csv, the trajectory it was made from (write_trajectory), to check it by."""
    from .programs import program

    file = Path(file)
    text = program(fmt, res, p, period)  # raises before anything is written
    return [write_text(file, text), write_trajectory(file.with_suffix(".csv"), res, p)]


__all__ = ["PATH_HEADER", "SCENE_FORMAT", "SUFFIXES", "TOOL", "check_apart", "output_format", "scene_document", "trajectory_columns",
           "trajectory_rows", "write_controller_files", "write_path", "write_program", "write_trajectory"]
