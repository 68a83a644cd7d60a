"""study.html (issue 13): beside study.md, self-contained (no script, every image a data URI,
no link out but the 3D pages), the same tables as study.md, a contents list per case whose
links all land; with --export-3d each run's row links its page, which exists. In headless
Chromium it opens with no console error and every image loads."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import browser
import pytest
import viewer_runs as vr


class Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.hrefs, self.imgs, self.scripts, self.tables, self.rows = set(), [], [], 0, 0, 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "a":
            self.hrefs.append(a.get("href", ""))
        if tag == "img":
            self.imgs.append(a.get("src", ""))
        self.scripts += tag == "script"
        self.tables += tag == "table"
        self.rows += tag == "tr"


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    vr.study(out, "--export-3d")
    return out


def test_study_html_holds_the_report(study_dir):
    md = (study_dir / "study.md").read_text()
    p = Page()
    page = (study_dir / "study.html").read_text()
    p.feed(page)
    assert p.scripts == 0
    # It cites only what a user has (issue 28: it cited a spec/ folder that is not in the project).
    assert "spec/" not in page and "spec/" not in md
    # The same tables as study.md: as many tables, and as many rows (header + body).
    md_tables = md.count("\n**")  # each Markdown table starts with its bold title
    assert p.tables == md_tables
    assert p.rows == sum(1 for line in md.splitlines() if line.startswith("| ")) - 0
    pngs = sorted((study_dir / "plots").glob("*.png"))
    # Every plot once; the verdict's pictures are some of them again.
    assert pngs and len(set(p.imgs)) == len(pngs) and all(s.startswith("data:image/png;base64,") for s in p.imgs)
    for h in p.hrefs:
        if h.startswith("#"):
            assert h[1:] in p.ids, f"contents link {h} lands nowhere"
        else:
            assert re.fullmatch(r"3d/[\w.+-]+\.html", h), f"a link out of the page: {h}"
            assert (study_dir / h).is_file()
    assert [h for h in p.hrefs if h.startswith("3d/")] == ["3d/case4_ur_like_A_seam1.2_front.html"]


def test_study_html_opens_in_the_browser(study_dir):
    from selenium.webdriver.common.by import By

    d = browser.chromium()
    try:
        d.get((study_dir / "study.html").as_uri())
        assert d.execute_script("return document.readyState") == "complete"
        imgs = d.find_elements(By.TAG_NAME, "img")
        assert imgs
        for img in imgs:
            assert d.execute_script("return arguments[0].complete && arguments[0].naturalWidth > 0", img)
        assert browser.console_errors(d) == []
        shot = browser.screenshot(d)
        assert not browser.blank(shot)
    finally:
        d.quit()


def test_study_html_opens_with_the_verdict(study_dir):
    """issue 28: at 1400 x 900 the first screen holds the verdict, the robots ranked per case
    with the winner and its margin (the values of study.json's comparison), and no table
    widens the page: the wide ones scroll in their own box."""
    import json

    from selenium.webdriver.common.by import By

    comparison = json.loads((study_dir / "study.json").read_text())["comparison"]
    d = browser.chromium(1400, 900)
    try:
        d.get((study_dir / "study.html").as_uri())
        table = d.find_element(By.ID, "verdict-ranking")
        bottom = d.execute_script("const r = arguments[0].getBoundingClientRect(); return r.bottom;", table)
        assert 0 < bottom <= 900
        rows = [[c.text for c in tr.find_elements(By.TAG_NAME, "td")] for tr in table.find_elements(By.TAG_NAME, "tr")[1:]]
        assert [r[0] for r in rows] == [e["case"] for e in comparison]
        for r, e in zip(rows, comparison):
            assert r[5] == (", ".join(e["winners"]) or "–")
        assert d.execute_script("return document.documentElement.scrollWidth") <= 1400
    finally:
        d.quit()
