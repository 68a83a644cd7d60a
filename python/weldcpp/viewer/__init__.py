"""The 3D viewer (issue 13): ``weldcpp view`` on viser, its static HTML export, and the
run data both draw (weldcpp.viewer.run); ``show(result)`` embeds the page in a notebook
(weldcpp.viewer.inline). It reads cases, robots and evaluation results
and never recomputes a verdict (design.md)."""

from .inline import InlineView, show
from .run import ViewerError, ViewRun, build_run, posture_choices, sample_verdicts

__all__ = ["InlineView", "ViewRun", "ViewerError", "build_run", "posture_choices", "sample_verdicts", "show"]
