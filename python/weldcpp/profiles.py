"""Plots of one posture along a seam: joint speeds and static torques in percent of their
limits against the arc length, with the limits drawn (spec/welding.md rules 4 and 5) and
the infeasible samples shaded."""

from __future__ import annotations

import threading
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image
from PIL.PngImagePlugin import PngInfo

_PANELS = (("qd_pct", "joint speed"), ("tau_pct", "static torque"))
_LEGEND = {"fontsize": 7, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0)}  # right of the top axes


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
        self.canvas = FigureCanvasAgg(self.fig)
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
        self._legends: dict[tuple, object] = {}  # (margin, shading, dpi) -> the legend's pixels

    def _render(self, dpi: int, legend_key: tuple) -> None:
        """Draw the figure into its canvas. The legend (outside the axes: it keeps the
        curves clear) has the same entries and place for every plot with the same 80 %
        line and shading, so its pixels are kept from the first such plot and put back
        into the later ones instead of drawing it again, a fifth of a plot (issue 11).
        Only the figure's white background lies under it (the layout is fixed)."""
        if self.fig.dpi != dpi:
            self.fig.set_dpi(dpi)
        ax = self.axes[0]
        kept = self._legends.get(legend_key)
        if kept is None:
            legend = ax.legend(**_LEGEND)
            self.canvas.draw()
            self._legends[legend_key] = self.canvas.copy_from_bbox(
                legend.get_window_extent(self.canvas.get_renderer()).padded(3))
            return
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        self.canvas.draw()
        self.canvas.restore_region(kept)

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
            sub = profile.get("failure")
            self.fig.suptitle(title + (f"\nfirst failure: {sub}" if sub else "\nfeasible along the whole seam"),
                              fontsize=10)
            self._render(dpi, (speed_margin_pct, bool(bad.any()), dpi))
            _write_png(self.canvas, out, dpi)
        finally:
            for artist in added:
                artist.remove()


def _write_png(canvas: FigureCanvasAgg, out: Path, dpi: int) -> None:
    """The canvas as a PNG, as savefig writes it (the same pixels, dpi and Software
    note), but RGB where the picture is opaque (a profile always is): an alpha channel of
    255 only is a quarter of the data to compress, and the files are 8 % smaller."""
    rgba = np.asarray(canvas.buffer_rgba())
    pixels = rgba[..., :3] if (rgba[..., 3] == 255).all() else rgba
    info = PngInfo()
    info.add_text("Software", f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/")
    Image.fromarray(np.ascontiguousarray(pixels)).save(out, format="png", dpi=(dpi, dpi), pnginfo=info)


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
