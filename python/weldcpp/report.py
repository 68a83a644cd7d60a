"""Write a study's outputs into a directory, each file atomically (weldcpp.atomic):
plots/*.png (joint profiles of the best postures, case pictures with the bases coloured
by result), tables/*.csv, study.md, study.html (weldcpp.report_html), and study.json last, so that a study.json on disk means
a finished study."""

from __future__ import annotations

import json
import math
from pathlib import Path

from . import interrupts
from .atomic import atomic_path, write_text
from .study import CAMERAS, KEPT, Study, _load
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


def _plot_profile(task) -> str:
    from .profiles import draw_profiles

    out, profile, title, margin = task
    with atomic_path(out) as tmp:
        draw_profiles(profile, title, tmp, speed_margin_pct=margin)
    return str(out)


def _plot_case(task) -> str:
    import matplotlib

    from .plot import draw_case

    out, case_file, colours_values, notes, title = task
    cmap = matplotlib.colormaps["RdYlGn"]
    colours = {b: cmap(0.05 + 0.9 * v) for b, v in colours_values.items()}
    with atomic_path(out) as tmp:
        draw_case(_load(case_file), tmp, base_colours=colours, base_notes=notes, title=title)
    return str(out)


def plot_tasks(study: Study, out_dir: str | Path) -> list:
    out_dir = Path(out_dir)
    paths = study.case_paths
    tasks = []
    for (case, robot, base, seam), key in profile_choices(study).items():
        p = study.profiles[key]
        crit = next(r["criterion"] for r in study.runs if r["case"] == case)
        margin = SPEED_MARGIN_PCT if crit == "max_cartesian_speed" else None
        title = f"{case}, {robot}, base {base}, seam {seam}, camera {key[4]}: best posture {p['label']}"
        tasks.append((_plot_profile, (out_dir / "plots" / f"{case}_{robot}_{base}_seam{seam}.png", p, title, margin)))
    # Case pictures: one per (case, robot); a base's colour is its criterion value (camera
    # kept) over the best of both robots' bases in that case (red 0, green the best).
    for case in paths:
        entries = [e for e in study.bases if e["case"] == case]
        top = max((e["kept"]["value"] for e in entries), default=0.0)
        for robot in sorted({e["robot"] for e in entries}):
            mine = [e for e in entries if e["robot"] == robot]
            values = {e["base"]: (e["kept"]["value"] / top if top > 0 else 0.0) for e in mine}
            unit = next(s["unit"] for s in study.summary if s["case"] == case)
            notes = {e["base"]: f"{e['kept']['value']:.3g}" for e in mine}
            title = f"{robot}: bases coloured by the criterion, camera kept ({unit}; red 0, green the best)"
            tasks.append((_plot_case, (out_dir / "plots" / f"{case}_{robot}_bases.png", paths[case], values, notes,
                                       title)))
    return tasks


def _call(task):
    fn, args = task
    return fn(args)


# --- the report ------------------------------------------------------------------------

def markdown(study: Study, tables: dict[str, list[Table]], plots: list[str]) -> str:
    data = study.to_json()
    s = study.settings
    lines = ["# weldcpp study", "",
             (f"Cases {', '.join(s['cases'])}; robots {', '.join(s['robots'])}; cameras {', '.join(s['cameras'])}; "
             f"bases {s['bases'] if isinstance(s['bases'], str) else ', '.join(s['bases'])}; "
             f"seams {s['seams'] if isinstance(s['seams'], str) else ', '.join(s['seams'])}; "
             f"free spin every {s['spin_step_deg']:g} deg."), "",
             ("Criteria and figures as spec/welding.md defines them; percentages of the joint limits; joints "
             "numbered from 1; the first failure is the one that ends the best posture's longest feasible part. "
             "\"camera kept\" is the best of front and behind, \"free\" the best of all three options."), ""]
    for case, tabs in tables.items():
        if case in ("summary", "placement"):
            continue
        title = _load(study.case_paths[case]).title
        crit = next(r["criterion"] for r in data["runs"] if r["case"] == case)
        seams = next((e["seams"] for e in data["bases"] if e["case"] == case), [])
        lines += [f"## {case}: {title}", "", f"Criterion: `{crit}`, judged on seams {', '.join(seams)}.", ""]
        for t in tabs:
            lines += [t.markdown(), ""]
        pics = [p for p in plots if Path(p).name.startswith(case + "_")]
        if pics:
            lines += ["Plots: " + ", ".join(f"[{Path(p).stem}](plots/{Path(p).name})" for p in pics), ""]
    lines += ["## Summary", ""]
    for t in tables["summary"]:
        lines += [t.markdown(), ""]
    if "placement" in tables:  # weldcpp study --placement (spec/placement.md)
        lines += ["## Robustness and best placement", ""]
        for t in tables["placement"]:
            lines += [t.markdown(), ""]
        maps = [f"placement_{w['case']}_{w['base']}" for w in data["placement"]["sweeps"]]
        lines += ["Heat maps (both robots, camera kept): " + ", ".join(f"[{m}](plots/{m}.png)" for m in maps), ""]
    return "\n".join(lines).rstrip() + "\n"


def write_report(study: Study, out_dir: str | Path, *, jobs: int = 1, plots: bool = True, progress=None,
                 links_3d: dict[tuple, str] | None = None) -> list[Path]:
    """Write every output of ``study`` into ``out_dir``; returns the files written.
    ``links_3d``: run key -> its 3D page relative to ``out_dir`` (study.html links them)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    if plots:
        tasks = plot_tasks(study, out_dir)
        if jobs > 1:
            # The case pictures first (3D, about twice a profile's time) and two plots a
            # chunk, so that no worker is left with a long tail (issue 11: 0.5 s less
            # than chunks of 9 in list order on 2 workers); written in list order.
            order = sorted(range(len(tasks)), key=lambda i: tasks[i][0] is not _plot_case)
            drawn = [None] * len(tasks)
            with worker_pool(jobs) as pool:  # stops its workers on an interrupt
                for i, p in zip(order, interrupts.checked(pool.map(_call, [tasks[i] for i in order], chunksize=2))):
                    drawn[i] = Path(p)
                    if progress:
                        progress(1)
            written += drawn
        else:
            for t in interrupts.checked(tasks):
                written.append(Path(_call(t)))
                if progress:
                    progress(1)
    tables = all_tables(study.to_json())
    for tabs in tables.values():
        for t in tabs:
            written.append(write_text(out_dir / "tables" / f"{t.name}.csv", t.csv()))
    pngs = [p for p in written if p.suffix == ".png"]
    written.append(write_text(out_dir / "study.md", markdown(study, tables, [str(p) for p in pngs])))
    from .report_html import document  # issue 13: the same report as one self-contained page

    titles = {c: _load(f).title for c, f in study.case_paths.items()}
    written.append(write_text(out_dir / "study.html", document(study.to_json(), titles, tables, pngs, links_3d)))
    written.append(write_text(out_dir / "study.json", dumps(study.to_json())))
    return written


def relative_text(study: Study) -> str:
    """The relative-performance table as Markdown, for the terminal."""
    return next(t for t in all_tables(study.to_json())["summary"] if t.name == "relative").markdown()
