"""Issue 28 item 9: weldcpp.viewer.show(result) for notebooks. Without Jupyter, what can be
checked is what a notebook would render: show() returns an object with _repr_html_, an
iframe whose srcdoc (read back by html.parser, which unescapes it) is a viser page carrying
the scene: the seam samples at the evaluation's weld points, coloured by the posture's
verdicts, and the robot's links."""

from __future__ import annotations

from html.parser import HTMLParser

import numpy as np
import pytest
import weldcpp
from viser_recording import decode, node_messages
from weldcpp.viewer import show
from weldcpp.viewer.colours import VERDICT_COLOURS


class _Frames(HTMLParser):
    def __init__(self):
        super().__init__()
        self.iframes = []

    def handle_starttag(self, tag, attrs):
        if tag == "iframe":
            self.iframes.append(dict(attrs))


@pytest.fixture(scope="module")
def res():
    return weldcpp.evaluate("case1", "ur_like", "A", "1", "front")


def srcdoc(view) -> str:
    p = _Frames()
    p.feed(view._repr_html_())
    (frame,) = p.iframes
    return frame["srcdoc"]


def test_inline_view_embeds_the_scene(res):
    page = srcdoc(show(res))
    _, messages = decode(page)
    (_, cloud), = node_messages(messages, "/seam/samples", "PointCloudMessage")
    points = np.asarray(cloud["props"]["points"], float).reshape(-1, 3)
    np.testing.assert_allclose(points, res.path.poses[:, :3, 3], atol=1e-6)  # float32 in the page
    colours = [tuple(int(x) for x in c) for c in np.asarray(cloud["props"]["colors"]).reshape(-1, 3)]
    feasible = tuple(VERDICT_COLOURS["feasible"])
    assert [c == feasible for c in colours] == list(res.best.rules == 0)
    names = {m.get("name") for _, m in messages}
    assert any(n and n.startswith("/robot/") for n in names)
    assert res.best.label in page  # the overlay names the posture shown


def test_inline_view_of_another_posture_and_case_object(res):
    case = weldcpp.study.load_case_cached(str(weldcpp.study.resolve_case("case1")))
    other = next(p for p in res.postures if p is not res.best)
    page = srcdoc(show(res, case=case, posture=other.label))
    assert f"posture {other.label}" in page


def test_inline_view_errors(res):
    with pytest.raises(ValueError, match="unknown posture 'X'"):
        show(res, posture="X")
    case2 = weldcpp.study.load_case_cached(str(weldcpp.study.resolve_case("case2")))
    with pytest.raises(ValueError, match="the result is of case case1, not case2"):
        show(res, case=case2)
    with pytest.raises(TypeError, match="expected an EvaluationResult"):
        show("case1")
