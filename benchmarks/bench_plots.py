"""The study's plots (issue 11: a third of the default study's CPU), next to the same
pictures drawn the plain matplotlib way in the same run:

- profile plots: weldcpp.profiles (one figure per process with its Agg canvas, the
  legend's pixels kept per variant, RGB PNGs) against a fresh Figure per plot, its legend
  drawn and Figure.savefig (what weldcpp did before issue 11, and what the tests'
  oracle does);
- case pictures: weldcpp.plot.draw_case_pictures (a case's pictures on one figure) against
  draw_case once per picture.

Both draw the default study's plots (the study runs first, without the closest-parameter
search), on one core, CPU time (time.process_time), best of N. The files are written to a
temporary folder. Prints uptime's load: the machine is shared.

Run: .venv/bin/python benchmarks/bench_plots.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from common import best_s
from matplotlib.backend_bases import FigureCanvasBase
from weldcpp import plot, profiles, report, study


def plain_profile(task, out: Path) -> None:
    """A profile the plain way: a fresh bare figure, its legend drawn, Figure.savefig."""
    _, p, title, margin = task.args
    ProfileFigure = profiles._ProfileFigure
    fig = ProfileFigure()
    FigureCanvasBase(fig.fig)  # a bare Figure's canvas: savefig makes an Agg one per file
    fig._render = lambda dpi, key: fig.axes[0].legend(**profiles._LEGEND)
    write_png = profiles._write_png
    profiles._write_png = lambda canvas, out, dpi: canvas.figure.savefig(out, dpi=dpi)
    try:
        fig.draw(p, title, out, margin, 100)
    finally:
        profiles._write_png = write_png


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print("load average:", os.getloadavg())
    result = study.run_study(jobs=2, relaxed=False)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        tasks = report.plot_tasks(result, tmp)
        prof = [t for t in tasks if t.fn is report._plot_profile]
        cases = [t for t in tasks if t.fn is report._plot_case]
        pictures = sum(len(t.outs) for t in cases)

        def ours_profiles():
            profiles._FIGURE = None  # built once per process, as in a worker
            for t in prof:
                t()

        def plain_profiles():
            for k, t in enumerate(prof):
                plain_profile(t, tmp / f"plain{k}.png")

        def ours_cases():
            for t in cases:
                t()

        def plain_cases():
            for t in cases:
                case_file, pics = t.args
                case = study.load_case_cached(case_file)
                for k, (_, values, notes, title) in enumerate(pics):
                    colours = {b: (0.2, 0.05 + 0.9 * v, 0.2, 1.0) for b, v in values.items()}
                    plot.draw_case(case, tmp / f"plain_{case.id}_{k}.png", base_colours=colours, base_notes=notes,
                                   title=title)

        ours_profiles()  # warm-up: matplotlib's fonts and caches
        rows = [("profile plot", len(prof), best_s(ours_profiles, args.repeat, time.process_time),
                 best_s(plain_profiles, args.repeat, time.process_time)),
                ("case picture", pictures, best_s(ours_cases, args.repeat, time.process_time),
                 best_s(plain_cases, args.repeat, time.process_time))]
    print("| what | plots | weldcpp ms a plot | plain matplotlib ms a plot | ratio (plain / weldcpp) |")
    print("|---|---|---|---|---|")
    for what, n, ours, plain in rows:
        print(f"| {what} | {n} | {ours / n * 1e3:.1f} | {plain / n * 1e3:.1f} | {plain / ours:.2f} |")
    print(f"(CPU time, one core, best of {args.repeat}; load after: {os.getloadavg()})")


if __name__ == "__main__":
    main()
