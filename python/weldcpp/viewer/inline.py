"""``weldcpp.viewer.show(result)``: an evaluation's 3D view inline in a notebook. viser's
notebook embed (SceneApi.show / StateSerializer.show) displays a recorded scene as an
iframe whose ``srcdoc`` is the self-contained page; weldcpp.viewer.export_html records the
same page (the case, the robot moving along the seam, the seam coloured by verdict), so
show() wraps that page the way viser does. It returns an object with ``_repr_html_``
rather than calling IPython itself: the last expression of a cell displays it, as does
IPython's display(), and it needs no IPython to build (nor internet to play)."""

from __future__ import annotations

import html

from ..evaluation import EvaluationResult
from .export_html import page
from .run import ViewerError, ViewRun, load_case


class InlineView:
    """A 3D page in an iframe (``page``: the self-contained HTML, as ``--export`` writes it)."""

    def __init__(self, page: str, height: int = 500, title: str = ""):
        self.page, self.height, self.title = page, int(height), title

    def _repr_html_(self) -> str:
        # viser's embed: the page in srcdoc (escaped for an attribute); the div keeps IPython
        # from suggesting an IFrame object instead.
        return (f'<div style="border:1px solid #ddd"><iframe title="{html.escape(self.title, quote=True)}" '
                f'srcdoc="{html.escape(self.page, quote=True)}" width="100%" height="{self.height}" '
                'style="border:none;display:block"></iframe></div>')

    def save(self, file) -> None:
        """Write the page alone (the same file as ``weldcpp view ... --export``)."""
        from pathlib import Path

        from ..atomic import write_text

        write_text(Path(file), self.page)


def show(result, case=None, posture: str | None = None, height: int = 500) -> InlineView:
    """The 3D view of ``result`` (weldcpp.evaluate's EvaluationResult, or a viewer ViewRun)
    for a notebook: ``weldcpp.viewer.show(weldcpp.evaluate("case1", "ur_like"))``.

    ``case``: the Case the result was evaluated on (default: its id read as a bundled case or
    a case file); ``posture``: a posture label (default: the best). Nothing is re-evaluated."""
    if isinstance(result, ViewRun):
        run = result
    elif isinstance(result, EvaluationResult):
        if not result.postures:
            raise ViewerError(f"case {result.case} {result.robot} base {result.base} seam {result.seam}: "
                              "no IK solution at the first pose, nothing to show")
        c = load_case(result.case) if case is None else case
        if c.id != result.case:
            raise ViewerError(f"case: the result is of case {result.case}, not {c.id}")
        chosen = result.best if posture is None else next((p for p in result.postures if p.label == posture), None)
        if chosen is None:
            raise ViewerError(f"unknown posture {posture!r}; postures: {', '.join(p.label for p in result.postures)}")
        run = ViewRun(c, result.robot, result.base, result.seam, result.camera, result, chosen)
    else:
        raise TypeError(f"show: expected an EvaluationResult or a ViewRun, got {type(result).__name__}")
    title = f"{run.case.id} {run.robot} base {run.base} seam {run.seam} camera {run.camera} posture {run.posture.label}"
    return InlineView(page(run), height, title)


__all__ = ["InlineView", "show"]
