"""Issue 29: the bundled case 5 (the HEA 300 beam and its sniped stiffener) written to STEP
with weldcpp.cad.case_parts, its seams found on that B-rep, and the case rebuilt from what
`weldcpp seams` writes: the seams of the hand-written case file (docs/cases.md, case 5) are
found within 1e-6 m, none runs inside the snipes, and the rebuilt case's study gives the
same records."""

from __future__ import annotations

import json

import numpy as np
import pytest
import weldcpp
import yaml
from weldcpp import cli
from weldcpp.cad import case_parts, find_seams, read_step, write_step

CASE5 = next(p for p in weldcpp.cases.bundled() if p.name.startswith("case5"))
# cases/make_meshes.py's dimensions: the web's face, the flanges' inner faces, the snipes' legs.
WEB_X, BOTTOM_Z, TOP_Z, SNIPE, HALF_T = 0.00425, 0.014, 0.276, 0.035, 0.005


@pytest.fixture(scope="module")
def step_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("case5") / "case5.step"
    write_step(case_parts(weldcpp.cases.load_case(CASE5)), path)
    return path


@pytest.fixture(scope="module")
def candidates(step_file):
    return find_seams(read_step(step_file))


def _ends(seam):
    first, last = seam.segments[0], seam.segments[-1]
    return np.array([first.evaluate(0.0)[0][0], last.evaluate(last.length)[0][0]])


def _matching(candidates, hand):
    """The candidate with the hand seam's end points and normals (within 1e-6), or None."""
    (h,) = hand.segments
    for c in candidates:
        if len(c.seam.segments) != 1:
            continue
        (s,) = c.seam.segments
        if np.allclose(_ends(c.seam), _ends(hand), atol=1e-6) and np.allclose(s.n1, h.n1, atol=1e-6) \
                and np.allclose(s.n2, h.n2, atol=1e-6):
            return c
    return None


@pytest.mark.parametrize("name", ["1", "2", "3"])
def test_the_three_seams_of_the_case_file_are_found(candidates, name):
    hand = weldcpp.cases.load_case(CASE5).seam(name)
    found = _matching(candidates, hand)
    assert found is not None, f"seam {name} not among {[c.id for c in candidates]}"
    assert (found.base_part, found.edge_part) == ("beam", "stiffener")  # surfaces as the case file has them
    assert found.angle_deg == pytest.approx(90.0, abs=1e-6) and found.accessible


def test_what_else_is_found(candidates):
    # The mirror seams on the stiffener's -y face, and the beam's four edges on the floor;
    # nothing else (its 10 mm ends and snipe edges are shorter than the 0.02 m minimum).
    pairs = sorted((c.base_part, c.edge_part, round(c.length, 5)) for c in candidates)
    stiffener = [("beam", "stiffener", 0.11075)] * 4 + [("beam", "stiffener", 0.192)] * 2
    floor = [("floor", "beam", 0.3)] * 2 + [("floor", "beam", 2.0)] * 2
    assert pairs == sorted(stiffener + floor)


def _inside_a_snipe(p: np.ndarray) -> bool:
    """Strictly inside one of the two 45 deg cut-outs at the web (x, z triangles)."""
    if abs(p[1]) > HALF_T + 1e-6:
        return False
    dx = p[0] - WEB_X
    for dz in (p[2] - BOTTOM_Z, TOP_Z - p[2]):
        if dx > 1e-6 and dz > 1e-6 and dx + dz < SNIPE - 1e-6:
            return True
    return False


def test_no_seam_inside_the_snipes(step_file):
    everything = find_seams(read_step(step_file), min_length_m=0.0)  # the short corners too
    assert len(everything) > 10
    for c in everything:
        for seg in c.seam.segments:
            for p in seg.evaluate(np.linspace(0.0, seg.length, 21))[0]:
                assert not _inside_a_snipe(p), f"{c.id} runs inside a snipe at {p}"


def _records(study_dir):
    data = json.loads((study_dir / "study.json").read_text())
    return sorted(data["records"], key=lambda r: json.dumps(r, sort_keys=True))


def test_the_rebuilt_case_gives_the_same_study(step_file, candidates, tmp_path, capsys):
    case = weldcpp.cases.load_case(CASE5)
    ids = {}
    for name in ("1", "2", "3"):
        ids[name] = _matching(candidates, case.seam(name)).id
    out = tmp_path / "rebuilt" / "case5_cad.yaml"
    assert cli.main(["seams", str(step_file), "--out", str(out), "--pick", ",".join(ids.values()),
                     "--mount", "floor"]) == 0
    capsys.readouterr()
    written = yaml.safe_load(out.read_text())
    assert list(written["scene"]) == ["floor", "beam", "stiffener"]  # the STEP's product names
    bundled = yaml.safe_load(CASE5.read_text())
    # The case file as weldcpp seams wrote it, with the bundled case's bases, welding and
    # criterion (which no CAD holds) and its seams' names.
    rebuilt = dict(written, id=bundled["id"], bases=bundled["bases"], welding=bundled["welding"],
                   criterion=bundled["criterion"],
                   seams={name: written["seams"][ids[name]] for name in ("1", "2", "3")})
    out.write_text(yaml.safe_dump(rebuilt, sort_keys=False))
    dirs = []
    for which, path in (("bundled", CASE5), ("rebuilt", out)):
        d = tmp_path / f"study_{which}"
        assert cli.main(["study", str(path), "--robots", "puma_like", "ur_like", "--no-plots", "--quiet",
                         "--no-relaxed", "--out", str(d)]) == 0
        dirs.append(d)
    capsys.readouterr()
    a, b = (_records(d) for d in dirs)
    assert len(a) == len(b) > 100
    assert a == b
