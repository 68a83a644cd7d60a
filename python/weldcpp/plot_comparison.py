"""The comparison plot of a study (plots/comparison.png): per case a panel of grouped bars,
each robot's criterion at the paper's bases and, with ``weldcpp study --placement``, at its
optimal placement; the case's winner marked. Cases have their own criteria and units, so
each panel has its own scale."""

from __future__ import annotations

from pathlib import Path

COMPARISON_PLOT = "comparison.png"  # in the study's plots/ folder


def optimum_values(placement: dict | None) -> dict | None:
    """{(case, robot): criterion at the robot's optimal placement} from study.json's
    placement section (``weldcpp study --placement``), or None without one."""
    if not placement:
        return None
    return {(r["case"], r["robot"]): r["optimum"] for r in placement.get("cases", [])}


def draw_comparison(rankings: list[dict], out: str | Path, optimum: dict | None = None) -> None:
    """``rankings``: the study's comparison (weldcpp.study.compare.rank); ``optimum``:
    {(case, robot): value at the robot's optimal placement} or None."""
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    robots = sorted({n for e in rankings for n in e["ranking"]})
    colours = {n: matplotlib.colormaps["tab10"](i % 10) for i, n in enumerate(robots)}
    n = max(1, len(rankings))
    fig = Figure(figsize=(max(4.0, 1.1 + 0.45 * len(robots)) * n, 3.8))
    FigureCanvasAgg(fig)  # a bare Figure with its own canvas: no pyplot state (as weldcpp.profiles)
    axes = fig.subplots(1, n, squeeze=False)
    width = 0.4 if optimum else 0.8
    for ax, e in zip(axes[0], rankings):
        names = sorted(e["ranking"])
        xs = range(len(names))
        for x, name in zip(xs, names):
            at_base = e["values"][name]
            ax.bar(x - (width / 2 if optimum else 0), at_base, width, color=colours[name],
                   edgecolor="black" if name in e["winners"] else "none", linewidth=1.5)
            if optimum and (e["case"], name) in optimum:
                ax.bar(x + width / 2, optimum[(e["case"], name)] or 0.0, width, color=colours[name], alpha=0.55,
                       hatch="//", edgecolor="grey")
        ax.set_xticks(list(xs), names, rotation=45, ha="right", fontsize=8)
        ax.set_title(f"{e['case']}: {e['criterion']}", fontsize=9)
        ax.set_ylabel(e["unit"] or "criterion", fontsize=8)
        ax.tick_params(axis="y", labelsize=8)
    note = "bars: the compared values at the case file's bases, the winner outlined" + (
        "; hatched: at each robot's optimal placement (the defaults, camera kept)" if optimum else "")
    fig.suptitle(f"Criteria per case and robot; {note}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=100, format="png")
