"""Issue 30: property tests of check_seam's files with hypothesis: the scene JSON and the
path CSV, each mutated structurally (values, keys, rows and cells replaced by hostile ones,
nesting, duplicate keys) and byte by byte (bytes inserted, deleted, flipped), each run
through check_seam (tests/controller_files.py; scripts/asan.sh points it at the sanitized
build) with a time limit. Properties:

- no crash, no hang: exit 0, 1 or 2, within the limit;
- exit 2 gives one line, that starts with "check_seam: " and the mutated file's name,
  holds no control character and is at most ~1 KB; exit 0 or 1 prints nothing on stderr;
- a path file is refused exactly when an independent reader of docs/file_formats.md's
  rules (below) refuses it, and at the line it names.

A fixed seed (derandomize); WELDCPP_HYPOTHESIS_EXAMPLES sets the number of examples of each
test (default 1000)."""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
from pathlib import Path

import pytest
from controller_files import HEADER, MESH, check_seam_binary, path_lines, run, scene
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

EXAMPLES = int(os.environ.get("WELDCPP_HYPOTHESIS_EXAMPLES", "1000"))
LIMIT_S = 60.0  # per example: a hang guard (a run takes tens of milliseconds)
SETTINGS = settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None, print_blob=True,
                    suppress_health_check=list(HealthCheck))
CONTROL = re.compile("[\x00-\x09\x0b-\x1f\x7f-\x9f\u200e\u200f\u202a-\u202e\u2066-\u2069]")


@pytest.fixture(scope="module")
def check_seam(request):
    return check_seam_binary(request)


@pytest.fixture(scope="module")
def folder():
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "scene.json").write_text(json.dumps(scene()))
        (tmp / "path.csv").write_text("\n".join(path_lines()) + "\n")
        yield tmp


def outcome(check_seam, folder, scene_file, path_file, name):
    r = run(check_seam, scene_file, path_file, folder / "out.csv", timeout=LIMIT_S)
    assert r.returncode in (0, 1, 2), f"exit {r.returncode} (a signal or an abort): {r.stderr[-600:]!r}"
    err = r.stderr.decode("utf-8", "strict")  # a message is valid UTF-8 (bad bytes escaped)
    if r.returncode != 2:
        assert err == "", err
        return r.returncode, ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    line = err[:-1]
    assert line.startswith("check_seam: " + str(folder / name)), line
    assert not CONTROL.search(line), repr(line)
    assert len(line) < 1200, line[:300]
    return 2, line


# --- the scene: structural ------------------------------------------------------------------

def _paths(node, prefix=()):
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        yield prefix + (k,)
        yield from _paths(v, prefix + (k,))


SCENE_PATHS = list(_paths(scene()))
special_numbers = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 1e300, 5e-324, 0.0, -0.0, 1e6,
                                   1e6 + 1, -1.0, 2**32 + 1, 2**64, -(2**63), 1024, 1025, 360.0, 1e-7])
texts = st.one_of(st.text(max_size=12), st.sampled_from(["", "box", "mesh", "floor", "weld_tip", "x" * 20_000,
                                                         "\x1b[2J", "a\x00b", "\u202e", "/dev/zero", "/tmp",
                                                         "../../etc/passwd", str(MESH), "/etc/hostname"]))
leaves = st.one_of(special_numbers, st.floats(allow_nan=True, allow_infinity=True), st.integers(), st.booleans(),
                   st.none(), texts)
hostile = st.recursive(leaves, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(texts, inner, max_size=3)), max_leaves=8)


def nested(depth: int, list_: bool) -> str:
    return ("[" * depth + "]" * depth) if list_ else ('{"k":' * depth + "0" + "}" * depth)


@st.composite
def scene_mutations(draw):
    """The scene's JSON text after 1-3 mutations, and what it must give ("deep": refused as
    too deep; "refused": exit 2; None: any of 0, 1, 2)."""
    doc = scene()
    expect = None
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(SCENE_PATHS))
        parent = doc
        try:
            for k in path[:-1]:
                parent = parent[k]
            parent[path[-1]]
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed it
        if not isinstance(parent, (dict, list)):
            continue  # replaced by a string, say
        action = draw(st.sampled_from(["replace", "delete", "rename", "add", "deep"]))
        key = path[-1]
        if action == "replace":
            parent[key] = draw(hostile)
        elif action == "delete":
            del parent[key]
        elif action == "rename" and isinstance(parent, dict):
            parent[draw(texts)] = parent.pop(key)
        elif action == "add" and isinstance(parent, dict):
            parent[draw(texts)] = draw(hostile)
        elif action == "deep":
            parent[key] = "@DEEP@"
    text = json.dumps(doc)  # NaN and Infinity: not JSON, refused where they come first
    plain = "NaN" not in text and "Infinity" not in text
    if "@DEEP@" in text:
        depth = draw(st.sampled_from([1, 2, 20, 29, 33, 200, 100_000]))
        text = text.replace('"@DEEP@"', nested(depth, draw(st.booleans())), 1).replace('"@DEEP@"', "0")
        expect = "deep" if depth >= 33 and plain else None
    if draw(st.integers(0, 4)) == 0 and '"margin_m": ' in text:  # a key given twice, as text
        text = text.replace('"margin_m": ', '"margin_m": 0.5, "margin_m": ', 1)
        expect = "refused"  # for the duplicate, or an earlier error
    return text, expect


@SETTINGS
@given(mutation=scene_mutations())
def test_scene_structural(check_seam, folder, mutation):
    text, expect = mutation
    (folder / "bad.json").write_text(text)
    code, line = outcome(check_seam, folder, folder / "bad.json", folder / "path.csv", "bad.json")
    if expect == "deep":
        assert code == 2 and "nested deeper than 32 levels" in line, line
    elif expect == "refused":
        assert code == 2, "a duplicate key was accepted"


# --- byte-level, both files ------------------------------------------------------------------

SPECIAL_BYTES = [b"\x00", b"\x1b", b"\xff", b"\xc3", b"{", b"[", b"]", b'"', b",", b"\n", b"\r", b"\\", b"-",
                 b"e", b"0x", b"1e400", b"\xe2\x80\xae", b"\xef\xbb\xbf"]


@st.composite
def byte_mutations(draw, original: bytes):
    data = bytearray(original)
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(data)))
        what = draw(st.sampled_from(["insert", "delete", "flip", "truncate"]))
        if what == "insert":
            data[at:at] = draw(st.one_of(st.sampled_from(SPECIAL_BYTES), st.binary(min_size=1, max_size=6)))
        elif what == "delete":
            del data[at:at + draw(st.integers(1, 40))]
        elif what == "flip" and at < len(data):
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif what == "truncate":
            del data[at:]
    return bytes(data)


SCENE_TEXT = json.dumps(scene(), indent=1).encode()
PATH_TEXT = ("\n".join(path_lines()) + "\n").encode()


@SETTINGS
@given(data=byte_mutations(SCENE_TEXT))
def test_scene_bytes(check_seam, folder, data):
    (folder / "bad.json").write_bytes(data)
    outcome(check_seam, folder, folder / "bad.json", folder / "path.csv", "bad.json")


# --- the path: an independent reader of the documented rules --------------------------------

DECIMAL = re.compile(r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?")


def first_bad_line(lines: list[str]) -> int | None:
    """The line (from 1) where docs/file_formats.md's rules first fail, or None: the exact
    header; then rows of exactly 8 plain decimals within double's range (blank lines
    skipped), positions within 1e6 m, a unit quaternion (1e-6), times increasing by at
    least 1e-9 s; at least one row; at most 4096 bytes a line."""
    if not lines or lines[0] != HEADER:
        return 1
    previous, rows = None, 0
    for number, line in enumerate(lines[1:], start=2):
        if len(line.encode()) > 4096:
            return number
        if line == "":
            continue
        cells = line.split(",")
        if len(cells) != 8 or not all(DECIMAL.fullmatch(c) for c in cells):
            return number
        v = [float(c) for c in cells]
        if not all(math.isfinite(x) for x in v) or any(abs(x) > 1e6 for x in v[1:4]):
            return number
        if previous is not None and not v[0] - previous >= 1e-9:
            return number
        if not abs(math.sqrt(sum(x * x for x in v[4:])) - 1.0) <= 1e-6:
            return number
        previous, rows = v[0], rows + 1
    return None if rows else 0  # 0: "no sample after the header" (no line)


cells = st.one_of(st.sampled_from(["", " ", "0x1p-3", "nan", "inf", "-Infinity", "1e400", "-1e400", "1e-400", "+1",
                                   ".5", "1.", "1e", "--1", "1,5", "1e+3", "9" * 400, "\u0661", "\x1b[31m", "1\x00",
                                   "0.45", "1e6", "1000001", "-0", "1E-9", "0.1", "1"]),
                  st.floats(allow_nan=False, allow_infinity=False).map(repr), st.text(max_size=6))


@st.composite
def path_mutations(draw):
    lines = path_lines()
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.integers(0, len(lines) - 1)) if lines else 0
        what = draw(st.sampled_from(["cell", "cell", "add cell", "drop cell", "trailing comma", "swap", "duplicate",
                                     "blank", "delete", "header", "long", "crlf", "time"]))
        if not lines:
            break
        row = lines[at].split(",")
        k = draw(st.integers(0, len(row) - 1))
        if what == "cell":
            row[k] = draw(cells)
        elif what == "add cell":
            row.insert(k, draw(cells))
        elif what == "drop cell":
            del row[k]
        elif what == "trailing comma":
            row.append("")
        elif what == "swap" and at + 1 < len(lines):
            lines[at], lines[at + 1] = lines[at + 1], lines[at]
            continue
        elif what == "duplicate":
            lines.insert(at, lines[at])
            continue
        elif what == "blank":
            lines.insert(at, "")
            continue
        elif what == "delete":
            del lines[at]
            continue
        elif what == "header":
            lines[0] = draw(st.sampled_from(["", "t,x,y,z,qx,qy,qz", "\ufefft,x,y,z,qx,qy,qz,qw", "T,X,Y,Z,QX,QY,QZ,QW",
                                             "\x1b[2Jt", HEADER + ","]))
            continue
        elif what == "long":
            row[k] += draw(st.sampled_from(["0" * 5000, "0" * 4000]))
        elif what == "crlf":
            row[-1] += "\r"
        elif what == "time" and at > 0 and DECIMAL.fullmatch(row[0]):
            row[0] = draw(st.sampled_from([row[0], "0", "-1", "1e300", repr(float(row[0]) + 1e-10)]))
        lines[at] = ",".join(row)
    return lines


@SETTINGS
@given(lines=path_mutations())
def test_path_structural(check_seam, folder, lines):
    (folder / "bad.csv").write_text("\n".join(lines) + "\n")
    code, line = outcome(check_seam, folder, folder / "scene.json", folder / "bad.csv", "bad.csv")
    # The oracle reads the lines as written (with a "\r" kept: check_seam strips one, which
    # the oracle does too).
    bad = first_bad_line([x.removesuffix("\r") for x in lines])
    if bad is None:
        assert code in (0, 1), line
    else:
        assert code == 2, f"accepted, but line {bad} breaks the rules"
        if bad:
            assert line.startswith(f"check_seam: {folder / 'bad.csv'}:{bad}: "), (bad, line)


@SETTINGS
@given(data=byte_mutations(PATH_TEXT))
def test_path_bytes(check_seam, folder, data):
    (folder / "bad.csv").write_bytes(data)
    code, line = outcome(check_seam, folder, folder / "scene.json", folder / "bad.csv", "bad.csv")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:  # in the header or a cell, neither of which it can then be
        assert code == 2, "a byte that is not UTF-8 was accepted"
        return
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    bad = first_bad_line([x.removesuffix("\r") for x in lines])
    assert (code == 2) == (bad is not None), (bad, line)
