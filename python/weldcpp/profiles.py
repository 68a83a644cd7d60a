"""Plots of one posture along a seam: joint speeds and static torques in percent of their
limits against the arc length, with the limits drawn (spec/welding.md rules 4 and 5) and
the infeasible samples shaded."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

_PANELS = (("qd_pct", "joint speed"), ("tau_pct", "static torque"))


class _ProfileFigure:
    """The figure every profile is drawn on, built once per process: its axes, the six
    joints' lines, the limit lines, labels and grid stay; each plot sets the lines' data,
    the limits of the axes, the legend and the title, and adds (then removes) the 80 % line
    and the shading of the infeasible samples. It draws what a fresh figure would
    (tests/test_plots.py compares them), without building one per plot: the study draws
    some 60 of them, and building was a third of each (issue 11)."""

    def __init__(self):
        self.fig = Figure(figsize=(9, 6))
        # Its own Agg canvas: savefig on a bare Figure makes a new canvas and renderer per
        # file, which loses matplotlib's text-layout cache (keyed by the renderer); kept,
        # a plot takes 15 % less (issue 11).
        FigureCanvasAgg(self.fig)
        # A fixed layout with room for the legend on the right and two title lines:
        # bbox_inches="tight" would draw each figure twice.
        self.fig.subplots_adjust(left=0.08, right=0.88, bottom=0.09, top=0.89, hspace=0.08)
        self.axes = self.fig.subplots(2, 1, sharex=True)
        self.lines = []
        for ax, (_, what) in zip(self.axes, _PANELS):
            self.lines.append([ax.plot([], [], linewidth=1.2, label=f"J{j + 1}")[0] for j in range(6)])
            ax.axhline(100, color="red", linewidth=1.5, label="limit")
            ax.set_ylabel(f"{what} [% of limit]")
            ax.grid(alpha=0.3)
        self.axes[1].set_xlabel("arc length s [m]")

    def draw(self, profile: dict, title: str, out: Path, speed_margin_pct: float | None, dpi: int) -> None:
        s = np.asarray(profile["s"])
        bad = np.asarray(profile["rules"]) != 0
        added = []
        try:
            for ax, lines, (key, _) in zip(self.axes, self.lines, _PANELS):
                y = np.asarray(profile[key])
                if y.shape != (len(s), len(lines)):
                    raise ValueError(f"profile {key}: expected shape ({len(s)}, {len(lines)}), got {y.shape}")
                for j, line in enumerate(lines):
                    line.set_data(s, y[:, j])
                if key == "qd_pct" and speed_margin_pct is not None:
                    added.append(ax.axhline(speed_margin_pct, color="red", linestyle="--", linewidth=1,
                                            label=f"{speed_margin_pct:.0f} %"))
                if bad.any():
                    added.append(ax.fill_between(s, 0, 1, where=bad, transform=ax.get_xaxis_transform(), color="gray",
                                                 alpha=0.2, linewidth=0, label="infeasible"))
                ax.relim()
                ax.autoscale_view()
                top = np.nanmax(y) if np.isfinite(y).any() else 100
                ax.set_ylim(0, max(110, min(float(top) * 1.05, 400)))  # a wild spike would flatten the rest
            # Outside the axes: keeps the curves clear.
            self.axes[0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
            sub = profile.get("failure")
            self.fig.suptitle(title + (f"\nfirst failure: {sub}" if sub else "\nfeasible along the whole seam"),
                              fontsize=10)
            self.fig.savefig(out, dpi=dpi)
        finally:
            for artist in added:
                artist.remove()


_FIGURE: _ProfileFigure | None = None
_FIGURE_LOCK = threading.Lock()  # one plot at a time on the shared figure


def draw_profiles(profile: dict, title: str, out: str | Path, speed_margin_pct: float | None = None,
                  dpi: int = 100) -> Path:
    """``profile``: {"s": (N,), "qd_pct": (N, 6), "tau_pct": (N, 6), "rules": (N,), ...}
    (weldcpp.study.profile_of). ``speed_margin_pct`` draws criterion 3's 80 % line."""
    global _FIGURE
    out = Path(out)
    with _FIGURE_LOCK:
        if _FIGURE is None:
            _FIGURE = _ProfileFigure()
        _FIGURE.draw(profile, title, out, speed_margin_pct, dpi)
    return out
