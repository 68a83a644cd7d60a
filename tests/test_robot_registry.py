"""The robot registry (weldcpp.robots, issue 26): the bundled robots come from their URDFs'
<weldcpp> elements, a user's URDF is a robot anywhere a name is, and `weldcpp robots` lists
them. Oracles: the spec's L_arm values and the reference's DH lengths (|a2| + |a3| for the
UR-like, |a2| + |d4| for the others) written out here, and the URDF files' own text."""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

import pytest
from test_cli_hostile import run_cli  # (exit code, stdout, stderr) of weldcpp.cli.main
from weldcpp import robots

# spec/robots.md (paper arms) and docs/robots.md's DH tables (the real cobots).
L_ARM = {"puma_like": 0.793, "ur_like": 0.735, "wrist_offset": 0.793,
         "ur5e": 0.425 + 0.3922, "ur10e": 0.6127 + 0.57155, "crx10ia_l": 0.710 + 0.540, "doosan_m1013": 0.62 + 0.559}
MORPHOLOGY = {"puma_like": "puma_like", "ur_like": "ur_like", "wrist_offset": "wrist_offset", "ur5e": "ur_like",
              "ur10e": "ur_like", "crx10ia_l": "wrist_offset", "doosan_m1013": "puma_like"}


def test_bundled_robots_and_their_metadata():
    assert set(robots.names()) == set(L_ARM)
    assert robots.names()[:3] == ["puma_like", "wrist_offset", "ur_like"]  # the paper's order of morphologies
    assert robots.paper() == ["puma_like", "wrist_offset", "ur_like"]
    for name, info in robots.bundled().items():
        assert info.morphology == MORPHOLOGY[name]
        assert info.group == ("paper" if name in ("puma_like", "ur_like", "wrist_offset") else "real")
        assert info.l_arm == pytest.approx(L_ARM[name], abs=1e-12)
        assert robots.load(name).l_arm == pytest.approx(L_ARM[name], abs=1e-12)
        assert info.source and info.title


def test_select_expands_all_and_paper_without_repeats_in_the_order_given():
    assert [r.name for r in robots.select(["all"])] == robots.names()
    assert [r.name for r in robots.select(["ur10e", "paper", "puma_like"])] == [
        "ur10e", "puma_like", "wrist_offset", "ur_like"]
    with pytest.raises(robots.RobotError, match=r"unknown robot 'nope'; bundled robots: puma_like, "):
        robots.select(["nope"])


def _user_urdf(tmp_path, name="my_arm", keep_metadata=False):
    """ur_like.urdf renamed, without its <weldcpp> element: a robot a user brings."""
    root = ET.parse(robots.urdf_path("ur_like")).getroot()
    root.set("name", name)
    if not keep_metadata:
        root.remove(root.find("weldcpp"))
    path = tmp_path / f"{name}.urdf"
    ET.ElementTree(root).write(path)
    return path


def test_a_user_urdf_is_a_robot_with_the_default_l_arm(tmp_path):
    path = _user_urdf(tmp_path)
    info = robots.info(str(path))
    assert (info.name, info.group, info.morphology, info.l_arm) == ("my_arm", "user", "", None)
    assert info.ref == str(path.resolve())
    # issue 28: upper arm plus forearm, ur_like's a2 + a3 (urdf/make_urdf.py), not the C++
    # default |o3 - o2| + |o5 - o3| between joint origins (0.7517 m: it counts d4 and d5).
    expected = 0.38 + 0.355
    assert robots.load(info).l_arm == pytest.approx(expected, abs=1e-12)


def test_two_robots_of_one_name_are_refused(tmp_path):
    path = _user_urdf(tmp_path, name="ur_like")
    with pytest.raises(robots.RobotError, match="two robots named 'ur_like'"):
        robots.select(["ur_like", str(path)])


def test_a_bad_metadata_field_names_the_file_and_the_field(tmp_path):
    path = _user_urdf(tmp_path, keep_metadata=True)
    path.write_text(path.read_text().replace('morphology="ur_like"', 'morphology="scara"'))
    with pytest.raises(robots.RobotError, match=re.escape(f"{path}: <weldcpp> morphology: expected one of")):
        robots.info(str(path))
    path.write_text(path.read_text().replace('morphology="scara"', 'morphology="ur_like"')
                    .replace('l_arm="0.735"', 'l_arm="-1"'))
    with pytest.raises(robots.RobotError, match="l_arm: expected a positive length"):
        robots.info(str(path))


def test_a_missing_or_broken_urdf_is_a_clear_error(tmp_path):
    with pytest.raises(robots.RobotError, match="does not exist"):
        robots.info(str(tmp_path / "none.urdf"))
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'>")
    with pytest.raises(robots.RobotError, match=re.escape(f"{bad}: cannot read the URDF")):
        robots.info(str(bad))


def test_cli_robots_lists_every_bundled_robot(capsys):
    code, out, err = run_cli(["robots"], capsys)
    assert code == 0, err
    for name in robots.names():
        model = robots.load(name)
        entry = out.split(f"\n{name}  ")[1] if not out.startswith(f"{name}  ") else out
        assert model.ik_method in entry.split("\n\n")[0]
    assert "source: FANUC-CORPORATION/fanuc_description" in out


def test_cli_robots_takes_a_urdf_path_and_refuses_an_unknown_name(tmp_path, capsys):
    path = _user_urdf(tmp_path)
    code, out, err = run_cli(["robots", str(path)], capsys)
    assert code == 0, err
    assert out.startswith("my_arm  my_arm  [user]") and "standard DH, read from the URDF" in out
    code, _, err = run_cli(["robots", "nope"], capsys)
    assert code == 2 and err.count("\n") == 1 and "unknown robot 'nope'" in err


def test_cli_check_runs_a_user_urdf(tmp_path, capsys):
    path = _user_urdf(tmp_path)
    argv = ["case1", "--base", "A", "--seam", "1", "--camera", "front", "--json"]
    # check exits 1 where no posture welds the whole seam (case 1's seam 1 is longer than
    # the arm's reach: criterion 1 measures its longest feasible part), as check_seam does.
    code, out, err = run_cli(["check", *argv, "--robot", str(path)], capsys)
    mine = json.loads(out)[0]
    assert code == (0 if mine["run"]["feasible_postures"] else 1), err
    code, out, err = run_cli(["check", *argv, "--robot", "ur_like"], capsys)
    bundled = json.loads(out)[0]
    assert code == (0 if bundled["run"]["feasible_postures"] else 1), err
    # The same arm: the same postures and verdicts, named my_arm. Case 1's criterion is a
    # height in units of L_arm, robots.arm_length's here (no <weldcpp> element).
    l_arm = robots.load(str(path)).l_arm
    assert mine["run"]["robot"] == "my_arm"
    assert mine["run"]["value"] * l_arm == pytest.approx(bundled["run"]["value"] * 0.735, abs=1e-5)
    for a, b in zip(mine["postures"], bundled["postures"], strict=True):
        assert (a["posture"], a["feasible"], a["first_failure"]) == (b["posture"], b["feasible"], b["first_failure"])
