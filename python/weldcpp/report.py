"""Write a study's outputs into a directory, each file atomically (weldcpp.atomic):
plots/*.png (joint profiles of the best postures, case pictures with the bases coloured
by result), tables/*.csv, study.md, study.html (weldcpp.report_html), and study.json last, so that a study.json on disk means
a finished study."""

from __future__ import annotations

import contextlib
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from . import interrupts
from .atomic import atomic_path, write_text
from .file_names import joined, run_stem, safe_name
from .plot_comparison import COMPARISON_PLOT
from .study import CAMERAS, KEPT, Study
from .study.plan import load_case_cached
from .tables import Table, all_tables
from .workers import worker_pool

SPEED_MARGIN_PCT = 80.0  # spec/welding.md criterion 3: 20 % margin on the joint speeds


def dumps(data: dict) -> str:
    """Deterministic JSON: sorted keys, no NaN (weldcpp.study rounds floats and maps
    non-finite values to null)."""
    return json.dumps(data, sort_keys=True, indent=1, allow_nan=False) + "\n"


# --- plots -----------------------------------------------------------------------------

def profile_choices(study: Study) -> dict[tuple, tuple]:
    """Per (case, robot, base, seam): the run key whose best posture is plotted, the best
    over the kept cameras (value, then lower torques and speeds), else over free."""
    best_rec = {(r["case"], r["robot"], r["base"], r["seam"], r["camera"]): r for r in study.records if r["best"]}
    out = {}
    for cams in (CAMERAS, KEPT):  # kept overrides free where it has a posture
        for run in study.runs:
            key = (run["case"], run["robot"], run["base"], run["seam"], run["camera"])
            if run["camera"] not in cams or key not in study.profiles:
                continue
            b = best_rec.get(key, {})
            rank = (-run["value"], b.get("tau_mean_pct") or math.inf, b.get("qd_mean_pct") or math.inf,
                    CAMERAS.index(run["camera"]))
            k4 = key[:4]
            if k4 not in out or out[k4][0] > rank or out[k4][2] != cams:
                out[k4] = (rank, key, cams)
    return {k: v[1] for k, v in sorted(out.items())}


@dataclass(frozen=True)
class PlotTask:
    """One call drawing plots: ``fn(args)`` writes ``outs`` (each atomically) and returns them."""

    fn: Callable
    args: tuple
    outs: tuple[Path, ...]

    def __call__(self) -> list[Path]:
        return self.fn(self.args)


def _plot_profile(args) -> list[Path]:
    from .profiles import draw_profiles

    out, profile, title, margin, root = args
    with atomic_path(out, root) as tmp:
        draw_profiles(profile, title, tmp, speed_margin_pct=margin)
    return [Path(out)]


def _plot_case(args) -> list[Path]:
    """A case's pictures, one per robot, drawn on one figure (weldcpp.plot.draw_case_pictures)."""
    import matplotlib

    from .plot import CasePicture, draw_case_pictures

    case_file, pictures, root = args
    cmap = matplotlib.colormaps["RdYlGn"]
    with contextlib.ExitStack() as files:
        tmps = [files.enter_context(atomic_path(out, root)) for out, *_ in pictures]
        draw_case_pictures(load_case_cached(case_file), [
            CasePicture(tmp, {b: cmap(0.05 + 0.9 * v) for b, v in colours_values.items()}, notes, title)
            for tmp, (_, colours_values, notes, title) in zip(tmps, pictures)])
    return [Path(out) for out, *_ in pictures]


def plot_tasks(study: Study, out_dir: str | Path) -> list[PlotTask]:
    """The study's plots: one task per profile plot, one per case for its pictures."""
    out_dir = Path(out_dir)
    paths = study.case_paths
    tasks = []
    for (case, robot, base, seam), key in profile_choices(study).items():
        p = study.profiles[key]
        crit = next(r["criterion"] for r in study.runs if r["case"] == case)
        margin = SPEED_MARGIN_PCT if crit == "max_cartesian_speed" else None
        title = f"{case}, {robot}, base {base}, seam {seam}, camera {key[4]}: best posture {p['label']}"
        out = out_dir / "plots" / f"{run_stem(case, robot, base, seam)}.png"  # issue 30: names are not paths
        tasks.append(PlotTask(_plot_profile, (out, p, title, margin, out_dir), (out,)))
    # Case pictures: one per (case, robot); a base's colour is its criterion value (camera
    # kept) over the best of both robots' bases in that case (red 0, green the best).
    for case in paths:
        entries = [e for e in study.bases if e["case"] == case]
        top = max((e["kept"]["value"] for e in entries), default=0.0)
        pictures = []
        for robot in sorted({e["robot"] for e in entries}):
            mine = [e for e in entries if e["robot"] == robot]
            values = {e["base"]: (e["kept"]["value"] / top if top > 0 else 0.0) for e in mine}
            unit = next(s["unit"] for s in study.summary if s["case"] == case)
            notes = {e["base"]: f"{e['kept']['value']:.3g}" for e in mine}
            title = f"{robot}: bases coloured by the criterion, camera kept ({unit}; red 0, green the best)"
            pictures.append((out_dir / "plots" / f"{joined(case, robot)}_bases.png", values, notes, title))
        if pictures:
            tasks.append(PlotTask(_plot_case, (paths[case], pictures, out_dir), tuple(p[0] for p in pictures)))
    return tasks


def _plot_comparison(study: Study, out: Path, root: Path) -> Path:
    from .plot_comparison import draw_comparison, optimum_values

    with atomic_path(out, root) as tmp:
        draw_comparison(study.comparison, tmp, optimum_values(study.placement))
    return out


def _draw(tasks: list[PlotTask]) -> list[list[Path]]:
    return [t() for t in tasks]


def _report_done(progress, n: int, future) -> None:
    """A chunk's callback (in the pool's thread): its n files count once they are written."""
    if not future.cancelled() and future.exception() is None:
        progress(n)


class Plotting:
    """The plot tasks drawn in a pool of worker processes, which may go on with other work
    meanwhile (the study's closest-parameter search, queued behind them: issue 11). The
    longest tasks (the case pictures) go first and two tasks make a chunk, so that no
    worker is left with a long tail; :meth:`files` waits for them and returns the files in
    task order. ``progress(n)`` is called as each chunk's n files are written."""

    def __init__(self, tasks: list[PlotTask], pool, progress=None):
        self.tasks = tasks
        order = sorted(range(len(tasks)), key=lambda i: tasks[i].fn is not _plot_case)
        self._chunks = [order[k:k + 2] for k in range(0, len(order), 2)]
        self._futures = [pool.submit(_draw, [tasks[i] for i in c]) for c in self._chunks]
        if progress:
            for f, c in zip(self._futures, self._chunks):
                f.add_done_callback(partial(_report_done, progress, sum(len(tasks[i].outs) for i in c)))

    def files(self) -> list[Path]:
        drawn = [None] * len(self.tasks)
        for f, c in zip(interrupts.checked(self._futures), self._chunks):
            for i, paths in zip(c, f.result()):
                drawn[i] = paths
        return [p for paths in drawn for p in paths]


def draw_plots(study: Study, out_dir: str | Path, jobs: int = 1, progress=None) -> list[Path]:
    """Draw the study's plots (in a pool of ``jobs`` workers when jobs > 1; the study's CLI
    draws them in its own pool with :class:`Plotting`); returns the files in
    :func:`plot_tasks` order."""
    tasks = plot_tasks(study, out_dir)
    if jobs <= 1:
        files = []
        for t in interrupts.checked(tasks):
            files += t()
            if progress:
                progress(len(t.outs))
        return files
    with worker_pool(jobs) as own:  # stops its workers on an interrupt
        return Plotting(tasks, own, progress).files()


# --- the report ------------------------------------------------------------------------

def study_tables(data: dict) -> dict[str, list[Table]]:
    """The report's tables (weldcpp.tables.all_tables), then, with ``weldcpp study
    --placement``, the placement section's under "placement"."""
    tables = all_tables(data)
    if data.get("placement"):
        from .placement.study_section import placement_tables  # only the --placement study needs it

        tables["placement"] = placement_tables(data)
    if data.get("sensitivity"):
        from .sensitivity.study_section import sensitivity_tables  # only the --sensitivity study needs it

        tables["sensitivity"] = sensitivity_tables(data)
    return tables


def markdown(study: Study, tables: dict[str, list[Table]], plots: list[str]) -> str:
    data = study.to_json()
    s = study.settings
    lines = ["# weldcpp study", "",
             (f"Cases {', '.join(s['cases'])}; robots {', '.join(s['robots'])}; cameras {', '.join(s['cameras'])}; "
             f"bases {s['bases'] if isinstance(s['bases'], str) else ', '.join(s['bases'])}; "
             f"seams {s['seams'] if isinstance(s['seams'], str) else ', '.join(s['seams'])}; "
             f"free spin every {s['spin_step_deg']:g} deg."), "",
             ("Criteria and figures as the README (\"The study\") and docs/feasibility.md define them; percentages of the joint limits; joints "
             "numbered from 1; the first failure is the one that ends the best posture's longest feasible part. "
             "\"camera kept\" is the best of front and behind, \"free\" the best of all three options."), ""]
    # issue 28: the verdict first (the summary's ranking), then the details.
    ranking = next((t for t in tables["summary"] if t.name == "ranking"), None)
    if ranking is not None:
        from .report_html import verdict_pictures

        lines += ["## Verdict", "", ranking.markdown(), ""]
        pics = verdict_pictures(data, [Path(p) for p in plots])
        if pics:
            lines += ["Pictures (the winner's bases): " + ", ".join(f"[{p.stem}](plots/{p.name})" for p in pics), ""]
    for case, tabs in tables.items():
        if case in ("summary", "placement", "sensitivity"):
            continue
        title = load_case_cached(study.case_paths[case]).title
        crit = next(r["criterion"] for r in data["runs"] if r["case"] == case)
        seams = next((e["seams"] for e in data["bases"] if e["case"] == case), [])
        lines += [f"## {case}: {title}", "", f"Criterion: `{crit}`, judged on seams {', '.join(seams)}.", ""]
        for t in tabs:
            lines += [t.markdown(), ""]
        pics = [p for p in plots if Path(p).name.startswith(safe_name(case) + "_")]
        if pics:
            lines += ["Plots: " + ", ".join(f"[{Path(p).stem}](plots/{Path(p).name})" for p in pics), ""]
    lines += ["## Summary", ""]
    for t in tables["summary"]:
        lines += [t.markdown(), ""]
    if any(Path(p).name == COMPARISON_PLOT for p in plots):
        lines += [f"Plot: [the criteria of every robot per case](plots/{COMPARISON_PLOT})", ""]
    if "placement" in tables:  # weldcpp study --placement (spec/placement.md)
        lines += ["## Robustness and best placement", ""]
        for t in tables["placement"]:
            lines += [t.markdown(), ""]
        maps = [f"placement_{joined(w['case'], w['base'])}" for w in data["placement"]["sweeps"]]
        lines += ["Heat maps (every robot, camera kept): " + ", ".join(f"[{m}](plots/{m}.png)" for m in maps), ""]
    if "sensitivity" in tables:  # weldcpp study --sensitivity (docs/sensitivity.md)
        lines += ["## What each verdict depends on", ""]
        for t in tables["sensitivity"]:
            lines += [t.markdown(), ""]
        pics = [Path(p).name for p in plots if Path(p).name.startswith("sensitivity_")]
        if pics:
            lines += ["Plots: " + ", ".join(f"[{Path(p).stem}](plots/{p})" for p in pics), ""]
    return "\n".join(lines).rstrip() + "\n"


def write_report(study: Study, out_dir: str | Path, *, jobs: int = 1, plots: bool | list[Path] = True,
                 progress=None, links_3d: dict[tuple, str] | None = None, extra_plots=()) -> list[Path]:
    """Write every output of ``study`` into ``out_dir``; returns the files written.
    ``plots``: draw them (True), leave them out (False), or the files of plots drawn already
    (:class:`Plotting`), which study.md and study.html then show. ``extra_plots``: drawn by
    another section (--sensitivity), shown as well.
    ``links_3d``: run key -> its 3D page relative to ``out_dir`` (study.html links them)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if isinstance(plots, list):  # drawn already (Plotting, alongside other work)
        written = list(plots)
    else:
        written = draw_plots(study, out_dir, jobs, progress) if plots else []
    if plots is not False and study.comparison:
        # The robots' criteria per case: drawn last, as it needs the comparison, which needs
        # the relaxed counts and, with --placement, the optima.
        written.append(_plot_comparison(study, out_dir / "plots" / COMPARISON_PLOT, out_dir))
    written += [Path(p) for p in extra_plots]
    tables = study_tables(study.to_json())
    for tabs in tables.values():
        for t in tabs:
            written.append(write_text(out_dir / "tables" / f"{t.name}.csv", t.csv(), out_dir))
    pngs = [p for p in written if p.suffix == ".png"]
    written.append(write_text(out_dir / "study.md", markdown(study, tables, [str(p) for p in pngs]), out_dir))
    from .report_html import document  # issue 13: the same report as one self-contained page

    titles = {c: load_case_cached(f).title for c, f in study.case_paths.items()}
    titles.update(placement="Robustness and best placement", sensitivity="What each verdict depends on")
    written.append(write_text(out_dir / "study.html", document(study.to_json(), titles, tables, pngs, links_3d),
                              out_dir))
    written.append(write_text(out_dir / "study.json", dumps(study.to_json()), out_dir))
    return written


def relative_text(study: Study) -> str:
    """The relative-performance table as Markdown, for the terminal."""
    return next(t for t in all_tables(study.to_json())["summary"] if t.name == "relative").markdown()
