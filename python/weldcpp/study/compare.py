"""The morphology comparison (spec/welding.md "Criteria of the application cases"), for any
number of robots: per case, each robot's performance relative to a reference robot (the
paper's: the PUMA-like arm), the criterion ratio minus one in percent, on the values the case
is compared on (the defaults with the camera kept; case 5: the relaxed counts,
weldcpp.study.relaxed); and the robots ranked per case, with the winner and its margin.

Every criterion is better higher (a height, a length, a speed, a count). Equal values share a
rank (1, 1, 3); ties list by name, so that neither the reference nor the ranking depends on
the order the robots were given in."""

from __future__ import annotations

from ..rounding import round_float

# spec/welding.md: the paper compares the UR-like arm against the PUMA-like arm, its
# reference.
REFERENCE = "puma_like"


def relative_pct(candidate: float | None, reference: float | None) -> float | None:
    """The criterion ratio minus one, in percent; None when the reference is 0 (no ratio)."""
    if candidate is None or reference is None or reference == 0:
        return None
    return round_float(100.0 * (candidate / reference - 1.0))  # None where infinite: JSON has none


def compared_value(s: dict) -> float:
    """The criterion value the comparison uses: the relaxed count where the summary says so
    (weldcpp.study.relaxed.COMPARED_ON), else the defaults with the camera kept."""
    return s["criterion_value_relaxed"] if s.get("compared_on") == "relaxed" else s["criterion_value"]


def choose_reference(robots: list[str], reference: str | None) -> str:
    """The reference robot: the one asked for, else the paper's (the PUMA-like arm) when it is
    in the study, else the first robot by name. ValueError when the asked one is not there."""
    if reference is not None:
        if reference not in robots:
            raise ValueError(f"reference robot {reference!r} is not among the study's robots: {', '.join(robots)}")
        return reference
    return REFERENCE if REFERENCE in robots else min(robots)


def compare(summary: list[dict], reference: str) -> list[dict]:
    """Into each summary row: ``reference``; ``relative_pct``, its robot against the reference
    on the compared values (0 for the reference itself); ``relative_pct_free`` without the
    camera constraint; for criteria 4 and 5 also ``relative_pct_defaults`` and
    ``relative_pct_relaxed``; and ``rank``. Returns the per-case rankings (:func:`rank`)."""
    for s in summary:
        s.setdefault("compared_on", "defaults")
        ref = next((x for x in summary if x["case"] == s["case"] and x["robot"] == reference), None)
        s["reference"] = reference
        s["relative_pct"] = relative_pct(compared_value(s), compared_value(ref)) if ref else None
        s["relative_pct_free"] = relative_pct(s["criterion_value_free"], ref["criterion_value_free"]) if ref else None
        if "criterion_value_relaxed" in s:
            s["relative_pct_defaults"] = relative_pct(s["criterion_value"], ref["criterion_value"]) if ref else None
            s["relative_pct_relaxed"] = (relative_pct(s.get("criterion_value_relaxed"),
                                                      ref.get("criterion_value_relaxed")) if ref else None)
    return rank(summary, reference)


def ranks(values: dict[str, float]) -> dict[str, int]:
    """Competition ranks, higher values first: equal values share a rank (1, 1, 3)."""
    return {r: 1 + sum(1 for x in values.values() if x > v) for r, v in values.items()}


def rank(summary: list[dict], reference: str) -> list[dict]:
    """Per case: the robots ranked by the compared value, the winners (rank 1, none when no
    robot welds anything), the runner-up value and the winners' margin over it in percent
    (None when the runner-up is at 0, or when there is one robot). Sets each row's ``rank``."""
    out = []
    for case in sorted({s["case"] for s in summary}):
        rows = sorted((s for s in summary if s["case"] == case), key=lambda s: s["robot"])
        values = {s["robot"]: compared_value(s) for s in rows}
        r = ranks(values)
        for s in rows:
            s["rank"] = r[s["robot"]]
        order = sorted(values, key=lambda n: (r[n], n))
        top = values[order[0]]
        below = sorted({v for v in values.values() if v < top}, reverse=True)
        runner_up = below[0] if below else None
        out.append({"case": case, "criterion": rows[0]["criterion"], "unit": rows[0]["unit"],
                    "compared_on": rows[0].get("compared_on", "defaults"), "reference": reference,
                    "ranking": order, "ranks": {n: r[n] for n in order}, "values": {n: values[n] for n in order},
                    "winners": [n for n in order if r[n] == 1] if top > 0 else [],
                    "runner_up_value": runner_up,
                    "margin_pct": relative_pct(top, runner_up) if runner_up is not None else
                    (0.0 if len(order) > 1 and top > 0 else None)})
    return out


def ranking_text(entry: dict) -> str:
    """'a > b = c': the ranking with ties, for tables."""
    parts, previous = [], None
    for n in entry["ranking"]:
        rank_n = entry["ranks"][n]
        parts.append(n if previous is None else (f"= {n}" if rank_n == previous else f"> {n}"))
        previous = rank_n
    return " ".join(parts)


__all__ = ["REFERENCE", "choose_reference", "compare", "compared_value", "rank", "ranking_text", "ranks",
           "relative_pct"]
