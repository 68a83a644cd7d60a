"""Bad case files give a clear CaseError (a ValueError) naming the file, the field and
the bad value, never a traceback from deep inside."""

import copy

import pytest
import weldcpp
import yaml
from weldcpp.cases import CaseError

CASE4 = next(p for p in weldcpp.cases.bundled() if p.name.startswith("case4_"))


def write(tmp_path, data, name="bad_case.yaml"):
    f = tmp_path / name
    f.write_text(yaml.safe_dump(data, sort_keys=False))
    return f


def error(tmp_path, data) -> str:
    f = write(tmp_path, data)
    with pytest.raises(CaseError) as info:
        weldcpp.load_case(f)
    msg = str(info.value)
    assert str(f) in msg  # names the file
    # No chained traceback from inside the parser or the schema library.
    assert info.value.__cause__ is None and (info.value.__context__ is None or info.value.__suppress_context__)
    return msg


def test_the_copy_is_good(tmp_path, good):
    assert weldcpp.load_case(write(tmp_path, good)).id == "case4"


def test_unknown_key(tmp_path, good):
    good["bases"]["A"]["yaw_deg"] = 90
    assert "bases.A.yaw_deg: unknown key" in error(tmp_path, good)


def test_unknown_top_level_key(tmp_path, good):
    good["robots"] = ["ur_like"]
    assert "robots: unknown key" in error(tmp_path, good)


def test_missing_field(tmp_path, good):
    del good["seams"]["1.2"]["segments"][0]["sweep_deg"]
    assert "seams.1.2.segments[0].sweep_deg: missing field" in error(tmp_path, good)
    bad = copy.deepcopy(good)
    del bad["criterion"]
    assert "criterion: missing field" in error(tmp_path, bad)


def test_wrong_type(tmp_path, good):
    good["bases"]["B"]["xyz_m"] = "above the tube"
    msg = error(tmp_path, good)
    assert "bases.B.xyz_m" in msg and "'above the tube'" in msg
    good["bases"]["B"]["xyz_m"] = [0, 0]
    assert "bases.B.xyz_m" in error(tmp_path, good)


def test_negative_speed(tmp_path, good):
    good["welding"]["speed_cm_min"] = {"default": -5, "min": -10, "max": 90}
    msg = error(tmp_path, good)
    assert "welding.speed_cm_min" in msg and "-10" in msg


def test_default_outside_its_range(tmp_path, good):
    good["welding"]["tilt_deg"] = {"default": 60, "min": 40, "max": 50}
    msg = error(tmp_path, good)
    assert "welding.tilt_deg" in msg and "60" in msg


def test_range_outside_the_physical_one(tmp_path, good):
    good["welding"]["tilt_deg"] = {"default": 45, "min": 40, "max": 95}
    assert "welding.tilt_deg: range [40.0, 95.0] must lie in [5, 90] (below 5 deg the wire grazes surface 1)" in error(tmp_path, good)
    good["welding"]["tilt_deg"] = {"default": 45, "min": 40, "max": 50}
    good["welding"]["corner_transition_m"] = {"default": 0.3, "min": 0.01, "max": 0.3}
    assert "welding.corner_transition_m: range [0.01, 0.3] must lie in [0.02, 0.2]" in error(tmp_path, good)
    # spec/welding.md: the transition length is a parameter in [0.02, 0.20] m.
    good["welding"]["corner_transition_m"] = {"default": 0.2, "min": 0.01, "max": 0.2}
    assert "welding.corner_transition_m: range [0.01, 0.2] must lie in [0.02, 0.2]" in error(tmp_path, good)


def test_missing_mesh(tmp_path, good):
    good["scene"]["tube"]["path"] = "meshes/no_such_tube.stl"
    msg = error(tmp_path, good)
    assert "scene.tube.path: mesh file 'meshes/no_such_tube.stl' does not exist" in msg


@pytest.mark.parametrize("n1,n2,expect", [
    ([0, 0, 0], [0, -1, 0], "degenerate (zero-length) vector"),
    ([0, 1, 0], [0, -1, 0], "are parallel"),
    ([1, 0, 0], [0, -1, 0], "n1 [1.0, 0.0, 0.0] is not perpendicular to the travel"),
])
def test_degenerate_normals(tmp_path, good, n1, n2, expect):
    seg = good["seams"]["1.1"]["segments"][0]
    seg["n1"], seg["n2"] = n1, n2
    msg = error(tmp_path, good)
    assert "seams.1.1.segments[0]" in msg and expect in msg


def test_degenerate_line(tmp_path, good):
    good["seams"]["1.1"]["segments"][0] = {"kind": "line", "start_m": [0, 0, 0], "end_m": [0, 0, 0],
                                           "n1": [0, 0, 1], "n2": [1, 0, 0]}
    assert "seams.1.1.segments[0]: line from start to end: degenerate" in error(tmp_path, good)


def test_unknown_segment_kind(tmp_path, good):
    good["seams"]["1.1"]["segments"][0]["kind"] = "spline"
    msg = error(tmp_path, good)
    assert "seams.1.1.segments[0]" in msg and "'spline'" in msg


def test_broken_chain(tmp_path, good):
    good["seams"]["1.1"]["segments"].append(good["seams"]["1.4"]["segments"][0])
    assert "seams.1.1.segments: seam '1.1': segment 1 does not start where segment 0 ends" in error(tmp_path, good)


def test_mounted_on_nothing(tmp_path, good):
    good["bases"]["A"]["mounted_on"] = "ceiling"
    assert "bases.A.mounted_on: no scene object 'ceiling'" in error(tmp_path, good)


def test_unquoted_seam_name(tmp_path):
    f = tmp_path / "bad_case.yaml"
    text = CASE4.read_text().replace('"1.1":', "1.1:").replace("path: meshes/", f"path: {CASE4.parent}/meshes/")
    f.write_text(text)
    with pytest.raises(CaseError, match=r"seams.1.1 \(the name\): Input should be a valid string(.|\n)*quote them"):
        weldcpp.load_case(f)


def test_not_yaml_and_not_a_file(tmp_path):
    f = tmp_path / "bad_case.yaml"
    f.write_text("id: [case4\n")
    with pytest.raises(CaseError, match="bad_case.yaml: not valid YAML"):
        weldcpp.load_case(f)
    f.write_text("- just\n- a list\n")
    with pytest.raises(CaseError, match="bad_case.yaml: expected a mapping"):
        weldcpp.load_case(f)
    with pytest.raises(CaseError, match="no_such_case.yaml: cannot read the case file"):
        weldcpp.load_case(tmp_path / "no_such_case.yaml")


def test_cli_show_bad_case(tmp_path, capsys):
    from weldcpp.cli import main

    assert main(["show", str(tmp_path / "nothing.yaml")]) == 2
    assert "nothing.yaml: cannot read the case file" in capsys.readouterr().err


def test_cli_show_draws_a_png(tmp_path, capsys):
    from weldcpp.cli import main

    out = tmp_path / "case3.png"
    assert main(["show", "case3", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000
    assert str(out) in capsys.readouterr().out


def test_two_angle_units(tmp_path, good):
    good["bases"]["A"]["rpy_rad"] = [0, 0, 1.5707963267948966]
    assert "bases.A: give rpy_deg or rpy_rad, not both" in error(tmp_path, good)


def test_radians_are_read_as_radians(tmp_path, good):
    del good["bases"]["A"]["rpy_deg"]
    good["bases"]["A"]["rpy_rad"] = [0, 0, 1.5707963267948966]
    case = weldcpp.load_case(write(tmp_path, good))
    assert abs(case.bases["A"].pose[1, 0] - 1) < 1e-15  # yaw pi/2 turns x onto y
