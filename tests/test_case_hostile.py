"""Issue 16, case files: each hostile example of the issue as a regression test, with the
exception type and message checked. The oracles are hand-derived: the field the mutation
touched, the sample count of a straight seam (ceil(L / step) + 1), the file kinds the
kernel reports. Examples that used to hang or exhaust memory run in a forked child
(tests/forked.py) with a memory cap, so a regression fails instead of stalling the run."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import weldcpp
import yaml
from forked import run_forked
from test_case_errors import CASE4, write
from weldcpp import case_input
from weldcpp.cases import CaseError
from weldcpp.path import MAX_PATH_SAMPLES, PathTooLongError, WeldParams, sample_path
from weldcpp.seams import Line, Seam

CASE1 = next(p for p in weldcpp.cases.bundled() if p.name.startswith("case1_"))


def case_error(file) -> str:
    """The CaseError of loading ``file``; it names the file and chains no inner traceback."""
    with pytest.raises(CaseError) as info:
        weldcpp.load_case(file)
    msg = str(info.value)
    assert str(file) in msg
    assert info.value.__cause__ is None and info.value.__suppress_context__ or info.value.__context__ is None
    return msg


# --- finite numbers -----------------------------------------------------------------------

@pytest.mark.parametrize("value", [float("inf"), float("-inf"), float("nan")])
def test_an_infinite_box_size_is_refused(tmp_path, good, value):
    good["scene"]["plate"]["size_m"][0] = value
    msg = case_error(write(tmp_path, good))
    assert "scene.plate.size_m[0]: Input should be a finite number" in msg


@pytest.mark.parametrize("field, index", [("xyz_m", 1), ("rpy_deg", 2)])
def test_a_nan_pose_is_refused(tmp_path, good, field, index):
    good["bases"]["A"][field][index] = float("nan")
    assert f"bases.A.{field}[{index}]: Input should be a finite number" in case_error(write(tmp_path, good))


def test_nan_in_welding_ranges_and_segments_is_refused(tmp_path, good):
    good["welding"]["tilt_deg"]["max"] = float("nan")
    assert "welding.tilt_deg.max: Input should be a finite number" in case_error(write(tmp_path, good))
    del good["welding"]
    good["seams"]["1.1"]["segments"][0]["sweep_deg"] = float("inf")
    assert "seams.1.1.segments[0].sweep_deg: Input should be a finite number" in case_error(write(tmp_path, good))


def test_a_number_that_overflows_and_bools_and_strings_are_not_numbers(tmp_path, good):
    good["bases"]["B"]["xyz_m"][0] = "__huge__"
    f = tmp_path / "overflow.yaml"  # YAML reads 1.0e+999 as a float: infinity
    f.write_text(write(tmp_path, good).read_text().replace("__huge__", "1.0e+999"))
    assert "bases.B.xyz_m[0]: Input should be a finite number (got inf)" in case_error(f)
    good["bases"]["B"]["xyz_m"][0] = 0.0
    good["scene"]["plate"]["size_m"] = [True, 1, 1]  # YAML's true is not 1 m
    assert "scene.plate.size_m[0]: Input should be a valid number" in case_error(write(tmp_path, good))
    good["scene"]["plate"]["size_m"] = ["1.5", 1, 1]
    assert "scene.plate.size_m[0]: Input should be a valid number" in case_error(write(tmp_path, good))


def test_numbers_out_of_the_cells_range(tmp_path, good):
    good["scene"]["plate"]["pose"] = {"xyz_m": [1e300, 0, 0]}
    assert "scene.plate.pose.xyz_m[0]: Input should be less than or equal to 1000" in case_error(
        write(tmp_path, good))


# --- the criterion --------------------------------------------------------------------------

def test_criterion_name_and_number_must_agree(tmp_path, good):
    good["criterion"]["name"] = "max_weldable_height"  # criterion 1's name on case 4 (number 4)
    msg = case_error(write(tmp_path, good))
    assert "criterion: criterion 4 is 'feasible_quarters', not 'max_weldable_height'" in msg
    good["criterion"]["name"] = "most_beautiful_weld"
    assert "criterion.name: Input should be 'max_weldable_height'" in case_error(write(tmp_path, good))
    good["criterion"] = {"number": True, "name": "max_weldable_height"}
    assert "criterion.number: Input should be a valid integer" in case_error(write(tmp_path, good))
    good["criterion"] = {"number": 6, "name": "max_weldable_height"}
    assert "criterion.number: Input should be less than or equal to 5" in case_error(write(tmp_path, good))


def test_the_schema_criteria_are_the_evaluations():
    from weldcpp import evaluation
    from weldcpp.case_schema import CRITERIA

    assert set(CRITERIA.values()) == set(evaluation._CRITERIA)
    for path in weldcpp.cases.bundled():  # spec/welding.md: case k has criterion k
        case = weldcpp.load_case(path)
        assert CRITERIA[case.criterion.number] == case.criterion.name
        assert path.name.startswith(f"case{case.criterion.number}_")


# --- bounded messages ---------------------------------------------------------------------

def _alias_bomb(levels: int = 9, width: int = 9) -> str:
    """A billion laughs: level k is a list of ``width`` aliases of level k - 1, so that
    expanding it makes width ** levels strings (9 ** 9 = 387 million)."""
    lines = ['a0: &a0 "lol"']
    for k in range(1, levels + 1):
        lines.append(f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * width)}]")
    return "\n".join(lines) + "\n"


def _bomb_case(tmp_path, good, where: str):
    """The case with the bomb's top level in a field that the schema rejects."""
    text = _alias_bomb() + yaml.safe_dump(good, sort_keys=False)
    if where == "title":
        text = text.replace(f"title: {good['title']}", "title: *a9", 1)
    else:  # a key that the schema does not know: the error quotes its value
        text = text.replace("criterion:\n", "unknown_key: *a9\ncriterion:\n", 1)
    f = tmp_path / "bomb.yaml"
    f.write_text(text)
    return f


@pytest.mark.parametrize("where", ["title", "unknown key"])
def test_an_alias_bomb_is_not_expanded_by_the_error(tmp_path, good, where):
    f = _bomb_case(tmp_path, good, where)
    # Expanded, the message would need gigabytes; the child may grow by 200 MB at most.
    out = run_forked(lambda: weldcpp.load_case(f), limit_s=60, memory_bytes=200 * 2**20)
    assert out.kind == "raised" and out.error_type == "CaseError", out
    assert len(out.message) <= case_input.MAX_MESSAGE_CHARS
    assert ("title: Input should be a valid string" if where == "title" else "unknown_key: unknown key") in out.message
    assert "a0" in out.message or "unknown_key" in out.message  # names the field


def test_a_huge_value_is_quoted_short(tmp_path, good):
    good["title"] = ["x" * 1000] * 1000
    msg = case_error(write(tmp_path, good))
    assert "title: Input should be a valid string" in msg and len(msg) < 400


def test_thousands_of_errors_are_cut(tmp_path, good):
    good["seams"]["1.1"]["segments"] = [1] * 5000
    msg = case_error(write(tmp_path, good))
    assert msg.count("\n") <= case_input.MAX_ERROR_LINES + 2 and "and 4980 more errors" in msg


# --- what the file is -----------------------------------------------------------------------

def test_a_binary_file(tmp_path):
    f = tmp_path / "binary.yaml"
    f.write_bytes(bytes(range(256)) * 4)
    assert "not a UTF-8 text file (byte 0x80 at offset 128; a binary file?)" in case_error(f)


def test_a_utf16_file(tmp_path):
    f = tmp_path / "utf16.yaml"
    f.write_bytes(CASE1.read_text().encode("utf-16"))
    assert "the case file is UTF-16 encoded; save it as UTF-8" in case_error(f)


@pytest.mark.parametrize("text", ["[" * 100_000 + "]" * 100_000, "a:\n" + "".join(" " * k + "a:\n" for k in range(1, 1000)),
                                  "title: " + "{a: " * 50_000 + "1" + "}" * 50_000])
def test_deep_nesting(tmp_path, text):
    f = tmp_path / "deep.yaml"
    f.write_text(text)
    out = run_forked(weldcpp.load_case, f, limit_s=60)
    assert out.kind == "raised" and out.error_type == "CaseError", out
    assert str(f) in out.message
    # Ours, or libyaml's own limit (1000 levels) where it is reached first while parsing.
    assert f"nesting deeper than {case_input.MAX_NESTING} levels" in out.message or \
        "exceeded maximum nesting depth" in out.message


def test_a_self_referencing_value(tmp_path, good):
    f = tmp_path / "loop.yaml"  # a list that contains itself, where a string is expected
    f.write_text("loop: &loop [*loop]\n" + yaml.safe_dump(good, sort_keys=False).replace(
        f"title: {good['title']}", "title: *loop", 1))
    out = run_forked(weldcpp.load_case, f, limit_s=60)
    assert out.kind == "raised" and out.error_type == "CaseError", out
    assert "title: Input should be a valid string" in out.message and "loop: unknown key" in out.message


def test_a_key_given_twice(tmp_path):
    f = tmp_path / "twice.yaml"  # YAML keeps the last value: a silently wrong base
    f.write_text(CASE1.read_text().replace("  A: {xyz_m: [0.5, -0.3, 0.0],", "  A: {xyz_m: [9, 9, 9], xyz_m: [0.5, -0.3, 0.0],", 1))
    assert "not valid YAML: key 'xyz_m' given twice in one mapping" in case_error(f)


def test_dates_and_long_integers_that_yaml_cannot_build(tmp_path):
    f = tmp_path / "date.yaml"
    f.write_text("id: case9\ntitle: 2001-02-30\n")
    assert "not valid YAML: ValueError" in case_error(f)
    f.write_text("id: " + "9" * 5000 + "\n")
    assert "not valid YAML: ValueError" in case_error(f)


@pytest.mark.parametrize("special, expect", [
    ("fifo", "it is a FIFO (named pipe), expected a regular file"),
    ("/dev/zero", "it is a character device, expected a regular file"),
    ("folder", "it is a folder, expected a regular file"),
])
def test_a_case_file_that_is_not_a_regular_file(tmp_path, special, expect):
    if special == "fifo":
        f = tmp_path / "pipe.yaml"
        os.mkfifo(f)
    elif special == "folder":
        f = tmp_path
    else:
        f = special
    out = run_forked(weldcpp.load_case, f, limit_s=60)  # a FIFO used to block forever
    assert out.kind == "raised" and out.error_type == "CaseError", out
    assert f"{f}: cannot read the case file: {expect}" in out.message


def test_a_case_file_too_large(tmp_path):
    f = tmp_path / "large.yaml"
    with open(f, "wb") as fh:  # sparse: no disk used
        fh.truncate(case_input.MAX_CASE_FILE_BYTES + 1)
    assert f"the case file is too large ({case_input.MAX_CASE_FILE_BYTES + 1} bytes" in case_error(f)


# --- path samples -----------------------------------------------------------------------

def test_a_tiny_max_step_is_refused_at_load(tmp_path, good):
    good["welding"]["max_step_m"] = 1e-9
    msg = case_error(write(tmp_path, good))
    assert "welding.max_step_m = 1e-09 m needs more than 200000 path samples (the cap; " in msg
    assert "seams.1.1:" in msg  # the first seam, with its length
    length = weldcpp.load_case(CASE4).seam("1.1").length
    assert f"seams.1.1: {length:.6g} m" in msg


def test_a_long_seam_is_refused_at_load(tmp_path, good):
    # The longest line inside the 1000 m bounds, 2828 m, at a 1 mm step: 2.8 million samples.
    good["welding"]["max_step_m"] = 0.001
    good["seams"] = {"long": {"segments": [{"kind": "line", "start_m": [-1000, -1000, 0], "end_m": [1000, 1000, 0],
                                             "n1": [0, 0, 1], "n2": [1, -1, 0]}]}}
    msg = case_error(write(tmp_path, good))
    assert f"seams.long: {math.hypot(2000, 2000):.6g} m at welding.max_step_m = 0.001 m needs more than" in msg


def test_a_tiny_max_rotation_is_refused_at_load(tmp_path, good):
    # Was: max_rotation_deg = 1e-5 passed the load and failed at evaluate with a
    # PathTooLongError naming neither the case file nor welding.max_rotation_deg.
    # Hand count: seam 1.1 is one 90 deg arc of radius 0.15 m, its normals turning with it:
    # the torch turns 90 deg, ceil(90 / 1e-5) = 9,000,000 steps (the 0.2356 m at 2 mm need
    # only 118), so 9,000,001 samples, and one more for the step a hair above the limit
    # that the 1e-9 safety factor turns into a whole step (weldcpp.path._SAFE).
    good["welding"]["max_rotation_deg"] = 1e-5
    file = write(tmp_path, good)
    assert case_error(file) == (f"{file}: seams.1.1: 9000002 path samples ({0.15 * math.pi / 2:.6g} m at "
                                "welding.max_step_m = 0.002 m, 90 deg of torch rotation at welding.max_rotation_deg "
                                "= 1e-05) exceed the cap of 200000 (about 42 GB to evaluate, 4.7 kB a sample); raise "
                                "welding.max_rotation_deg or split the seam")
    good["welding"]["max_rotation_deg"] = 1e-3  # 90,002 samples: under the cap, and that many
    case = weldcpp.load_case(write(tmp_path, good))
    assert len(case.path("1.1")) == 90_002


def test_a_path_override_of_max_rotation_names_it():
    case = weldcpp.load_case(CASE4)
    with pytest.raises(PathTooLongError, match=r"^seam 1.1: 9000002 path samples \(0.235619 m at max_step_m = 0.002 m, "
                                               r"90 deg of torch rotation at max_rotation_deg = 1e-05\) exceed the cap "
                                               r"of 200000 \(about 42 GB to evaluate, 4.7 kB a sample\); raise max_rotation_deg or "
                                               r"split the seam$"):
        case.path("1.1", max_rotation_deg=1e-5)


def test_the_exact_sample_count_is_checked_before_allocating():
    seam = Seam("straight", (Line(np.zeros(3), np.array([10.0, 0, 0]), np.array([0, 0, 1.0]),
                                  np.array([0, 1.0, 0])),))
    step = 10.0 / (MAX_PATH_SAMPLES + 10.5)  # hand count: ceil(10 / step) + 1 = cap + 12
    params = WeldParams(max_step_m=step)
    out = run_forked(sample_path, seam, params, limit_s=60, memory_bytes=100 * 2**20)
    assert out.kind == "raised" and out.error_type == "PathTooLongError", out
    assert f"seam straight: {MAX_PATH_SAMPLES + 12} path samples (10 m at max_step_m = {step:g} m" in out.message
    assert "raise max_step_m or split the seam" in out.message
    # Far under the cap: ceil(10 / 0.003) + 1 = 3335 samples, allocated.
    assert len(sample_path(seam, WeldParams(max_step_m=0.003))) == 3335
    with pytest.raises(PathTooLongError):  # a step so small that the ratio is infinite
        sample_path(seam, WeldParams(max_step_m=5e-324))


def test_a_path_override_of_max_step_is_capped():
    case = weldcpp.load_case(CASE1)
    with pytest.raises(PathTooLongError, match=r"exceed the cap of 200000 \(about 5,640 GB to evaluate, "
                                               r"4.7 kB a sample\); raise max_step_m"):
        case.path(case.seams[0], max_step_m=1e-9)


# --- mesh files ---------------------------------------------------------------------------

@pytest.mark.parametrize("special, expect", [
    ("fifo", "it is a FIFO (named pipe), expected a regular file"),
    ("/dev/zero", "is a system pseudo-file (/dev/zero); expected a mesh file"),
    ("/proc/self/status", "is a system pseudo-file"),
    ("folder", "it is a folder, expected a regular file"),
    ("empty", "is empty"),
    ("sparse", f"is too large ({case_input.MAX_MESH_BYTES + 1} bytes; at most {case_input.MAX_MESH_BYTES})"),
])
def test_a_mesh_path_must_be_a_regular_file(tmp_path, good, special, expect):
    if special == "fifo":
        target = tmp_path / "tube.stl"
        os.mkfifo(target)
    elif special == "folder":
        target = tmp_path
    elif special in ("empty", "sparse"):
        target = tmp_path / "tube.stl"
        with open(target, "wb") as fh:
            fh.truncate(0 if special == "empty" else case_input.MAX_MESH_BYTES + 1)
    else:
        target = special
    good["scene"]["tube"]["path"] = str(target)
    f = write(tmp_path, good)
    out = run_forked(weldcpp.load_case, f, limit_s=60)  # a FIFO used to block forever
    assert out.kind == "raised" and out.error_type == "CaseError", out
    assert f"{f}: scene.tube.path: mesh file" in out.message and expect in out.message


def test_an_unreadable_mesh_names_the_case_file_and_field(tmp_path, good):
    bad = tmp_path / "tube.stl"
    bad.write_bytes(b"solid nothing\nthis is not an STL file\n" * 10)
    good["scene"]["tube"]["path"] = str(bad)
    f = write(tmp_path, good)
    case = weldcpp.load_case(f)  # a regular file of a sane size: read when the scene is built
    with pytest.raises(CaseError) as info:
        case.scene()
    assert str(info.value).startswith(f"{f}: scene.tube.path: ") and str(bad) in str(info.value)
    from weldcpp.plot import draw_case

    with pytest.raises(CaseError, match=r"scene\.tube\.path: cannot read mesh file"):
        draw_case(case, tmp_path / "picture.png")


def test_a_nul_byte_in_a_mesh_path(tmp_path, good):
    good["scene"]["tube"]["path"] = "tube\0.stl"
    assert "scene.tube.path: expected a mesh file path, got 'tube\\x00.stl'" in case_error(write(tmp_path, good))


def test_a_key_that_is_not_a_string(tmp_path, good):
    good[0] = good.pop("picture")  # YAML reads an unquoted 0: as a number
    assert "(top level): key 0 is not a string (quote it)" in case_error(write(tmp_path, good))
