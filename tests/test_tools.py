"""A robot's tool (TCP) and L_arm given by the user, package:// URIs and xacro files
(issue 28, item 1): the varied robot's frames, torques and collision shapes checked against
hand products, a point-mass formula on Pinocchio's frames of the unmodified URDF, and the
numbers of the tool file itself; the commands run on a URDF in a temp folder."""

import json
import math
import re
import warnings
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from test_ik_oracles import pin_q
from test_robot_uncertainty import point_mass_gravity
from weldcpp import robots, tools
from weldcpp.cli import main

STICK_OUT = 0.015


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("WELDCPP_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)


def _rot(axis: str, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return {"x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
            "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]


def _hand_pose(x, y, z, roll, pitch, yaw, deg=True) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll), written out (not weldcpp's placement)."""
    f = math.radians if deg else float
    T = np.eye(4)
    T[:3, :3] = _rot("z", f(yaw)) @ _rot("y", f(pitch)) @ _rot("x", f(roll))
    T[:3, 3] = (x, y, z)
    return T


def _pin_frame(urdf_path, link: str, q) -> np.ndarray:
    model = pin.buildModelFromUrdf(str(urdf_path))
    data = model.createData()
    pin.forwardKinematics(model, data, pin_q(model, q))
    pin.updateFramePlacements(model, data)
    return data.oMf[model.getFrameId(link)].homogeneous


def _postures(robot, rng, n):
    lo, hi = robot.position_lower, robot.position_upper
    return rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi), (n, 6))


def _user_urdf(tmp_path, source="ur_like", strip=(), name="my_arm"):
    """A bundled URDF as a user's file: no <weldcpp> element, the links ``strip`` removed."""
    root = ET.parse(robots.urdf_path(source)).getroot()
    root.set("name", name)
    root.remove(root.find("weldcpp"))
    for j in list(root.iterfind("joint")):
        if j.find("child").get("link") in strip:
            root.remove(j)
    for lk in list(root.iterfind("link")):
        if lk.get("name") in strip:
            root.remove(lk)
    path = tmp_path / "arm" / f"{name}.urdf"
    path.parent.mkdir(exist_ok=True)
    ET.ElementTree(root).write(path)
    return path


TOOL_YAML = """\
tip: {xyz_m: [0.05, 0.01, 0.22], rpy_deg: [5, 40, -10]}
mass_kg: 2.5
com_m: [0.02, -0.01, 0.09]
torch:
  - {kind: cylinder, radius_m: 0.022, length_m: 0.15, pose: {xyz_m: [0, 0, 0.075]}}
  - {kind: sphere, radius_m: 0.03, pose: {xyz_m: [0.01, 0, 0.16]}}
nozzle:
  - {kind: cylinder, radius_m: 0.011, length_m: 0.03, pose: {xyz_m: [0.035, 0.005, 0.19], rpy_deg: [5, 40, -10]}}
camera:
  - {kind: box, size_m: [0.04, 0.03, 0.05], pose: {xyz_m: [0.05, 0, 0.1], rpy_deg: [0, 0, 30]}}
"""


def _tool_file(tmp_path, text=TOOL_YAML, name="torch.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("name", ["ur_like", "ur10e", "crx10ia_l"])
def test_a_pose_tool_puts_the_contact_tip_at_that_pose_on_the_flange(name, rng):
    pose = (0.03, -0.02, 0.27, 10.0, 35.0, -20.0)
    info = tools.with_tool(name, ",".join(map(str, pose)))
    tip, weld = robots.load(info, tool="contact_tip"), robots.load(info)
    T_tool = _hand_pose(*pose)
    for q in _postures(tip, rng, 20):
        flange = _pin_frame(robots.urdf_path(name), "flange", q)  # the unmodified URDF
        np.testing.assert_allclose(tip.fk(q), flange @ T_tool, atol=1e-12)
        np.testing.assert_allclose(weld.fk(q), flange @ T_tool @ _hand_pose(0, 0, STICK_OUT, 0, 0, 0), atol=1e-12)
    # The robot keeps its name, its L_arm and its torch's shapes and mass: only the TCP moved.
    assert info.name == name and robots.load(info).l_arm == robots.load(name).l_arm
    for a, b in zip(robots.load(info).collision_geometry["torch"], robots.load(name).collision_geometry["torch"],
                    strict=True):
        assert (a["type"], a["size"]) == (b["type"], b["size"])
        np.testing.assert_array_equal(a["origin"], b["origin"])
    q = _postures(tip, rng, 1)[0]
    np.testing.assert_allclose(weld.gravity_torques(q), robots.load(name).gravity_torques(q), atol=1e-12)


def test_a_link_name_tool_is_that_links_frame(rng):
    info = tools.with_tool("ur10e", "wrist_3_link")
    tip = robots.load(info, tool="contact_tip")
    for q in _postures(tip, rng, 10):
        np.testing.assert_allclose(tip.fk(q), _pin_frame(robots.urdf_path("ur10e"), "wrist_3_link", q), atol=1e-12)
    with pytest.raises(tools.ToolError, match="not a pose x,y,z,roll,pitch,yaw, a tool file or a link of ur10e"):
        tools.with_tool("ur10e", "no_such_link")
    with pytest.raises(tools.ToolError, match="expected a pose x,y,z,roll,pitch,yaw"):
        tools.with_tool("ur10e", "0,0,0.2")


def _point_mass_torques(urdf_path, link: str, mass: float, com, q) -> np.ndarray:
    """G_j = -m (z_j x (c - o_j)) . g over the joints that move ``link``, its frame and the
    joint frames placed by Pinocchio on the URDF given."""
    root = ET.parse(urdf_path).getroot()
    axes = {j.get("name"): np.array([float(v) for v in (j.find("axis").get("xyz") if j.find("axis") is not None
                                                         else "1 0 0").split()]) for j in root.iterfind("joint")}
    model = pin.buildModelFromUrdf(str(urdf_path))
    data = model.createData()
    pin.forwardKinematics(model, data, pin_q(model, q))
    pin.updateFramePlacements(model, data)
    return point_mass_gravity(model, data, axes, link, mass, com)


def test_a_tool_files_mass_replaces_the_torchs_in_the_static_torques(tmp_path, rng):
    """ur10e's own torch is 1.5 kg at (0.03, 0, 0.08) in the flange frame (docs/robots.md);
    the file's is 2.5 kg at (0.02, -0.01, 0.09): the torques change by the difference of the
    two point masses on the flange."""
    original, varied = robots.load("ur10e"), robots.load(tools.with_tool("ur10e", str(_tool_file(tmp_path))))
    urdf = robots.urdf_path("ur10e")
    for q in _postures(original, rng, 20):
        expected = (_point_mass_torques(urdf, "flange", 2.5, (0.02, -0.01, 0.09), q)
                    - _point_mass_torques(urdf, "flange", 1.5, (0.03, 0.0, 0.08), q))
        assert np.abs(expected).max() > 0.05
        np.testing.assert_allclose(varied.gravity_torques(q) - original.gravity_torques(q), expected, atol=1e-9)


def _origin(xyz, rpy_deg=(0, 0, 0)) -> np.ndarray:
    return _hand_pose(*xyz, *rpy_deg)


def test_a_tool_files_shapes_and_tip_are_the_robots(tmp_path, rng):
    info = tools.with_tool("ur10e", str(_tool_file(tmp_path)))
    geometry = robots.load(info).collision_geometry
    expected = {
        "torch": [("cylinder", (0.022, 0.15, 0.0), _origin((0, 0, 0.075))),
                  ("sphere", (0.03, 0.0, 0.0), _origin((0.01, 0, 0.16)))],
        "nozzle": [("cylinder", (0.011, 0.03, 0.0), _origin((0.035, 0.005, 0.19), (5, 40, -10)))],
        "camera": [("box", (0.04, 0.03, 0.05), _origin((0.05, 0, 0.1), (0, 0, 30)))],
    }
    for link, shapes in expected.items():
        got = geometry[link]
        assert len(got) == len(shapes), link
        for g, (kind, size, origin) in zip(got, shapes):
            assert g["type"] == kind and g["size"] == pytest.approx(size, abs=1e-15)
            np.testing.assert_allclose(g["origin"], origin, atol=1e-12)
    # The old torch's shapes are gone: the torch link holds the file's two shapes only.
    assert len(geometry["torch"]) == 2
    tip = robots.load(info, tool="contact_tip")
    for q in _postures(tip, rng, 5):
        flange = _pin_frame(robots.urdf_path("ur10e"), "flange", q)
        np.testing.assert_allclose(tip.fk(q), flange @ _hand_pose(0.05, 0.01, 0.22, 5, 40, -10), atol=1e-12)


def test_a_bad_tool_file_is_one_line_naming_the_file_and_the_field(tmp_path):
    bad = _tool_file(tmp_path, TOOL_YAML.replace("radius_m: 0.03,", "radius_m: -0.03,"), "bad.yaml")
    with pytest.raises(ValueError, match=re.escape(f"{bad}: torch[1].radius_m:")):
        tools.with_tool("ur10e", str(bad))
    typo = _tool_file(tmp_path, TOOL_YAML.replace("mass_kg", "mass"), "typo.yaml")
    with pytest.raises(ValueError, match=re.escape(f"{typo}: mass: unknown key")):
        tools.with_tool("ur10e", str(typo))
    with pytest.raises(ValueError, match="does not exist"):
        tools.with_tool("ur10e", str(tmp_path / "none.yaml"))


ARM_ONLY = ("flange", "torch", "nozzle", "contact_tip", "weld_tip", "camera")


def test_a_urdf_without_a_flange_gets_the_tool_on_its_last_link(tmp_path, rng):
    path = _user_urdf(tmp_path, strip=ARM_ONLY)
    pose = (0.0, 0.05, 0.3, 0.0, 20.0, 0.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        info = tools.with_tool(str(path), ",".join(map(str, pose)))
    assert any("no 'flange' link; the tool is fitted on 'link6'" in str(w.message) for w in caught)
    tip = robots.load(info, tool="contact_tip")
    for q in _postures(tip, rng, 10):
        np.testing.assert_allclose(tip.fk(q), _pin_frame(path, "link6", q) @ _hand_pose(*pose), atol=1e-12)


# --- L_arm -------------------------------------------------------------------------------

# Upper arm + forearm of each DH table (docs/robots.md): |a2| + |a3| of the UR-like arms,
# |a2| + |d4| of the others (the paper's PUMA-like: a2 0.42, d4 0.38; urdf/make_urdf.py).
DH_ARM = {"puma_like": 0.42 + 0.38, "ur_like": 0.38 + 0.355, "ur5e": 0.425 + 0.3922, "ur10e": 0.6127 + 0.57155,
          "crx10ia_l": 0.710 + 0.540, "doosan_m1013": 0.62 + 0.559}


@pytest.mark.parametrize("name", sorted(DH_ARM))
def test_the_default_l_arm_is_upper_arm_plus_forearm(name, tmp_path):
    info = robots.info(str(_user_urdf(tmp_path, source=name, name=f"my_{name}")))
    assert info.l_arm is None
    assert robots.load(info).l_arm == pytest.approx(DH_ARM[name], abs=1e-9)


def test_l_arm_given_scales_the_height_criterion(tmp_path, capsys):
    path = _user_urdf(tmp_path)
    argv = ["check", "case1", "--robot", str(path), "--base", "A", "--seam", "1", "--camera", "front", "--json"]
    runs = {}
    for l_arm in (None, 1.0):
        code = main(argv + ([] if l_arm is None else ["--l-arm", str(l_arm)]))
        out, err = capsys.readouterr()
        runs[l_arm] = json.loads(out)[0]["run"]
        assert code == exit_code(runs[l_arm]), err
    # criterion 1 is a height over L_arm: the default's 0.735 m (ur_like's a2 + a3), then 1 m.
    assert runs[1.0]["value"] * 1.0 == pytest.approx(runs[None]["value"] * 0.735, abs=2e-6)  # records: 6 digits
    assert runs[1.0]["value"] > 0


# --- package:// and xacro ----------------------------------------------------------------

STL = """solid t
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0.01 0 0
vertex 0 0.01 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 0 0 0.01
vertex 0.01 0 0
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0.01 0
vertex 0 0 0.01
endloop
endfacet
facet normal 1 1 1
outer loop
vertex 0.01 0 0
vertex 0 0 0.01
vertex 0 0.01 0
endloop
endfacet
endsolid t
"""
URI = "package://mypkg/meshes/x.stl"


def _package_urdf(tmp_path):
    """ur_like with a small mesh on link6 named by a package:// URI; the package in ws/."""
    pkg = tmp_path / "ws" / "src" / "mypkg"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "package.xml").write_text("<package format='3'><name>mypkg</name></package>")
    (pkg / "meshes" / "x.stl").write_text(STL)
    path = _user_urdf(tmp_path)
    root = ET.parse(path).getroot()
    link6 = next(lk for lk in root.iterfind("link") if lk.get("name") == "link6")
    c = ET.SubElement(link6, "collision")
    ET.SubElement(c, "origin", xyz="0 0 0.05", rpy="0 0 0")
    ET.SubElement(ET.SubElement(c, "geometry"), "mesh", filename=URI)
    ET.ElementTree(root).write(path)
    return path, pkg / "meshes" / "x.stl"


def _mesh_paths(info) -> list[str]:
    return [s["mesh_path"] for s in robots.load(info).collision_geometry["link6"] if s["type"] == "mesh"]


def test_package_uris_resolve_against_ros_package_path_and_a_package_path(tmp_path, monkeypatch):
    path, mesh = _package_urdf(tmp_path)
    with pytest.raises(robots.RobotError) as e:
        robots.info(str(path))
    assert URI in str(e.value) and "\n" not in str(e.value)
    assert _mesh_paths(robots.info(str(path), package_path=[str(tmp_path / "ws")])) == [str(mesh.resolve())]
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws" / "src"))
    assert _mesh_paths(robots.info(str(path))) == [str(mesh.resolve())]


def test_cli_package_path_resolves_and_a_missing_package_is_one_line(tmp_path, capsys):
    path, _ = _package_urdf(tmp_path)
    argv = ["check", "case1", "--robot", str(path), "--base", "A", "--seam", "1", "--camera", "front"]
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and URI in err, err
    code = main(argv + ["--package-path", str(tmp_path / "ws")])
    out, err = capsys.readouterr()
    # Exit 1: no posture welds case 1's whole seam 1 (longer than the arm's reach), as check_seam.
    assert code == 1 and " 0 of 8 postures feasible" in out.splitlines()[0], err
    assert out.startswith("case1 my_arm base A seam 1 camera front: max_weldable_height")


XACRO = """<?xml version="1.0"?>
<robot name="xarm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="upper" value="0.38"/>
  <xacro:macro name="tip" params="name parent z">
    <link name="${name}"/>
    <joint name="${name}_mount" type="fixed">
      <parent link="${parent}"/><child link="${name}"/>
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>
BODY
</robot>
"""


def test_a_xacro_file_expands_and_loads(tmp_path, rng):
    pytest.importorskip("xacro")
    root = ET.parse(robots.urdf_path("ur_like")).getroot()
    root.remove(root.find("weldcpp"))
    for j in list(root.iterfind("joint")):
        if j.get("name") == "stick_out":
            root.remove(j)
    root.remove(next(lk for lk in root.iterfind("link") if lk.get("name") == "weld_tip"))
    body = "".join(ET.tostring(e, encoding="unicode") for e in root).replace('xyz="0.38 0.0 0.0"', 'xyz="${upper} 0.0 0.0"')
    path = tmp_path / "xarm.urdf.xacro"
    path.write_text(XACRO.replace("BODY", body + '<xacro:tip name="weld_tip" parent="contact_tip" z="0.015"/>'))
    info = robots.info(str(path))
    assert info.name == "xarm"
    mine, bundled = robots.load(info), robots.load("ur_like")
    for q in _postures(mine, rng, 10):
        np.testing.assert_allclose(mine.fk(q), bundled.fk(q), atol=1e-12)


# --- the command line and the case file ----------------------------------------------------

# The bundled torch of the real robots (docs/robots.md "What every real robot gets").
REAL_TORCH = """\
tip: {xyz_m: [0.04, 0, 0.20], rpy_deg: [0, 45, 0]}
mass_kg: 1.5
com_m: [0.03, 0, 0.08]
torch:
  - {kind: cylinder, radius_m: 0.02, length_m: 0.16, pose: {xyz_m: [0, 0, 0.08]}}
  - {kind: cylinder, radius_m: 0.01, length_m: 0.03, pose: {xyz_m: [0.008180194846605366, 0, 0.16818019484660535], rpy_deg: [0, 45, 0]}}
nozzle:
  - {kind: cylinder, radius_m: 0.01, length_m: 0.03, pose: {xyz_m: [0.02939339828220179, 0, 0.1893933982822018], rpy_deg: [0, 45, 0]}}
camera:
  - {kind: box, size_m: [0.03, 0.03, 0.05], pose: {xyz_m: [0.04, 0, 0.11]}}
"""


def exit_code(run: dict) -> int:
    """`weldcpp check`'s exit code for a run: 1 when no posture welds the whole seam (as
    check_seam), else 0."""
    return 0 if run["feasible_postures"] else 1


def _check(capsys, *argv):
    code = main(["check", *argv, "--json"])
    out, err = capsys.readouterr()
    result = json.loads(out)[0]
    assert code == exit_code(result["run"]), err
    return result, err


def test_cli_check_with_a_tool_file_on_a_user_urdf(tmp_path, capsys):
    """A UR10e without our torch, flange or <weldcpp> element, in a temp folder, with the
    bundled torch given back as a tool file: the bundled ur10e's postures and verdicts."""
    path = _user_urdf(tmp_path, source="ur10e", strip=ARM_ONLY, name="my_ur10e")
    tool = _tool_file(tmp_path, REAL_TORCH)
    where = ["case1", "--base", "A", "--seam", "1", "--camera", "behind"]
    mine, err = _check(capsys, *where, "--robot", str(path), "--tool", str(tool))
    assert "note: my_ur10e: no 'flange' link; the tool is fitted on 'wrist_3_link'" in err
    bundled, _ = _check(capsys, *where, "--robot", "ur10e")
    assert mine["run"]["robot"] == "my_ur10e"
    assert mine["run"]["value"] == pytest.approx(bundled["run"]["value"], abs=1e-9)
    for a, b in zip(mine["postures"], bundled["postures"], strict=True):
        assert (a["posture"], a["feasible"], a["first_failure"]) == (b["posture"], b["feasible"], b["first_failure"])
        assert a["feasible_fraction"] == pytest.approx(b["feasible_fraction"], abs=1e-12)


def test_a_case_file_names_its_robot_and_tool(tmp_path, capsys):
    path = _user_urdf(tmp_path, source="ur10e", strip=ARM_ONLY, name="my_ur10e")
    _tool_file(tmp_path / "arm", REAL_TORCH)
    src = next(p for p in __import__("weldcpp").cases.bundled() if p.name.startswith("case1"))
    case = path.parent / "mycase.yaml"
    case.write_text(src.read_text() + "\nrobot: my_ur10e.urdf\ntool: torch.yaml\n")
    mine, _ = _check(capsys, str(case), "--base", "A", "--seam", "1", "--camera", "behind")
    bundled, _ = _check(capsys, "case1", "--base", "A", "--seam", "1", "--camera", "behind", "--robot", "ur10e")
    assert mine["run"]["robot"] == "my_ur10e"
    assert [(p["posture"], p["feasible"]) for p in mine["postures"]] == \
        [(p["posture"], p["feasible"]) for p in bundled["postures"]]
    # --tool on the command line wins over the case's: a pose 0.1 m further out changes the run.
    moved, _ = _check(capsys, str(case), "--base", "A", "--seam", "1", "--camera", "behind", "--tool=0,0,0.3,0,45,0")
    assert [p["feasible_fraction"] for p in moved["postures"]] != [p["feasible_fraction"] for p in mine["postures"]]


def test_the_tool_file_of_the_docs_is_valid_and_means_what_it_says(tmp_path):
    """docs/robots.md's example: its contact tip and its mass reach the robot."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "robots.md").read_text()
    block = text.split("### The tool (TCP)")[1].split("```yaml\n")[1].split("```")[0]
    info = tools.with_tool("ur10e", str(_tool_file(tmp_path, block, "docs.yaml")))
    q = np.array([0.3, -1.0, 1.2, -0.5, 1.1, 0.2])
    flange = _pin_frame(robots.urdf_path("ur10e"), "flange", q)
    np.testing.assert_allclose(robots.load(info, tool="contact_tip").fk(q), flange @ _hand_pose(0.04, 0, 0.2, 0, 45, 0),
                               atol=1e-12)
    # The same torch as the bundled one (1.5 kg at (0.03, 0, 0.08)): the same static torques.
    np.testing.assert_allclose(robots.load(info).gravity_torques(q), robots.load("ur10e").gravity_torques(q), atol=1e-9)
    assert [s["type"] for s in robots.load(info).collision_geometry["camera"]] == ["box"]
