"""``weldcpp view --seams WORKPIECE.step`` (issue 29): the picked seams' state and the case
file written of it (no server), the command line's errors, and the live viewer: one
clickable node per candidate, whose click and whose checkbox are the same state, and the
"write case file" button. The workpiece is built here with OCCT: a web standing on a plate
(a T-joint: two line seams along the web's foot) and a round bar standing on the plate (a
circle), so that the oracle for each seam is the hand geometry of its construction. Its
corners lie on whole tenths of a millimetre, so the case file's points (rounded to 1e-7 m,
docs/cad.md) are the candidates' own within 1e-9 m."""

from __future__ import annotations

import math
import urllib.request

import numpy as np
import pytest
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
from OCP.TopAbs import TopAbs_SOLID
from OCP.TopExp import TopExp_Explorer
from weldcpp import cad, cli
from weldcpp.cases import load_case
from weldcpp.viewer import colours
from weldcpp.viewer.seam_picks import SeamPicks, default_out

T, WEB_X, WEB_H = 0.01, (-0.25, 0.05), 0.1  # plate thickness, the web's ends along x, its height
WEB_T = 0.01
BAR_C, BAR_R = (0.18, 0.0), 0.03


def _solid(shape):
    return TopExp_Explorer(shape, TopAbs_SOLID).Current()


@pytest.fixture(scope="module")
def workpiece(tmp_path_factory):
    """(step file, parts, candidates): S1, S2 the web's two foot lines, S3 the bar's circle."""
    folder = tmp_path_factory.mktemp("workpiece")
    plate = BRepPrimAPI_MakeBox(gp_Pnt(-0.3, -0.15, 0.0), 0.6, 0.3, T).Shape()
    web = BRepPrimAPI_MakeBox(gp_Pnt(WEB_X[0], -WEB_T / 2, T), WEB_X[1] - WEB_X[0], WEB_T, WEB_H).Shape()
    bar = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(*BAR_C, T), gp_Dir(0, 0, 1)), BAR_R, 0.08).Shape()
    step = folder / "tee.step"
    cad.write_step([cad.Part("plate", _solid(plate)), cad.Part("web", _solid(web)), cad.Part("bar", _solid(bar))],
                   step)
    parts = cad.read_step(step)
    return step, parts, cad.find_seams(parts, min_length_m=0.02)


def ends(seam) -> list[np.ndarray]:
    """Each segment's start and end point, and its normals at the start."""
    out = []
    for s in seam.segments:
        p, _t, n1, n2 = s.evaluate([0.0, s.length])
        out += [p[0], p[1], n1[0], n2[0]]
    return out


def test_the_workpiece_has_the_seams_of_its_construction(workpiece):
    """The oracle the other tests lean on: two lines along the web's foot, one circle round
    the bar's, all at 90 deg (hand geometry)."""
    _step, _parts, found = workpiece
    assert [(c.id, c.base_part, c.edge_part, c.kind) for c in found] == [
        ("S1", "plate", "web", "line"), ("S2", "plate", "web", "line"), ("S3", "plate", "bar", "circle")]
    for c in found[:2]:
        a, b = (s for s in ends(c.seam)[:2])
        assert sorted([a[0], b[0]]) == pytest.approx(WEB_X, abs=1e-9)
        assert abs(a[1]) == pytest.approx(WEB_T / 2, abs=1e-9) and a[1] == pytest.approx(b[1], abs=1e-12)
        assert a[2] == pytest.approx(T, abs=1e-9) and b[2] == pytest.approx(T, abs=1e-9)
    assert found[2].length == pytest.approx(2 * math.pi * BAR_R, abs=1e-9)
    assert all(c.angle_deg == pytest.approx(90.0, abs=1e-6) and c.accessible for c in found)


# --- the state, without viser -------------------------------------------------------------


def test_toggle_twice_is_off_and_unknown_ids_are_refused(workpiece, tmp_path):
    step, parts, found = workpiece
    picks = SeamPicks(step, parts, found, tmp_path / "x.yaml")
    assert picks.picked() == []
    assert picks.toggle("S2") is True and [c.id for c in picks.picked()] == ["S2"]
    assert picks.toggle("S2") is False and picks.picked() == []
    assert picks.set("S1", True) is True and picks.set("S1", True) is False  # set reports a change only
    with pytest.raises(KeyError, match="no seam 'S9'"):
        picks.toggle("S9")


def test_write_writes_exactly_the_picked_seams_in_order(workpiece, tmp_path):
    """Picked S3 then S1 (S2 picked and dropped): the case file has S1 and S3, in the
    candidates' order, each segment's ends and normals those of the candidate within 1e-9 m,
    read back by the case loader every command uses."""
    step, parts, found = workpiece
    out = tmp_path / "cell" / "tee_case.yaml"
    picks = SeamPicks(step, parts, found, out)
    for seam_id in ("S3", "S2", "S1", "S2"):
        picks.toggle(seam_id)
    assert picks.write() == out
    case = load_case(out)
    assert case.seams == ("S1", "S3")
    by_id = {c.id: c for c in found}
    for name in case.seams:
        got, want = ends(case.seam(name)), ends(by_id[name].seam)
        assert len(got) == len(want)
        for g, w in zip(got, want):
            np.testing.assert_allclose(g, w, rtol=0, atol=1e-9)
    assert sorted(p.name for p in (out.parent / "meshes").iterdir()) == [
        "tee_case_bar.stl", "tee_case_plate.stl", "tee_case_web.stl"]


def test_write_with_nothing_picked_or_a_bad_place_says_so_and_writes_nothing(workpiece, tmp_path):
    step, parts, found = workpiece
    picks = SeamPicks(step, parts, found, tmp_path / "none.yaml")
    ok, text = picks.write_report()
    assert not ok and "no seam picked" in text and "\n" not in text
    assert not list(tmp_path.iterdir())
    (tmp_path / "in_the_way").write_text("a file, not a folder")
    picks = SeamPicks(step, parts, found, tmp_path / "in_the_way" / "case.yaml")
    picks.toggle("S1")
    ok, text = picks.write_report()
    assert not ok and "cannot write" in text and "\n" not in text


def test_the_default_case_file_is_beside_the_step_file(tmp_path):
    assert default_out(tmp_path / "beam.step") == tmp_path / "beam.yaml"
    assert default_out("parts/frame.STEP") == default_out("parts/frame.STEP").with_name("frame.yaml")


# --- the command line ---------------------------------------------------------------------


def _bad(workpiece, tmp_path):
    step = str(workpiece[0])
    cut = tmp_path / "cut.step"
    cut.write_bytes(workpiece[0].read_bytes()[:2000])
    return [
        (["view"], "give a CASE to view, or --seams WORKPIECE.step"),
        (["view", "case4", "--seams", step], "not both"),
        (["view", "--seams", step, "--base", "A"], "--base: not with --seams"),
        (["view", "--seams", step, "--export", str(tmp_path / "p.html")], "--export: not with --seams"),
        (["view", "--seams", step, "--robot", "ur10e"], "--robot: not with --seams"),
        (["view", "--seams", step, "--tool", "0,0,0.3,0,0,0", "--l-arm", "1"], "--tool, --l-arm: not with --seams"),
        (["view", "case4", "--out", str(tmp_path / "c.yaml")], "--out: only with --seams"),
        (["view", "--seams", str(tmp_path / "nowhere.step")], "cannot read the STEP file"),
        (["view", "--seams", str(cut)], "truncated"),
        (["view", "--seams", step, "--mount", "table"], "--mount: no part 'table'"),
        (["view", "--seams", step, "--out", str(tmp_path / "c.txt")], "expected a .yaml case file"),
        (["view", "--seams", step, "--min-length", "-1"], "--min-length"),
        (["view", "--seams", step, "--port", "70000"], "--port 70000"),
    ]


def test_bad_arguments_give_one_line_and_exit_2(workpiece, tmp_path, capsys):
    for argv, words in _bad(workpiece, tmp_path):
        assert cli.main(argv) == 2, argv
        captured = capsys.readouterr()
        lines = captured.err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("weldcpp view: ") and words in lines[0], (argv, captured.err)
        assert "Traceback" not in captured.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cut.step"]  # nothing written


# --- the live viewer ------------------------------------------------------------------------


@pytest.fixture
def picker(workpiece, tmp_path):
    from weldcpp.viewer.seam_picker import start

    step, parts, found = workpiece
    v, port = start(SeamPicks(step, parts, found, tmp_path / "picked.yaml"), port=0)
    yield v, port
    v.close()


def _click(handle) -> None:
    """Run a scene node's click callbacks as viser does on a click in the browser
    (SceneApi._handle_node_click_updates: a SceneNodePointerEvent per registered callback)."""
    from viser import SceneNodePointerEvent

    event = SceneNodePointerEvent(client=None, client_id=0, event="click", target=handle, ray_origin=(0.0, 0.0, 1.0),
                                  ray_direction=(0.0, 0.0, -1.0), screen_pos=(0.5, 0.5), instance_index=None,
                                  modifier=None)
    for entry in list(handle._impl.click_cb):
        entry.callback(event)


def _press(button) -> None:
    """Run a button's callbacks as viser does when it is pressed in the browser."""
    from viser import GuiEvent

    for cb in list(button._impl.update_cb):
        cb(GuiEvent(client=None, client_id=0, target=button))


def test_the_live_viewer_picks_by_click_and_checkbox_and_writes(picker, workpiece):
    v, port = picker
    _step, _parts, found = workpiece
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=30) as r:  # served
        assert r.status == 200
    # One clickable node per candidate, and nothing else clickable (the parts are not).
    nodes = v.server.scene._handle_from_node_name
    clickable = sorted(name for name, h in nodes.items() if getattr(h._impl, "click_cb", None))
    assert clickable == sorted(f"/seams/{c.id}/tube" for c in found)
    assert all(f"/seams/{c.id}/label" in nodes and f"/seams/{c.id}/line" in nodes for c in found)
    assert all(f"/parts/{p}" in nodes for p in ("plate", "web", "bar"))
    assert sorted(v.boxes) == [c.id for c in found]
    assert [b.label for b in v.boxes.values()] == [c.id for c in found]

    # A click on S3's tube picks it: the checkbox ticks, the tube turns the picked colour.
    _click(nodes["/seams/S3/tube"])
    assert [c.id for c in v.picks.picked()] == ["S3"] and v.boxes["S3"].value is True
    assert tuple(v.tubes["S3"].color) == colours.SEAM_PICKED
    # The checkbox is the same state: ticking S1, then clicking it, leaves it off.
    v.boxes["S1"].value = True  # a tick in the browser runs the same update callbacks
    assert [c.id for c in v.picks.picked()] == ["S1", "S3"]
    _click(nodes["/seams/S1/tube"])
    assert [c.id for c in v.picks.picked()] == ["S3"] and v.boxes["S1"].value is False
    assert tuple(v.tubes["S1"].color) == colours.SEAM_OPEN
    # S2 clicked twice: off again.
    _click(nodes["/seams/S2/tube"])
    _click(nodes["/seams/S2/tube"])
    assert [c.id for c in v.picks.picked()] == ["S3"]

    _press(v.write_button)
    out = v.picks.out
    assert f"wrote {out}: S3" in v.status.content
    case = load_case(out)
    assert case.seams == ("S3",)
    for g, w in zip(ends(case.seam("S3")), ends(found[2].seam)):
        np.testing.assert_allclose(g, w, rtol=0, atol=1e-9)


def test_the_button_with_nothing_picked_says_so_in_the_panel(picker):
    v, _port = picker
    _press(v.write_button)
    assert "not written" in v.status.content and "no seam picked" in v.status.content
    assert not v.picks.out.exists()
