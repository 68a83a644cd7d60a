"""The morphology comparison (spec/welding.md): per case, the UR-like arm's performance
relative to the PUMA-like arm, the criterion ratio minus one in percent, on the values the
case is compared on (the defaults with the camera kept; case 5: the relaxed counts,
weldcpp.study.relaxed)."""

from __future__ import annotations

from ..rounding import round_float

# Reference morphology of the comparison (spec/welding.md: the UR-like arm's performance
# relative to the PUMA-like arm).
REFERENCE, CANDIDATE = "puma_like", "ur_like"


def relative_pct(candidate: float | None, reference: float | None) -> float | None:
    """spec/welding.md: the UR-like arm's performance relative to the PUMA-like arm, the
    criterion ratio minus one, in percent; None when the reference is 0 (no ratio)."""
    if candidate is None or reference is None or reference == 0:
        return None
    return round_float(100.0 * (candidate / reference - 1.0))  # None where infinite: JSON has none


def compared_value(s: dict) -> float:
    """The criterion value the morphology comparison uses: the relaxed count where the
    summary says so (weldcpp.study.relaxed.COMPARED_ON), else the defaults with the camera kept."""
    return s["criterion_value_relaxed"] if s.get("compared_on") == "relaxed" else s["criterion_value"]


def compare(summary: list[dict]) -> None:
    """The morphology comparison into each summary: ``relative_pct`` on the compared values,
    ``relative_pct_free`` without the camera constraint, and for criteria 4 and 5 also
    ``relative_pct_defaults`` and ``relative_pct_relaxed``."""
    for s in summary:
        s.setdefault("compared_on", "defaults")
        ref = next((x for x in summary if x["case"] == s["case"] and x["robot"] == REFERENCE), None)
        cand = next((x for x in summary if x["case"] == s["case"] and x["robot"] == CANDIDATE), None)
        both = ref is not None and cand is not None
        s["relative_pct"] = relative_pct(compared_value(cand), compared_value(ref)) if both else None
        s["relative_pct_free"] = (relative_pct(cand["criterion_value_free"], ref["criterion_value_free"])
                                  if both else None)
        if "criterion_value_relaxed" in s:
            s["relative_pct_defaults"] = relative_pct(cand["criterion_value"], ref["criterion_value"]) if both else None
            s["relative_pct_relaxed"] = (relative_pct(cand.get("criterion_value_relaxed"),
                                                      ref.get("criterion_value_relaxed")) if both else None)


__all__ = ["CANDIDATE", "REFERENCE", "compare", "compared_value", "relative_pct"]
