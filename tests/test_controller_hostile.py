"""Issue 30: each hostile-input defect of check_seam's files (weldcpp::read_scene_file,
read_path_file) as a regression test, through the program a controller runs: the exit
code (2: bad input) and the one line on stderr, naming the file and the line or field.
Expected messages are written from the issue's rules, not copied from the code's output."""

from __future__ import annotations

import json
import re

import pytest
from controller_files import check_seam_binary, path_lines, run, scene


@pytest.fixture(scope="module")
def check_seam(request):
    return check_seam_binary(request)


@pytest.fixture
def good(tmp_path):
    s, p = tmp_path / "scene.json", tmp_path / "path.csv"
    s.write_text(json.dumps(scene(), indent=1))
    p.write_text("\n".join(path_lines()) + "\n")
    return s, p


def one_line(r, pattern):
    err = r.stderr.decode("utf-8", "backslashreplace")
    assert r.returncode == 2, (r.returncode, err)
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert re.search(pattern, err), err
    return err


def bad_scene(check_seam, tmp_path, good, text, *options):
    f = tmp_path / "bad.json"
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    return run(check_seam, f, good[1], tmp_path / "o.csv", *options)


def bad_path(check_seam, tmp_path, good, lines, *options):
    f = tmp_path / "bad.csv"
    f.write_bytes(lines if isinstance(lines, bytes) else ("\n".join(lines) + "\n").encode())
    return run(check_seam, good[0], f, tmp_path / "o.csv", *options)


def test_the_good_files_check(check_seam, tmp_path, good):
    r = run(check_seam, *good, tmp_path / "o.csv")
    assert r.returncode in (0, 1) and r.stderr == b"", r.stderr
    assert len(r.stdout.decode().splitlines()) >= 1


# --- nesting: was SIGSEGV -----------------------------------------------------------------

def test_a_400_kb_scene_with_a_deep_array_in_one_field_is_refused(check_seam, tmp_path, good):
    # Was: SIGSEGV (exit -11): the error message serialised the 200,000-deep value recursively.
    text = json.dumps(scene()).replace('"size_m": [2.0, 2.0, 0.02]', '"size_m": ' + "[" * 200_000 + "]" * 200_000)
    assert 400_000 < len(text) < 410_000
    err = one_line(bad_scene(check_seam, tmp_path, good, text),
                   r"^check_seam: \S*bad\.json:1: objects\[0\]\.size_m(\[0\])+: nested deeper than 32 levels$")
    assert len(err) < 300


@pytest.mark.parametrize("text, field", [("[" * 100_000 + "]" * 100_000, r"(\[0\])+"),
                                         ("[" * 300_000, r"(\[0\])+"),
                                         ('{"a":' * 50_000 + "1" + "}" * 50_000, r"a(\.a)+")])
def test_deep_documents_are_refused_at_the_limit(check_seam, tmp_path, good, text, field):
    one_line(bad_scene(check_seam, tmp_path, good, text), rf"bad\.json:1: {field}: nested deeper than 32 levels")


def test_a_long_value_is_described_not_echoed(check_seam, tmp_path, good):
    s = scene()
    s["format"] = "x" * 100_000
    err = one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
                   r"bad\.json: format: expected \"weldcpp-scene/1\", got \"x{40}\.\.\. \(100000 bytes\)\"$")
    s = scene()
    s["objects"][0]["size_m"] = list(range(100_000))
    err = one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
                   r"bad\.json: objects\[0\]\.size_m: expected 3 numbers, got a list of 100000 values$")
    assert len(err) < 300


# --- strict JSON --------------------------------------------------------------------------

def test_a_duplicate_key_is_refused_with_its_line(check_seam, tmp_path, good):
    # Was: accepted, the last value winning (margin 0.01 here, after 0.5).
    text = json.dumps(scene(), indent=1).replace('"margin_m": 0.01', '"margin_m": 0.5,\n  "margin_m": 0.01')
    line = 1 + text[:text.index('"margin_m": 0.01')].count("\n")
    one_line(bad_scene(check_seam, tmp_path, good, text), rf"bad\.json:{line}: check\.margin_m: a second key 'margin_m'$")
    s = json.dumps(scene()).replace('"name": "plate"', '"name": "plate", "name": "plate2"')
    one_line(bad_scene(check_seam, tmp_path, good, s), r"bad\.json:1: objects\[1\]\.name: a second key 'name'$")


def test_a_number_beyond_double_names_its_field(check_seam, tmp_path, good):
    # Was: "check_seam: [json.exception.out_of_range.406] number overflow parsing '1e400'" (no file).
    text = json.dumps(scene(), indent=1).replace('"margin_m": 0.01', '"margin_m": 1e400')
    line = 1 + text[:text.index("1e400")].count("\n")
    one_line(bad_scene(check_seam, tmp_path, good, text),
             rf"^check_seam: \S*bad\.json:{line}: check\.margin_m: number overflow parsing '1e400'$")


def test_threads_beyond_32_bits_are_refused_not_wrapped(check_seam, tmp_path, good):
    # Was: accepted as 1 thread (get<unsigned>() of 2^32 + 1).
    text = json.dumps(scene()).replace('"threads": 1', '"threads": 4294967297')
    one_line(bad_scene(check_seam, tmp_path, good, text),
             r"bad\.json: check\.threads: expected a whole number in \[0, 1024\] .*got 4294967297$")


def test_control_characters_in_the_scene_are_escaped(check_seam, tmp_path, good):
    # Was: echoed raw (a terminal obeys "\x1b]0;...\x07": it retitles the window, say).
    s = scene()
    s["robot"]["mount"] = "\x1b]0;pwned\x07"
    err = one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
                   r"bad\.json: robot\.mount: no object named '\\x1b\]0;pwned\\x07'$")
    assert "\x1b" not in err and "\x07" not in err
    s = scene()
    s["objects"][2]["\x1b[2J\u202e"] = 1
    err = one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
                   r"bad\.json: objects\[2\]\.\\x1b\[2J\\u202e: unknown key$")
    assert "\x1b" not in err and "\u202e" not in err


# --- every message names the file ---------------------------------------------------------

def test_a_far_base_names_the_file_and_field(check_seam, tmp_path, good):
    # Was: "base_pose: expected a translation within 1e+06 m, got 1e+300" (no file).
    s = scene()
    s["robot"]["base"]["xyz_m"] = [0.0, 1e300, 0.0]
    one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
             r"^check_seam: \S*bad\.json: robot\.base\.xyz_m\[1\]: expected a coordinate within 1e\+06 m, got 1e\+300$")


def test_a_folder_given_as_a_file_is_named(check_seam, tmp_path, good):
    # Was: "basic_filebuf::underflow error reading the file: Is a directory" (scene) and
    # "/tmp:1: empty file" (path).
    folder = tmp_path / "a_folder"
    folder.mkdir()
    r = run(check_seam, folder, good[1], tmp_path / "o.csv")
    one_line(r, rf"^check_seam: {re.escape(str(folder))}: the scene file is not a regular file")
    r = run(check_seam, good[0], folder, tmp_path / "o.csv")
    one_line(r, rf"^check_seam: {re.escape(str(folder))}: the path file is not a regular file")


def test_an_endless_path_file_is_refused_at_once(check_seam, tmp_path, good):
    # Was: a hang, reading /dev/zero's one endless line into memory.
    one_line(run(check_seam, good[0], "/dev/zero", tmp_path / "o.csv", timeout=30),
             r"^check_seam: /dev/zero: the path file is not a regular file")


# --- strict CSV ---------------------------------------------------------------------------

def with_cell(line: str, k: int, value: str) -> str:
    cells = line.split(",")
    cells[k] = value
    return ",".join(cells)


@pytest.mark.parametrize("row, pattern", [
    # Each was accepted before: strtod skips blanks and reads hex, a NUL ended the string.
    (lambda r: r + ",", r"bad\.csv:4: expected 8 values \(t,x,y,z,qx,qy,qz,qw\), got a trailing comma$"),
    (lambda r: with_cell(r, 1, "0x1p-3"), r"bad\.csv:4: x: not a number: '0x1p-3'"),
    (lambda r: with_cell(r, 2, " 0.05"), r"bad\.csv:4: y: not a number: ' 0\.05'"),
    (lambda r: with_cell(r, 3, "0.2 "), r"bad\.csv:4: z: not a number: '0\.2 '"),
    (lambda r: with_cell(r, 1, "\r0.45"), r"bad\.csv:4: x: not a number: '\\x0d0\.45'"),
    (lambda r: r + "\0", r"bad\.csv:4: qw: not a number: '0\.0\\x00'"),
    (lambda r: with_cell(r, 4, ""), r"bad\.csv:4: qx: empty$"),
    (lambda r: with_cell(r, 0, "-infinity"), r"bad\.csv:4: t: not a finite number: '-infinity'"),
    (lambda r: with_cell(r, 1, "1e400"), r"bad\.csv:4: x: out of double's range: '1e400'$"),
], ids=["trailing comma", "hex", "blank before", "blank after", "CR", "NUL", "empty", "infinity", "overflow"])
def test_strict_path_rows(check_seam, tmp_path, good, row, pattern):
    lines = path_lines()
    lines[3] = row(lines[3])
    one_line(bad_path(check_seam, tmp_path, good, lines), pattern)


def test_a_far_path_position_names_the_file_and_line(check_seam, tmp_path, good):
    # Was: "poses[2]: expected a translation within 1e+06 m, got 1e+300" (no file, no line).
    lines = path_lines()
    lines[3] = with_cell(lines[3], 1, "1e300")
    one_line(bad_path(check_seam, tmp_path, good, lines),
             r"^check_seam: \S*bad\.csv:4: x: expected a coordinate within 1e\+06 m, got 1e\+300$")


def test_a_header_with_terminal_escapes_is_escaped(check_seam, tmp_path, good):
    # Was: the header echoed raw ("\x1b[2J" clears the controller's terminal).
    err = one_line(bad_path(check_seam, tmp_path, good, ["\x1b[2J\x1b[31mt,x\x07"] + path_lines()[1:]),
                   r"bad\.csv:1: expected the header t,x,y,z,qx,qy,qz,qw, got '\\x1b\[2J\\x1b\[31mt,x\\x07'$")
    assert "\x1b" not in err and "\x07" not in err


def test_the_row_cap_names_the_line_and_how_to_raise_it(check_seam, tmp_path, good):
    # Was: no cap (10^7 rows: std::bad_alloc after 26 s at 2.6 GB, no file named).
    lines = path_lines(11)
    one_line(bad_path(check_seam, tmp_path, good, lines, "--max-path-rows", "10"),
             r"bad\.csv:12: more than 10 rows \(raise it with check_seam --max-path-rows N or "
             r"FileLimits::max_path_rows\)$")
    r = bad_path(check_seam, tmp_path, good, lines, "--max-path-rows", "11")
    assert r.returncode in (0, 1), r.stderr


def test_the_line_cap_names_the_line_and_how_to_raise_it(check_seam, tmp_path, good):
    # Was: a line of any length read whole (50 MB, or an endless one).
    lines = path_lines()
    lines[5] = lines[5] + "x" * 5000
    one_line(bad_path(check_seam, tmp_path, good, lines),
             r"bad\.csv:6: a line longer than 4096 bytes \(raise it with check_seam --max-line-bytes N or "
             r"FileLimits::max_line_bytes\)$")
    one_line(bad_path(check_seam, tmp_path, good, lines, "--max-line-bytes", "8000"),
             r"bad\.csv:6: qw: not a number: '0\.0x{37}\.\.\. \(5003 bytes\)'")  # read whole, then refused
    one_line(bad_path(check_seam, tmp_path, good, b"t" * 10_000_000),
             r"bad\.csv:1: a line longer than 4096 bytes")


def test_the_scene_cap_says_how_to_raise_it(check_seam, tmp_path, good):
    text = json.dumps(scene())
    one_line(bad_scene(check_seam, tmp_path, good, text, "--max-scene-bytes", "100"),
             r"bad\.json: the scene file is larger than 100 bytes \(raise it with check_seam --max-scene-bytes N or "
             r"FileLimits::max_scene_bytes\)$")
    r = bad_scene(check_seam, tmp_path, good, text, "--max-scene-bytes", str(len(text)))
    assert r.returncode in (0, 1), r.stderr


@pytest.mark.parametrize("argv, pattern", [(["--repeat", "abc"], r"^check_seam: --repeat: expected a whole number"),
                                           (["--max-path-rows", "0"], r"^check_seam: --max-path-rows: expected a whole"),
                                           (["--no-such"], r"^check_seam: an unknown option \(usage: check_seam ")])
def test_bad_options_give_one_line(check_seam, tmp_path, good, argv, pattern):
    # Was: --repeat abc read as 0 by atoi, silently.
    one_line(run(check_seam, *good, tmp_path / "o.csv", *argv), pattern)


def test_an_object_found_among_100000(check_seam, tmp_path, good):
    # Loading was quadratic (100,000 objects: 95 s; benchmarks/bench_scene_load.txt has the
    # times, no test here is timed). What the name index must keep: the mount found when it
    # is the last object, and a second object of a name refused at the end.
    s = scene()
    s["objects"] = [{"name": f"s{i}", "kind": "sphere", "radius_m": 0.01, "pose": {"xyz_m": [50.0, 50.0, 0.01 * i]}}
                    for i in range(100_000)] + s["objects"]
    r = bad_scene(check_seam, tmp_path, good, json.dumps(s))
    assert r.returncode in (0, 1), r.stderr
    s["objects"].append({"name": "s99999", "kind": "sphere", "radius_m": 0.01, "pose": {"xyz_m": [0, 0, 0]}})
    one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
             r"bad\.json: objects\[100005\]\.name: a second object named 's99999'$")


def test_a_nul_in_a_mesh_path_is_refused(check_seam, tmp_path, good):
    # Was: the path cut at the NUL, so another file was read ("robot.urdf\0.stl" read the URDF).
    s = scene()
    s["objects"][4]["path"] = str(good[0]) + "\0.stl"
    one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)), r"bad\.json: objects\[4\]\.path: contains a NUL")


def test_an_unknown_tool_names_the_scene_field_escaped(check_seam, tmp_path, good):
    # Was: "ur_like.urdf: unknown tool frame '<ESC>[2Jx'; ...", raw, naming the URDF only.
    s = scene()
    s["robot"]["tool"] = "\x1b[2Jx"
    err = one_line(bad_scene(check_seam, tmp_path, good, json.dumps(s)),
                   r"bad\.json: robot\.tool: \S+ur_like\.urdf: unknown tool frame '\\x1b\[2Jx'; the links are: ")
    assert "\x1b" not in err


def test_a_value_below_the_smallest_subnormal_reads_as_zero(check_seam, tmp_path, good):
    # A plain decimal (Python and strtod read 1e-400 as 0): accepted, unlike 1e400.
    lines = path_lines()
    lines[3] = with_cell(lines[3], 5, "1e-400")
    r = bad_path(check_seam, tmp_path, good, lines)
    assert r.returncode in (0, 1), r.stderr
