"""The user's documentation is self-contained (issue 28): every relative link of README.md
and docs/*.md lands on a file of the project, and on a heading of it when it names one
(#anchor, as GitHub makes anchors of headings); every docs/ path they cite exists; none
cites the project's private spec/ folder, which a user never gets.

The anchors are computed here as GitHub documents them (lower case; punctuation other than
'-' and '_' dropped; spaces to '-'; a repeated heading gets -1, -2, ...), independently of
any markdown library; test_slugs_are_githubs checks that against anchors GitHub gives."""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])

_FENCE = re.compile(r"^\s*(```|~~~)")
_HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
_INLINE = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
_REFDEF = re.compile(r"^ {0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
_HTML = re.compile(r"""<(?:a|img)\b[^>]*\b(?:href|src)\s*=\s*["']([^"']+)["']""", re.IGNORECASE)
_CODE = re.compile(r"`([^`\n]+)`")


def _prose_lines(text: str):
    """(line number, line) outside fenced code blocks."""
    fenced = False
    for n, line in enumerate(text.splitlines(), 1):
        if _FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            yield n, line


def slug(heading: str) -> str:
    """GitHub's anchor of a heading's text (before the -1, -2 of repeats)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link's text only
    text = re.sub(r"<[^>]+>", "", text).strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    for _, line in _prose_lines(path.read_text(encoding="utf-8")):
        m = _HEADING.match(line)
        if m:
            s = slug(m.group(2))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else f"{s}-{n}")
    return out


def links(path: Path):
    """(line number, target) of every link and image of a Markdown file: inline, reference
    definitions and HTML a/img."""
    for n, line in _prose_lines(path.read_text(encoding="utf-8")):
        prose = _CODE.sub("", line)  # `[x](y)` in a code span is not a link
        for rx in (_INLINE, _REFDEF, _HTML):
            for m in rx.finditer(prose):
                yield n, m.group(1)


def _broken(path: Path, target: str, root: Path = ROOT) -> str | None:
    if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE):  # https:, mailto:, data:
        return None
    file_part, _, anchor = target.partition("#")
    dest = (path.parent / unquote(file_part)).resolve() if file_part else path
    if root not in dest.parents and dest != root:
        return "outside the project"
    if not dest.exists():
        return "no such file"
    if anchor:
        if dest.suffix != ".md":
            return "an anchor into a file that is not Markdown"
        if anchor not in anchors(dest):
            return f"no heading #{anchor} in {dest.relative_to(root)}"
    return None


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_lands(doc):
    bad = [f"{doc.relative_to(ROOT)}:{n}: ({t}): {why}" for n, t in links(doc) if (why := _broken(doc, t))]
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_cited_docs_path_exists_and_none_is_private(doc):
    bad = []
    for n, line in _prose_lines(doc.read_text(encoding="utf-8")):
        for code in _CODE.findall(line):
            for cited in re.findall(r"(?:\.\./)?docs/[\w./-]+\.\w+", code):
                if not (ROOT / cited.removeprefix("../")).is_file():
                    bad.append(f"{doc.relative_to(ROOT)}:{n}: `{cited}` does not exist")
        if re.search(r"(?<![\w/])spec/\w+\.md|\.\./shared", line):
            bad.append(f"{doc.relative_to(ROOT)}:{n}: cites the private spec: {line.strip()[:100]}")
    assert not bad, "\n".join(bad)


def test_slugs_are_githubs():
    # Anchors GitHub gives these headings (its rendering of this README and of common cases).
    assert slug("Parameters and expressions") == "parameters-and-expressions"
    assert slug("See it: the 3D viewer and study.html") == "see-it-the-3d-viewer-and-studyhtml"
    assert slug("`end_transition_m = 0`: the arc's own rules") == "end_transition_m--0-the-arcs-own-rules"
    assert slug("Rule 1: reach, branch changes and cuspidal changes") == "rule-1-reach-branch-changes-and-cuspidal-changes"
    assert slug("Where to clamp it: placement, robustness, optimum") == "where-to-clamp-it-placement-robustness-optimum"


def test_the_checker_finds_a_broken_link_and_anchor(tmp_path):
    # The checker's own oracle: a file with one good and three bad links, and two that are not links.
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "a.md").write_text("# Title\n\n## Two words\n\n## Two words\n")
    readme = tmp_path / "README.md"
    readme.write_text("[ok](docs/a.md#two-words-1) [x](docs/b.md) [y](docs/a.md#three)\n"
                      "[z](../outside.md) `[not](a link)`\n```\n[in code](nowhere.md)\n```\n")
    got = {t: _broken(readme, t, root=tmp_path) for _, t in links(readme)}
    assert got == {"docs/a.md#two-words-1": None, "docs/b.md": "no such file",
                   "docs/a.md#three": "no heading #three in docs/a.md", "../outside.md": "outside the project"}
