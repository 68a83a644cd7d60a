"""Issue 16: property tests of the case schema with hypothesis. Random mutations of the
bundled case files (values replaced by hostile ones, keys deleted, renamed or added, bytes
inserted, deleted or flipped), each loaded in a forked child (tests/forked.py) with a time
limit, so that a crash or a hang fails the test instead of killing the runner. Properties:

- no crash, no hang;
- every error is a CaseError that names the file and the field (the section the mutation
  touched, or one that refers to it), in a message of bounded size;
- a case that loads holds only finite numbers, builds its collision scene and samples
  its first seam's path (or refuses it with an error naming max_step_m);

A fixed seed (derandomize); WELDCPP_HYPOTHESIS_EXAMPLES sets the number of examples of
the structural test (default 2000; the byte-level test runs a quarter of that)."""

from __future__ import annotations

import copy
import math
import os
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
import weldcpp
import yaml
from forked import run_forked
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from weldcpp import case_input

EXAMPLES = int(os.environ.get("WELDCPP_HYPOTHESIS_EXAMPLES", "2000"))
LIMIT_S = 60.0  # per example: a hang guard (a load takes milliseconds)
PROPERTY_SETTINGS = {"derandomize": True, "database": None, "deadline": None, "print_blob": True,
                     "suppress_health_check": list(HealthCheck)}


def _bundled_data() -> list[dict]:
    out = []
    for path in weldcpp.cases.bundled():
        data = yaml.safe_load(path.read_text())
        for obj in data["scene"].values():  # the copies are written elsewhere
            if obj.get("kind") == "mesh":
                obj["path"] = str(path.parent / obj["path"])
        out.append(data)
    return out


BUNDLED = _bundled_data()
# What each example starts from: the bundled data as a YAML dump and load gives it (keys
# sorted), deep-copied per example; copying it through PyYAML's pure-Python dumper and
# loader at each example took a fifth of the test's time (benchmarks/ci_test_times.txt).
START = [yaml.safe_load(yaml.safe_dump(data)) for data in BUNDLED]
# libyaml's dumper when PyYAML has it, five times faster than yaml.safe_dump: the same data (in
# a few examples another style, e.g. an empty key written plainly, not as "? ''").
DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
SECTIONS = ("id", "title", "scene", "bases", "seams", "welding", "criterion", "picture")
# A section's errors may name another that refers to it: a renamed scene object breaks the
# bases mounted on it and the seams' surfaces; welding.max_step_m caps each seam's samples
# (the error is at the seam, naming max_step_m).
# A section and those whose errors may name it instead: a changed parameter (issue 27) is
# found where an expression uses it, in the scene, the bases or the seams.
REFERRERS = {"scene": ("bases", "seams"), "welding": ("seams",), "parameters": ("scene", "bases", "seams")}


def _paths(node, prefix=()):
    """Every path into the tree below the root (dict keys and list indices)."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        yield prefix + (k,)
        yield from _paths(v, prefix + (k,))


def _get(node, path):
    for k in path:
        node = node[k]
    return node


special_floats = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 1e300, 5e-324, 1e-300, 0.0, -0.0,
                                  1e9, -1e9, 2e6, 360.0, 720.0, -1.0])
leaves = st.one_of(
    special_floats, st.floats(allow_nan=True, allow_infinity=True), st.integers(), st.integers(-10, 10),
    st.sampled_from([10**30, -(10**30), 2**63, True, False, None, "", "nan", ".inf", "1.5", "yes", "~"]),
    st.text(max_size=12), st.just("x" * 20_000), st.binary(max_size=8).map(lambda b: b.decode("latin-1")),
)
hostile = st.recursive(leaves, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(st.text(max_size=6), inner, max_size=3)),
                       max_leaves=8)


@st.composite
def mutated_cases(draw):
    data = copy.deepcopy(draw(st.sampled_from(START)))
    touched = []
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(data))
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, key = _get(data, path[:-1]), path[-1]
        op = draw(st.sampled_from(["replace", "replace", "replace", "scale", "delete", "rename", "add"]))
        if op == "replace":
            parent[key] = draw(hostile)
        elif op == "scale" and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = parent[key] * draw(st.sampled_from([1e6, 1e-9, -1, 0, 1e300, 3]))
        elif op == "scale" and isinstance(parent[key], list):
            parent[key] = parent[key] * draw(st.integers(0, 3))  # repeated or emptied
        elif op == "delete":
            del parent[key]
        elif op == "rename" and isinstance(parent, dict):
            new = draw(st.one_of(st.text(max_size=8), st.integers(), st.sampled_from(list(SECTIONS))))
            parent[new] = parent.pop(key)
            if len(path) == 1:  # a top-level key: the error may name the new one
                touched.append(str(new))
        elif op == "add" and isinstance(parent[key], dict):
            parent[key][draw(st.text(min_size=1, max_size=8))] = draw(hostile)
        else:
            parent[key] = draw(hostile)
        touched.append(str(path[0]))
    return data, touched


def _probe(file: Path) -> dict:
    """In the child: load, build the scene, sample the first seam; return what it found."""
    from weldcpp.path import PathTooLongError

    case = weldcpp.load_case(file)
    numbers = []

    def walk(x):
        if isinstance(x, bool):
            return
        if isinstance(x, (int, float)):
            numbers.append(float(x))
        elif isinstance(x, dict):
            for v in x.values():
                walk(v)
        elif isinstance(x, (list, tuple)):
            for v in x:
                walk(v)
    walk(case.spec.model_dump())
    poses = [b.pose for b in case.bases.values()] + [o.pose for o in case.scene_objects.values()]
    case.scene()
    try:
        n = len(case.path(case.seams[0]))
        path_error = ""
    except PathTooLongError as e:
        n, path_error = 0, str(e)
    return {"finite": all(math.isfinite(x) for x in numbers) and all(bool(np.isfinite(p).all()) for p in poses),
            "samples": n, "path_error": path_error}


def _check(out, file: Path, touched=None):
    assert out.kind in ("returned", "raised"), f"{out.kind}: {out.detail}"
    if out.kind == "returned":
        assert out.value["finite"], "a case with a non-finite number loaded"
        assert out.value["samples"] > 0 or "max_step_m" in out.value["path_error"]
        return
    assert out.error_type == "CaseError", f"{out.error_type}: {out.message}\n{out.detail}"
    msg = out.message
    assert str(file) in msg
    assert len(msg) <= case_input.MAX_MESSAGE_CHARS + len(str(file))
    if touched is not None:
        # The fields named: the first key of each location ("bases.A.xyz_m[0]: ..." -> bases),
        # on the message's first line after the file, or on each line of a list of errors.
        body = msg[len(str(file)) + 2:]
        lines = body.splitlines()
        locations = lines[1:] if lines[0] == "invalid case file:" else [lines[0]]
        named = {re.match(r"\s*([^.\[: ]*)", line).group(1) for line in locations}
        allowed = set(touched) | {r for t in touched for r in REFERRERS.get(t, ())}
        top_level = "expected a mapping" in body or "(top level)" in body
        assert named & allowed or top_level, f"names none of {sorted(allowed)}: {msg}"


@pytest.fixture(scope="module")
def folder():
    with tempfile.TemporaryDirectory(prefix="weldcpp-properties-") as d:
        # Each bundled case loaded once here, before the children are forked: they inherit
        # the imports (trimesh) and the meshes read for the seam checks (a cache keyed by
        # the resolved path and the scale), which each child read anew before, up to half a
        # second for cases 4 and 5. What a child then checks of its file is unchanged.
        for path in weldcpp.cases.bundled():
            _probe(path)
        yield Path(d)


@settings(max_examples=EXAMPLES, **PROPERTY_SETTINGS)
@given(mutated_cases())
def test_mutated_case_files(folder, mutated):
    data, touched = mutated
    file = folder / "mutated.yaml"
    file.write_text(yaml.dump(data, Dumper=DUMPER, sort_keys=False, allow_unicode=False))
    _check(run_forked(_probe, file, limit_s=LIMIT_S), file, touched)


@st.composite
def mutated_bytes(draw):
    text = draw(st.sampled_from([p.read_bytes() for p in weldcpp.cases.bundled()]))
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["insert", "delete", "flip", "duplicate", "truncate"]))
        if op == "insert":
            text = text[:i] + draw(st.one_of(st.binary(max_size=16), st.sampled_from(
                [b"\xff\xfe", b"\x00", b"&a [*a]", b"*a", b"[[[[[[", b": :", b"\t", b"!!python/object:os.system"]))) \
                + text[i:]
        elif op == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 200)):]
        elif op == "flip" and i < len(text):
            text = text[:i] + bytes([text[i] ^ draw(st.integers(1, 255))]) + text[i + 1:]
        elif op == "duplicate":
            text = text[:i] + text[i:i + draw(st.integers(1, 400))] * 2 + text[i:]
        else:
            text = text[:i]
    return text


@settings(max_examples=max(1, EXAMPLES // 4), **PROPERTY_SETTINGS)
@given(mutated_bytes())
def test_mutated_case_bytes(folder, text):
    file = folder / "bytes.yaml"
    # The bundled files name their meshes relative to cases/: copy the meshes' folder link.
    meshes = folder / "meshes"
    if not meshes.exists():
        meshes.symlink_to(weldcpp.cases.bundled()[0].parent / "meshes")
    file.write_bytes(text)
    _check(run_forked(_probe, file, limit_s=LIMIT_S), file)
