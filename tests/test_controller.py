"""The controller's seam check (examples/cpp/check_seam on weldcpp/evaluation/seam_check.hpp) and
`weldcpp export`: a round trip through the plain files gives the verdicts, first failures
and joint trajectory of weldcpp.evaluate; the exported trajectory re-checked by the DH
oracle; bad files give exit 2 and a line naming the file and what is wrong."""

from __future__ import annotations

import copy
import csv
import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest
import weldcpp
from oracles import flange_to_weld_tip, frames
from weldcpp import cli

RUNS = [("case1", "ur_like", "A", "1", "front"), ("case4", "ur_like", "B", "1.2", "behind"),
        ("case5", "puma_like", "A", "3", "front")]


@pytest.fixture(scope="module")
def check_seam(example):
    return example.parent / "check_seam"


def export(tmp_path, case, robot, base, seam, camera, out="traj.csv"):
    folder = tmp_path / "controller"
    code = cli.main(["export", case, "--robot", robot, "--base", base, "--seam", seam, "--camera", camera,
                     "--out", str(tmp_path / out), "--controller-files", str(folder)])
    assert code == 0
    return folder


def replay(check_seam, folder, out):
    return subprocess.run([check_seam, folder / "robot.urdf", folder / "scene.json", folder / "path.csv", out],
                          capture_output=True, text=True, check=False, timeout=120)


def read_rows(file):
    with open(file, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


@pytest.mark.parametrize("run", RUNS, ids=lambda r: "-".join(r))
def test_round_trip_gives_the_same_verdicts_and_trajectory(tmp_path, check_seam, run):
    folder = export(tmp_path, *run)
    r = replay(check_seam, folder, tmp_path / "best.csv")
    res = weldcpp.evaluate(*run)
    assert r.returncode == (0 if any(p.feasible for p in res.postures) else 1), r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == len(res.postures)
    for line, p in zip(lines, res.postures):
        label, verdict = line.split(" ", 1)
        assert label == p.label
        if p.feasible:
            assert verdict == "FEASIBLE"
            continue
        f = p.first_failure
        assert verdict.startswith(f.rule + " ") and f"at sample {f.sample} " in verdict, (line, f)
        if f.rule != "reach":
            assert f" {f.what} at sample" in verdict
    # The trajectory check_seam wrote: the posture of that label, to 1e-9 rad.
    rows = read_rows(tmp_path / "best.csv")
    label_rows = {p.label: p for p in res.postures}
    cpp_q = np.array([[float(row[f"q{j}"]) for j in range(1, 7)] for row in rows])
    matches = [lab for lab, p in label_rows.items()
               if np.allclose(np.nan_to_num(p.q, nan=1e9), np.nan_to_num(cpp_q, nan=1e9), atol=1e-9, rtol=0)]
    assert matches, "the C++ best trajectory is none of Python's postures"
    np.testing.assert_allclose([float(row["t"]) for row in rows], res.path.times, rtol=0, atol=1e-12)


def test_exported_folder_is_relocatable(tmp_path, check_seam):
    # Issue 28: scene.json named the workpiece mesh by its absolute path, so the folder
    # copied to a controller lost it. Case 4 (a mesh tube) exported from a copy of its
    # file and mesh; the folder moved, the copy deleted: check_seam on the moved folder
    # must still see the tube, i.e. give weldcpp.evaluate's verdicts.
    src = tmp_path / "src"
    (src / "meshes").mkdir(parents=True)
    shutil.copy(weldcpp.cases.bundled()[3], src / "case4.yaml")
    shutil.copy(weldcpp.cases.bundled()[3].parent / "meshes" / "case4_tube.stl", src / "meshes")
    _, robot, base, seam, camera = RUNS[1]
    folder = export(tmp_path, str(src / "case4.yaml"), robot, base, seam, camera)
    moved = shutil.move(folder, tmp_path / "elsewhere")
    shutil.rmtree(src)
    meshes = [o for o in json.loads((moved / "scene.json").read_text())["objects"] if o["kind"] == "mesh"]
    assert meshes and all(not o["path"].startswith("/") and (moved / o["path"]).is_file() for o in meshes)
    r = replay(check_seam, moved, tmp_path / "best.csv")
    res = weldcpp.evaluate(*RUNS[1])
    assert r.returncode == (0 if any(p.feasible for p in res.postures) else 1), r.stderr
    verdicts = [line.split(" ", 1) for line in r.stdout.splitlines()]
    assert [(lab, v == "FEASIBLE") for lab, v in verdicts] == [(p.label, p.feasible) for p in res.postures]


def test_exported_trajectory_against_the_dh_oracle(tmp_path):
    _, robot, base, _, _ = RUNS[0]
    export(tmp_path, *RUNS[0])
    rows = read_rows(tmp_path / "traj.csv")
    res = weldcpp.evaluate(*RUNS[0])
    T_base = weldcpp.load_case(weldcpp.cases.bundled()[0]).bases[base].pose
    tip = flange_to_weld_tip(robot)
    q = np.array([[float(row[f"q{j}"]) if row[f"q{j}"] else math.nan for j in range(1, 7)] for row in rows])
    qd = np.array([[float(row[f"qd{j}"]) if row[f"qd{j}"] else math.nan for j in range(1, 7)] for row in rows])
    t = np.array([float(row["t"]) for row in rows])
    point = np.array([[float(row[k]) for k in ("x_m", "y_m", "z_m")] for row in rows])
    tracked = np.isfinite(q).all(axis=1)
    assert tracked.sum() > 100
    for i in np.flatnonzero(tracked)[::7]:
        T = T_base @ frames(robot, q[i])[-1] @ tip  # the weld tip, by plain DH products
        np.testing.assert_allclose(T, res.path.poses[i], atol=1e-9)
        np.testing.assert_allclose(T[:3, 3], point[i], atol=1e-9)
    # Joint speeds: central differences of the rows where both neighbours are tracked.
    inner = np.flatnonzero(tracked[1:-1] & tracked[:-2] & tracked[2:]) + 1
    np.testing.assert_allclose(qd[inner], (q[inner + 1] - q[inner - 1]) / (t[inner + 1] - t[inner - 1])[:, None],
                               rtol=1e-9, atol=1e-12)
    feasible = np.array([int(row["feasible"]) for row in rows])
    np.testing.assert_array_equal(feasible, (res.best.rules == 0).astype(int))


def test_json_trajectory_holds_the_csv_values(tmp_path):
    export(tmp_path, *RUNS[0])
    export(tmp_path, *RUNS[0], out="traj.json")
    data = json.loads((tmp_path / "traj.json").read_text())
    rows = read_rows(tmp_path / "traj.csv")
    assert data["columns"] == list(rows[0]) and len(data["rows"]) == len(rows)
    for a, b in zip(data["rows"][::50], rows[::50]):
        for c, x in zip(data["columns"], a):
            assert (x is None and b[c] == "") or float(b[c]) == x


def write(path, text):
    path.write_text(text)
    return path


@pytest.fixture
def files(tmp_path):
    folder = export(tmp_path, *RUNS[0])
    return folder, (folder / "path.csv").read_text().splitlines(), json.loads((folder / "scene.json").read_text())


def with_field(line, k, value):
    cells = line.split(",")
    cells[k] = value
    return ",".join(cells)


def bad_path(check_seam, folder, tmp_path, lines):
    p = write(tmp_path / "bad.csv", "\n".join(lines) + "\n")
    return subprocess.run([check_seam, folder / "robot.urdf", folder / "scene.json", p, tmp_path / "o.csv"],
                          capture_output=True, text=True, check=False, timeout=60)


def bad_scene(check_seam, folder, tmp_path, scene):
    s = write(tmp_path / "bad.json", scene if isinstance(scene, str) else json.dumps(scene))
    return subprocess.run([check_seam, folder / "robot.urdf", s, folder / "path.csv", tmp_path / "o.csv"],
                          capture_output=True, text=True, check=False, timeout=60)


def test_bad_path_files(check_seam, files, tmp_path):
    folder, lines, _ = files
    cases = {
        "truncated": (lines[:5] + [lines[5][: len(lines[5]) // 2]], r"bad.csv:6: \w+: (missing|not a number)"),
        "nan": (lines[:3] + [with_field(lines[3], 1, "nan")] + lines[4:], r"bad.csv:4: x: not a finite"),
        "quaternion": (lines[:2] + [",".join(lines[2].split(",")[:4] + ["0.5", "0.5", "0.5", "0.9"])] + lines[3:],
                       r"bad.csv:3: qx..qw: not a unit quaternion"),
        "times": (lines[:3] + [lines[2]] + lines[4:], r"bad.csv:4: t: times must increase"),
        "header": (["time,x,y,z,qx,qy,qz,qw"] + lines[1:], r"bad.csv:1: expected the header"),
        "text": (lines[:2] + [with_field(lines[2], 7, "abc")] + lines[3:], r"bad.csv:3: qw: not a number"),
    }
    for name, (content, pattern) in cases.items():
        r = bad_path(check_seam, folder, tmp_path, content)
        assert r.returncode == 2, (name, r.stdout, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1 and re.search(pattern, r.stderr), (name, r.stderr)


def test_bad_scene_files(check_seam, files, tmp_path):
    folder, _, scene = files
    mesh = copy.deepcopy(scene)
    mesh["objects"].append({"name": "part", "kind": "mesh", "path": "/no/such/part.stl",
                            "pose": {"xyz_m": [0, 0, 0]}})
    corrupt_file = write(tmp_path / "corrupt.stl", "solid x\n this is not an STL\n")
    corrupt = copy.deepcopy(scene)
    corrupt["objects"].append({"name": "part", "kind": "mesh", "path": str(corrupt_file), "pose": {"xyz_m": [0, 0, 0]}})
    unknown = copy.deepcopy(scene)
    unknown["objects"][0]["colour"] = "red"
    wrong = copy.deepcopy(scene)
    wrong["objects"][1]["size_m"] = "big"
    mount = copy.deepcopy(scene)
    mount["robot"]["mount"] = "ceiling"
    cases = {
        "missing mesh": (mesh, r"bad.json: objects\[3\].*/no/such/part.stl"),
        "corrupt mesh": (corrupt, r"bad.json: objects\[3\].*corrupt.stl"),
        "unknown key": (unknown, r"bad.json: objects\[0\].colour: unknown key"),
        "wrong type": (wrong, r"bad.json: objects\[1\].size_m: expected 3 numbers"),
        "mount": (mount, r"bad.json: robot.mount: no object named 'ceiling'"),
        "not json": ("{\"format\": ", r"bad.json:1: not valid JSON"),
    }
    for name, (content, pattern) in cases.items():
        r = bad_scene(check_seam, folder, tmp_path, content)
        assert r.returncode == 2, (name, r.stdout, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1 and re.search(pattern, r.stderr), (name, r.stderr)


def test_export_bad_arguments(tmp_path, capsys):
    for argv, message in ((["--posture", "S+E+W+X"], "no posture 'S+E+W+X'"), (["--seam", "9"], "unknown seam '9'"),
                          (["--out", str(tmp_path / "t.txt")], "expected a .csv or .json file")):
        base = ["export", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1", "--out", str(tmp_path / "t.csv")]
        args = base + argv
        assert cli.main(args) == 2
        err = capsys.readouterr().err
        assert message in err and len(err.strip().splitlines()) == 1
