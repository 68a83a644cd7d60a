"""Plots of one posture along a seam: joint speeds and static torques in percent of their
limits against the arc length, with the limits drawn (spec/welding.md rules 4 and 5) and
the infeasible samples shaded."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure


def draw_profiles(profile: dict, title: str, out: str | Path, speed_margin_pct: float | None = None,
                  dpi: int = 100) -> Path:
    """``profile``: {"s": (N,), "qd_pct": (N, 6), "tau_pct": (N, 6), "rules": (N,), ...}
    (weldcpp.study.profile_of). ``speed_margin_pct`` draws criterion 3's 80 % line."""
    s = np.asarray(profile["s"])
    bad = np.asarray(profile["rules"]) != 0
    fig = Figure(figsize=(9, 6))
    # A fixed layout with room for the legend on the right and two title lines: the study
    # draws some 60 of these, and bbox_inches="tight" draws each figure twice (issue 11).
    fig.subplots_adjust(left=0.08, right=0.88, bottom=0.09, top=0.89, hspace=0.08)
    axes = fig.subplots(2, 1, sharex=True)
    for ax, key, what in ((axes[0], "qd_pct", "joint speed"), (axes[1], "tau_pct", "static torque")):
        y = np.asarray(profile[key])
        for j in range(y.shape[1]):
            ax.plot(s, y[:, j], linewidth=1.2, label=f"J{j + 1}")
        ax.axhline(100, color="red", linewidth=1.5, label="limit")
        if key == "qd_pct" and speed_margin_pct is not None:
            ax.axhline(speed_margin_pct, color="red", linestyle="--", linewidth=1, label=f"{speed_margin_pct:.0f} %")
        if bad.any():
            ax.fill_between(s, 0, 1, where=bad, transform=ax.get_xaxis_transform(), color="gray", alpha=0.2,
                            linewidth=0, label="infeasible")
        top = np.nanmax(y) if np.isfinite(y).any() else 100
        ax.set_ylim(0, max(110, min(float(top) * 1.05, 400)))  # a wild spike would flatten the rest
        ax.set_ylabel(f"{what} [% of limit]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: keeps the curves clear
    axes[1].set_xlabel("arc length s [m]")
    sub = profile.get("failure")
    fig.suptitle(title + (f"\nfirst failure: {sub}" if sub else "\nfeasible along the whole seam"), fontsize=10)
    out = Path(out)
    fig.savefig(out, dpi=dpi)
    return out
