"""What a notebook shows of a study and of an evaluation (``_repr_html_`` of Study and of
EvaluationResult): one compact HTML table each. A study: per case its criterion, every
robot's compared value, the ranking, the winner and its margin (study.json "comparison").
An evaluation: per posture its verdict, feasible share, criterion value, longest feasible
interval, first failure and peak speed and torque. Numbers as study.json rounds them
(weldcpp.rounding)."""

from __future__ import annotations

import html

from .rounding import round_float

_STYLE = "border-collapse:collapse;font-size:12px"
_CELL = "border:1px solid #ccc;padding:2px 6px;text-align:left"


def number(x) -> str:
    """A float as study.json writes it (6 decimals, shortest text); "–" for None or NaN."""
    v = round_float(x)
    return "–" if v is None else repr(v)


def table(caption: str, header: list[str], rows: list[list[str]], bold_rows: frozenset = frozenset()) -> str:
    """An HTML table of already formatted cells (escaped here); rows in ``bold_rows`` bold."""
    def cells(tag, values, bold=False):
        weight = ";font-weight:bold" if bold else ""
        return "".join(f'<{tag} style="{_CELL}{weight}">{html.escape(str(v))}</{tag}>' for v in values)

    body = "".join(f"<tr>{cells('td', r, i in bold_rows)}</tr>" for i, r in enumerate(rows))
    return (f'<table style="{_STYLE}"><caption style="text-align:left;font-weight:bold">{html.escape(caption)}'
            f"</caption><thead><tr>{cells('th', header)}</tr></thead><tbody>{body}</tbody></table>")


def study_html(study) -> str:
    """The study's verdict: per case, the robots' compared values, ranking, winner, margin."""
    from .study.compare import ranking_text

    robots = list(study.settings.get("robots", []))
    reference = study.settings.get("reference")
    caption = (f"weldcpp study: {len(study.settings.get('cases', []))} case(s), {len(study.runs)} runs, robots "
               f"{', '.join(robots)} (reference {reference})")
    header = ["case", "criterion", "compared on", *robots, "ranking", "winner", "margin %"]
    rows = []
    for e in study.comparison:
        values = [number(e["values"][r]) if r in e["values"] else "–" for r in robots]
        rows.append([e["case"], f"{e['criterion']} [{e['unit']}]", e["compared_on"], *values, ranking_text(e),
                     ", ".join(e["winners"]) or "none welds", number(e["margin_pct"])])
    return table(caption, header, rows)


def result_html(res) -> str:
    """An evaluation's postures: verdicts, figures and first failures; the best one bold."""
    c = res.criterion
    s = res.path.s
    length = float(s[-1]) if len(s) else 0.0
    caption = (f"{res.case} {res.robot} base {res.base} seam {res.seam} camera {res.camera}: {c.name} = "
               f"{number(c.value)} [{c.unit}], best posture {res.best.label if res.best else 'none'} "
               f"({c.similar} similar); {len(s)} samples, {number(length)} m")
    header = ["posture", "verdict", "feasible %", "criterion value", "longest feasible s (m)", "first failure",
              "first failure s (m)", "max speed %", "speed joint", "max torque %", "torque joint"]
    rows, best = [], set()
    for i, p in enumerate(res.postures):
        f = p.first_failure
        interval = "–" if p.interval is None else f"{number(s[p.interval[0]])} – {number(s[p.interval[1]])}"
        rows.append([p.label + (" (best)" if p is res.best else ""), "FEASIBLE" if p.feasible else "infeasible",
                     number(100 * p.feasible_fraction), number(p.criterion_value), interval,
                     "–" if f is None else f"{f.rule} ({f.what})", "–" if f is None else number(f.s),
                     number(p.qd_max_pct), _joint(p.qd_max_joint), number(p.tau_max_pct), _joint(p.tau_max_joint)])
        if p is res.best:
            best.add(i)
    return table(caption, header, rows, frozenset(best))


def _joint(j) -> str:
    return "–" if j is None or j < 0 else str(int(j) + 1)  # 1-based, as in failure reasons


__all__ = ["number", "result_html", "study_html", "table"]
