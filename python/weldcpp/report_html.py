"""The study's report as one self-contained study.html beside study.md: the same tables
(weldcpp.tables, formatted as in the Markdown), the plots embedded as data URIs, a table of
contents per case, and, when the 3D pages were exported (``weldcpp study --export-3d``),
a link from each run's row to its page. No script, no external file but the 3D pages."""

from __future__ import annotations

import base64
import html
from dataclasses import replace
from pathlib import Path

from .file_names import joined, safe_name
from .plot_comparison import COMPARISON_PLOT
from .tables import Table, format_cell

_CSS = """
body{font-family:system-ui,sans-serif;margin:24px;color:#222}
.wide{overflow-x:auto}table{border-collapse:collapse;margin:8px 0 4px;font-size:12px}
th,td{border:1px solid #ccc;padding:2px 6px;text-align:right;white-space:nowrap}th{background:#f0f0f4}
td:first-child,th:first-child{text-align:left}caption{text-align:left;font-weight:bold;padding:4px 0}
nav ul{margin:4px 0}figure{margin:12px 0}figure img{max-width:min(100%,1100px);border:1px solid #ddd}
figcaption{font-size:12px;color:#555}.notes{font-size:12px;color:#444;white-space:pre-line}
.thumbs{display:flex;flex-wrap:wrap;gap:8px}.thumbs figure{margin:0}.thumbs img{max-width:260px}
"""


def verdict_pictures(data: dict, plots: list[Path]) -> list[Path]:
    """Per case, the picture of its winner's bases (the reference's where no robot wins)."""
    by_name = {p.name: p for p in plots}
    out = []
    for e in data.get("comparison", []):
        robot = (e["winners"] or [e["reference"]])[0]
        pic = by_name.get(f"{joined(e['case'], robot)}_bases.png")
        if pic is not None:
            out.append(pic)
    return out


def _id(text: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in text).strip("-").lower()


def table_html(t: Table, links: dict[tuple, str] | None = None, key_of=None) -> str:
    """A Table as HTML; with ``links`` and ``key_of`` (row -> run key), a last column links
    each row's run to its 3D page."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in t.columns)
    linked = bool(links) and key_of is not None
    if linked:
        head += "<th>3D</th>"
    body = []
    for r in t.rows:
        cells = "".join(f"<td>{html.escape(format_cell(c, v))}</td>" for c, v in zip(t.columns, r))
        if linked:
            href = links.get(key_of(r))
            cells += f'<td><a href="{html.escape(href)}">view</a></td>' if href else "<td>–</td>"
        body.append(f"<tr>{cells}</tr>")
    notes = "\n".join(t.notes)
    return (f'<div class="wide"><table id="{_id(t.name)}"><caption>{html.escape(t.title)}</caption><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(body)}</tbody></table></div>' + (f'<div class="notes">{html.escape(notes)}</div>'
                                                         if notes else ""))


def _image(path: Path, prefix: str = "") -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (f'<figure id="{prefix}{_id(path.stem)}"><img alt="{html.escape(path.stem)}" src="data:image/png;base64,{data}">'
            f'<figcaption>{html.escape(path.stem)}</figcaption></figure>')


def document(data: dict, titles: dict[str, str], tables: dict[str, list[Table]], plots: list[Path],
             links: dict[tuple, str] | None = None) -> str:
    """study.html's text from the study.json content, the case titles, the tables (by case,
    then "summary"), the plot files and the run key -> 3D page links."""
    s = data["settings"]
    parts = ["<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>weldcpp study</title>",
             f"<style>{_CSS}</style></head><body><h1>weldcpp study</h1>",
             (f"<p>Cases {html.escape(', '.join(s['cases']))}; robots {html.escape(', '.join(s['robots']))}; "
              f"cameras {html.escape(', '.join(s['cameras']))}. Criteria and figures as the README (&quot;The study&quot;) and docs/feasibility.md define "
              "them; percentages of the joint limits; joints numbered from 1.</p>")]
    # issue 28: the page opens with the verdict, the robots ranked per case with the winner's
    # margin, and each case's picture; the details follow.
    ranking = next((t for t in tables["summary"] if t.name == "ranking"), None)
    if ranking is not None:
        thumbs = "".join(_image(p, "verdict-") for p in verdict_pictures(data, plots))
        # A copy under its own id: the summary shows the same table.
        parts.append('<section id="verdict"><h2>Verdict</h2>' + table_html(replace(ranking, name="verdict-ranking"))
                     + (f'<div class="thumbs">{thumbs}</div>' if thumbs else "") + "</section>")
    cases = [c for c in tables if c != "summary"]
    parts.append("<nav><h2>Contents</h2><ul>" + "".join(
        f'<li><a href="#{_id(c)}">{html.escape(c)}: {html.escape(titles.get(c, ""))}</a></li>' for c in cases)
        + '<li><a href="#summary-section">Summary</a></li></ul></nav>')
    runs = {(r["case"], r["robot"], r["base"]) for r in data["runs"]}
    for case in cases:
        mine = [p for p in plots if p.name.startswith(safe_name(case) + "_")]
        toc = [f'<li><a href="#{_id(t.name)}">{html.escape(t.title)}</a></li>' for t in tables[case]]
        toc += [f'<li><a href="#{_id(p.stem)}">plot {html.escape(p.stem)}</a></li>' for p in mine]
        parts.append(f'<section id="{_id(case)}"><h2>{html.escape(case)}: {html.escape(titles.get(case, ""))}</h2>'
                     f"<ul>{''.join(toc)}</ul>")
        for t in tables[case]:
            key = next(((c, r, b) for (c, r, b) in runs if t.name == joined(c, r, b)), None)
            key_of = (lambda row, k=key: (*k, row[0], row[1])) if key else None  # (seam, camera) lead each row
            parts.append(table_html(t, links, key_of))
        parts += [_image(p) for p in mine]
        parts.append("</section>")
    parts.append('<section id="summary-section"><h2>Summary</h2>')
    parts += [table_html(t) for t in tables["summary"]]
    parts += [_image(p) for p in plots if p.name == COMPARISON_PLOT]  # the criteria of every robot per case
    parts.append("</section></body></html>")
    return "\n".join(parts) + "\n"


__all__ = ["document", "table_html"]
