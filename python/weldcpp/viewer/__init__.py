"""The 3D viewer (issue 13): ``weldcpp view`` on viser, its static HTML export, and the
run data both draw (weldcpp.viewer.run). It reads cases, robots and evaluation results
and never recomputes a verdict (design.md)."""

from .run import ViewerError, ViewRun, build_run, posture_choices, sample_verdicts

__all__ = ["ViewRun", "ViewerError", "build_run", "posture_choices", "sample_verdicts"]
