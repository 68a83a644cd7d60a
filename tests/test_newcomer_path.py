"""The newcomer path (issue 28): the README's "Your robot, step by step" lines, as written,
in a fresh shell (no venv on PATH, HOME a temporary folder holding my_cell/), on a maker's
URDF that is not a bundled robot and a tool file, through robots, check, study, place
(3 x 3), view --export, export --controller-files and check_seam; then the controller
folder moved elsewhere (the user's folder gone) and checked again. Set
WELDCPP_NEWCOMER_TRANSCRIPT=FILE to keep the transcript with each line's time."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from newcomer_files import BASE_RADIUS_M, write_cell

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
# `weldcpp check`: "  S+E+W+  infeasible ... first failure: collision (forearm_link - wrist_2_link) at ...";
# check_seam: "S+E+W+ collision forearm_link - wrist_2_link at sample 543 (...)" or "S+E+W+ FEASIBLE".
CHECK_LINE = re.compile(r"^\s+(S[+-]E[+-]W[+-])\s+(feasible|infeasible)\b(?:.*first failure: (\w+)(?: \(([\w -]+)\))?)?",
                        re.MULTILINE)
SEAM_LINE = re.compile(r"^(S[+-]E[+-]W[+-]) (?:FEASIBLE|(\w+)(?: ([\w-]+ - [\w-]+))?)", re.MULTILINE)


def readme_lines() -> list[str]:
    section = README[README.index("### Your robot, step by step"):]
    block = re.search(r"```sh\n(.*?)```", section, re.DOTALL).group(1)
    return [line for line in block.splitlines() if line.strip()]


def run_in_fresh_shell(lines: list[str], home: Path, path_extra: Path) -> list[dict]:
    """Each line in one bash (no profile, no rc, a bare environment), its exit code, output
    and wall time."""
    script = ["exec 2>&1"]  # each line's messages beside its output
    for i, line in enumerate(lines):
        script += [f"echo '@@start {i}'; s=$(date +%s.%N)", line, f"echo \"@@end {i} $? $s $(date +%s.%N)\""]
    env = {"HOME": str(home), "PATH": f"{path_extra}:/usr/local/bin:/usr/bin:/bin", "LANG": "C.UTF-8"}
    if "PYTHONPATH" in os.environ:  # a developer's overlay of the package (not set in CI)
        env["PYTHONPATH"] = os.environ["PYTHONPATH"]
    r = subprocess.run(["bash", "--noprofile", "--norc", "-c", "\n".join(script)], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=900, check=False)
    steps = []
    for m in re.finditer(r"@@start (\d+)\n(.*?)@@end \1 (\d+) ([\d.]+) ([\d.]+)\n", r.stdout, re.DOTALL):
        i = int(m.group(1))
        steps.append({"line": lines[i], "out": m.group(2), "rc": int(m.group(3)),
                      "seconds": float(m.group(5)) - float(m.group(4))})
    assert len(steps) == len(lines), r.stdout[-2000:]
    return steps


def check_seam_verdicts(text: str) -> dict[str, tuple]:
    """Per posture: (first failing rule, its pair of bodies) or ("feasible", None)."""
    return {m.group(1): (m.group(2) or "feasible", m.group(3)) for m in SEAM_LINE.finditer(text)}


@pytest.fixture(scope="module")
def newcomer(example, tmp_path_factory):
    home = tmp_path_factory.mktemp("home")
    write_cell(home / "my_cell")
    steps = run_in_fresh_shell(readme_lines(), home, example.parent)
    if os.environ.get("WELDCPP_NEWCOMER_TRANSCRIPT"):
        Path(os.environ["WELDCPP_NEWCOMER_TRANSCRIPT"]).write_text(
            "\n".join(f"$ {s['line']}\n{s['out']}(exit {s['rc']}, {s['seconds']:.1f} s)" for s in steps) + "\n")
    return home, {s["line"].split("#")[0].split()[1] if s["line"].startswith("weldcpp") else
                  s["line"].split()[0]: s for s in steps}


def test_every_line_runs_as_written(newcomer):
    _, steps = newcomer
    for name, s in steps.items():
        allowed = (0, 1) if name in ("check", "check_seam") else (0,)  # 1: no posture welds the seam
        assert s["rc"] in allowed, (s["line"], s["out"])
    assert "command not found" not in "".join(s["out"] for s in steps.values())


def test_robots_reads_the_makers_urdf(newcomer):
    out = newcomer[1]["robots"]["out"]
    assert "my_arm" in out and "closed_form_parallel_axes" in out
    assert re.search(r"^\s+2\s+0\.0000\s+-0\.6127\b", out, re.MULTILINE)  # UR's own DH table (a2 = -0.6127 m)


def test_the_study_ranks_the_users_robot(newcomer):
    home, _ = newcomer
    study = json.loads((home / "my_cell" / "study" / "study.json").read_text())
    assert {r["robot"] for r in study["records"]} == {"ur_like", "my_arm"}
    assert {s["robot"] for s in study["summary"]} == {"ur_like", "my_arm"}
    md = (home / "my_cell" / "study" / "study.md").read_text()
    assert "paper's bases" not in md and "(case 5" not in md  # a user's comparison, in its own words


def test_place_evaluates_a_3x3_grid_with_the_mesh_footprint(newcomer):
    home, steps = newcomer
    report = json.loads((home / "my_cell" / "place" / "placement_case1_A.json").read_text())
    text = json.dumps(report)
    assert "9 tasks evaluated" in steps["place"]["out"], steps["place"]["out"]
    assert "my_arm" in text
    from weldcpp.placement.mount import footprint_radius  # the base's mesh, not a cylinder
    from weldcpp.tools import with_tool
    cell = home / "my_cell"
    fitted = with_tool(str(cell / "my_arm.urdf"), str(cell / "my_torch.yaml")).ref
    assert abs(footprint_radius(fitted) - BASE_RADIUS_M) < 1e-9  # the STL's rim, by construction


def test_view_exports_a_page(newcomer):
    home, _ = newcomer
    page = home / "my_cell" / "case1.html"
    assert page.stat().st_size > 10_000 and "my_arm" in page.read_text(errors="replace")


def test_check_seam_agrees_with_check(newcomer):
    _, steps = newcomer
    check = {m.group(1): ("feasible", None) if m.group(2) == "feasible" else (m.group(3), m.group(4))
             for m in CHECK_LINE.finditer(steps["check"]["out"])}
    assert len(check) == 8, steps["check"]["out"]
    assert check_seam_verdicts(steps["check_seam"]["out"]) == check
    assert steps["check"]["rc"] == steps["check_seam"]["rc"]


def test_the_controller_folder_is_relocatable(newcomer, example, tmp_path):
    home, steps = newcomer
    moved = tmp_path / "on_the_controller"
    shutil.copytree(home / "my_cell" / "controller", moved)
    shutil.rmtree(home / "my_cell" / "meshes")  # the maker's mesh is not where the URDF was
    (home / "my_cell").rename(home / "my_cell_archived")
    assert "/my_cell" not in (moved / "robot.urdf").read_text() + (moved / "scene.json").read_text()
    r = subprocess.run([example.parent / "check_seam", "robot.urdf", "scene.json", "path.csv"], cwd=moved,
                       capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == steps["check_seam"]["rc"], r.stderr
    assert check_seam_verdicts(r.stdout) == check_seam_verdicts(steps["check_seam"]["out"])


def test_robots_lists_a_urdf_without_a_torch(tmp_path, capsys):
    # Was: `weldcpp robots my_arm.urdf` on a maker's URDF: "unknown tool frame 'weld_tip'", exit 2.
    from weldcpp.cli import main
    cell = write_cell(tmp_path / "my_cell")
    assert main(["robots", str(cell / "my_arm.urdf")]) == 0
    out = capsys.readouterr().out
    assert "no torch (no 'weld_tip' link): give one with --tool" in out
    assert "flange at" in out and "weld tip at" not in out


def test_robots_decides_a_missing_torch_by_the_links_not_the_error_words(tmp_path, capsys):
    # Was: whether a URDF had no torch was read from the engine's error text, where the URDF's
    # path is written too: a URDF with neither weld_tip nor flange, in a folder named
    # flange_cell, was retried at a 'flange' link it does not have and the error named that.
    import xml.etree.ElementTree as ET

    from cli_run import run_cli

    cell = write_cell(tmp_path / "flange_cell")
    tree = ET.parse(cell / "my_arm.urdf")
    root = tree.getroot()
    for el in list(root):  # the flange link and the joint that carries it
        if el.get("name") == "flange" or (el.tag == "joint" and el.find("child").get("link") == "flange"):
            root.remove(el)
    tree.write(cell / "my_arm.urdf")
    assert "flange" not in {lk.get("name") for lk in root.iterfind("link")}
    code, _, err = run_cli(["robots", str(cell / "my_arm.urdf")], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert "unknown tool frame 'weld_tip'" in err, err
