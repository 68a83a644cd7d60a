"""Issue 28 item 9: what a notebook shows of a study and of an evaluation (_repr_html_). The
HTML must parse (html.parser) into one table whose cells carry the result's own numbers:
the study's per-case values, ranking, winner and margin (study.json "comparison"), and an
evaluation's per-posture verdict, feasible share, criterion value and first failure."""

from __future__ import annotations

import json
from html.parser import HTMLParser

import pytest
import weldcpp
from weldcpp.study import run_study


class _Table(HTMLParser):
    """The caption, header cells and body rows of the (single) table of a page."""

    def __init__(self):
        super().__init__()
        self.caption, self.header, self.rows, self.tags = "", [], [], []
        self._cell, self._where = None, None

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag in ("thead", "tbody", "caption"):
            self._where = tag
        if tag == "tr" and self._where == "tbody":
            self.rows.append([])
        if tag in ("td", "th"):
            self._cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            (self.header if self._where == "thead" else self.rows[-1]).append(self._cell)
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data
        elif self._where == "caption":
            self.caption += data


def parse(text: str) -> _Table:
    t = _Table()
    t.feed(text)
    t.close()
    assert t.tags.count("table") == 1
    return t


def close(cell: str, value, tol: float = 1e-6) -> bool:
    return (cell == "–") if value is None else abs(float(cell) - value) <= tol


@pytest.fixture(scope="module")
def study():
    return run_study(["case1", "case5"], robots=["ur_like", "puma_like"], relaxed=False)


def test_study_table_has_each_case_ranking_and_winner(study):
    t = parse(study._repr_html_())
    comparison = json.loads(json.dumps(study.to_json()))["comparison"]
    assert len(t.rows) == len(comparison) == 2
    col = {name: i for i, name in enumerate(t.header)}
    for row, e in zip(t.rows, comparison):
        assert row[col["case"]] == e["case"] and e["criterion"] in row[col["criterion"]]
        for robot, value in e["values"].items():
            assert close(row[col[robot]], value), (robot, row[col[robot]], value)
        assert row[col["winner"]] == (", ".join(e["winners"]) or "none welds")
        assert close(row[col["margin %"]], e["margin_pct"])
        assert row[col["ranking"]].split()[0] == e["ranking"][0]
    assert "puma_like" in t.caption  # the reference


def test_evaluation_table_has_each_posture():
    res = weldcpp.evaluate("case1", "ur_like", "A", "1", "front")
    t = parse(res._repr_html_())
    col = {name: i for i, name in enumerate(t.header)}
    assert len(t.rows) == len(res.postures) > 1
    for row, p in zip(t.rows, res.postures):
        assert row[col["posture"]].split()[0] == p.label
        assert row[col["verdict"]] == ("FEASIBLE" if p.feasible else "infeasible")
        assert close(row[col["feasible %"]], 100 * p.feasible_fraction, 1e-4)
        assert close(row[col["criterion value"]], p.criterion_value)
        assert close(row[col["max speed %"]], p.qd_max_pct)
        f = p.first_failure
        if f is None:
            assert row[col["first failure"]] == "–"
        else:
            assert row[col["first failure"]] == f"{f.rule} ({f.what})" and close(row[col["first failure s (m)"]], f.s)
    best = res.postures.index(res.best)
    assert t.rows[best][col["posture"]] == f"{res.best.label} (best)"
    assert f"{res.criterion.value:.6f}".rstrip("0") in t.caption
