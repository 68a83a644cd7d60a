"""What a placement sweep writes (spec/placement.md "Heat maps"): a Markdown table of the
grid, a JSON record and a heat map PNG per (case, base), every robot side by side on one
colour scale, the paper's base and the optimum marked, fragile cells hatched. Every file
is written atomically (weldcpp.atomic).

The record's comparison (weldcpp.placement.sweep): "reference", the robot the others are
compared with (None with one robot); "share", {robot: {"win", "tie", "loss"}} and
"verdicts", {robot: {"at_base", "neighbourhood", "optimum", "fragile"}}, for every robot but
the reference (None when there is none to compare)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..atomic import atomic_path, write_text
from ..file_names import joined
from ..rounding import round_float
from .neighbourhood import fragile_cells
from .sweep import PlacementSweep

# What `weldcpp place` writes per (case, base) (write_outputs): weldcpp.results_dir's
# patterns for the files of its folder.
OUTPUTS = ("placement_*.md", "placement_*.json", "placement_*.png")


def record(s: PlacementSweep) -> dict:
    """The sweep as JSON-ready data (floats rounded as in study.json)."""
    du, dv = s.mount.units
    out = {"case": s.case, "base": s.base, "criterion": s.criterion, "unit": s.unit, "mount": s.mount.object,
           "mount_kind": s.mount.kind, "u_unit": du, "v_unit": dv, "seams": s.seams, "cameras": s.cameras,
           "u": [round_float(x) for x in s.u], "v": [round_float(x) for x in s.v], "robots": {},
           "reference": s.reference if s.verdicts else None,
           "share": {r: {k: round_float(x) for k, x in sh.items()} for r, sh in s.share.items()} or None,
           "verdicts": s.verdicts or None}
    for name, rp in s.robots.items():
        r = {"values": [[round_float(x) for x in row] for row in rp.values],
             "base_infeasible": [[bool(x == "base") for x in row] for row in rp.reasons],
             "fragile_cells": fragile_cells(rp.values).tolist(),
             # Where each cell's base is in the world, for the viewer's heat map (issue 13).
             "cells": [{"xyz_m": [round_float(x) for x in s.mount.pose(float(u), float(v))[:3, 3]],
                        "value": round_float(rp.values[i][j])}
                       for i, u in enumerate(s.u) for j, v in enumerate(s.v)],
             **{k: (round_float(x) if isinstance(x, float) else x) for k, x in rp.figures.items()}}
        if rp.optimum is not None:
            o = rp.optimum
            r["optimum"] = {"u": round_float(o.u), "v": round_float(o.v), "value": round_float(o.value),
                            "rechecked_value": round_float(rp.optimum_rechecked), "evaluations": o.evaluations,
                            "generations": o.generations, "base_xyz_m": [round_float(x) for x in rp.optimum_xyz]}
        out["robots"][name] = r
    return out


def table(s: PlacementSweep, robot: str) -> str:
    """One robot's grid as Markdown: rows u, columns v; "base" marks infeasible placements,
    * fragile cells, [ ] the case's base."""
    du, dv = s.mount.units
    rp = s.robots[robot]
    frag = fragile_cells(rp.values)
    head = f"| u [{du}] \\ v [{dv}] | " + " | ".join(f"{x:+.3g}" for x in s.v) + " |"
    rows = [head, "|---" * (len(s.v) + 1) + "|"]
    for i, u in enumerate(s.u):
        cells = []
        for j in range(len(s.v)):
            text = "base" if rp.reasons[i, j] == "base" else f"{rp.values[i, j]:.3g}"
            text += "*" if frag[i, j] else ""
            cells.append(f"[{text}]" if (i, j) == s.centre else text)
        rows.append(f"| {u:+.3g} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def summary_lines(s: PlacementSweep) -> list[str]:
    lines = []
    for name, rp in s.robots.items():
        f = rp.figures
        line = (f"{s.case} base {s.base} {name}: {s.criterion} at the case's base {f['at_base']:.4g} {s.unit}"
                f"{' (fragile)' if f['fragile'] else ''}; neighbourhood median {f['median']:.4g} "
                f"(10-90 %: {f['p10']:.4g}-{f['p90']:.4g})")
        if rp.optimum is not None:
            o = rp.optimum
            du, dv = s.mount.units
            line += (f"; optimum {rp.optimum_rechecked:.4g} at u = {o.u:+.4g} {du}, v = {o.v:+.4g} {dv} "
                     f"({o.evaluations} placements tried)")
        lines.append(line)
    for name, v in s.verdicts.items():
        sh = s.share[name]
        lines.append(f"{name} vs {s.reference}: at the case's base {v['at_base']}, neighbourhood "
                     f"{v['neighbourhood']} ({name} wins {100 * sh['win']:.0f} %, ties {100 * sh['tie']:.0f} %, "
                     f"loses {100 * sh['loss']:.0f} % of the placements)"
                     + (f", optimum {v['optimum']}" if "optimum" in v else "")
                     + ("; the verdict is fragile" if v.get("fragile") else ""))
    return lines


def verdict_table(s: PlacementSweep) -> str:
    """Each robot against the reference as Markdown ("" with none to compare): the verdicts
    at the paper's base, over the neighbourhood and at the optima, the shares of the grid."""
    if not s.verdicts:
        return ""
    rows = ["| robot | reference | at_base | neighbourhood | optimum | win | tie | loss | fragile |",
            "|---" * 9 + "|"]
    for name, v in s.verdicts.items():
        sh = s.share[name]
        rows.append(f"| {name} | {s.reference} | {v['at_base']} | {v['neighbourhood']} | {v.get('optimum', '–')} | "
                    + " | ".join(f"{100 * sh[k]:.0f} %" for k in ("win", "tie", "loss"))
                    + f" | {'yes' if v['fragile'] else 'no'} |")
    return "\n".join(rows)


def heat_map(s: PlacementSweep, out: str | Path, root: str | Path | None = None) -> Path:
    """Every robot side by side, one colour scale (0 to the largest value of any); written
    under ``root``, if given (weldcpp.atomic)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    names = list(s.robots)
    top = max(float(np.max(rp.values)) for rp in s.robots.values()) or 1.0
    du, dv = s.mount.units
    lu, lv = s.mount.labels
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names) + 1, 4.6), squeeze=False,
                             constrained_layout=True)
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="lightgrey")  # set_bad is to be deprecated
    hu = (s.u[1] - s.u[0]) / 2 if len(s.u) > 1 else 0.025
    hv = (s.v[1] - s.v[0]) / 2 if len(s.v) > 1 else 0.025
    image = None
    for ax, name in zip(axes[0], names):
        rp = s.robots[name]
        shown = np.ma.masked_where(rp.reasons == "base", rp.values)
        image = ax.imshow(shown.T, origin="lower", cmap=cmap, vmin=0, vmax=top, aspect="auto",
                          extent=(s.u[0] - hu, s.u[-1] + hu, s.v[0] - hv, s.v[-1] + hv))
        for i, j in zip(*np.nonzero(fragile_cells(rp.values))):
            ax.add_patch(Rectangle((s.u[i] - hu, s.v[j] - hv), 2 * hu, 2 * hv, fill=False, hatch="///",
                                   edgecolor="white", linewidth=0))
        ax.plot([0], [0], marker="*", markersize=15, color="red", markeredgecolor="black", linestyle="none",
                label="case's base", zorder=4)  # above the optimum where they coincide
        title = f"{name}: median {rp.figures['median']:.3g}"
        if rp.optimum is not None:
            o = rp.optimum
            x = float(np.clip(o.u, s.u[0] - hu, s.u[-1] + hu))
            y = float(np.clip(o.v, s.v[0] - hv, s.v[-1] + hv))
            inside = (x, y) == (o.u, o.v)
            ax.plot([x], [y], marker="P" if inside else ">", markersize=12, color="orange", markeredgecolor="black",
                    linestyle="none", clip_on=False, zorder=3,
                    label="optimum" if inside else f"optimum (off the grid: {o.u:+.3g} {du}, {o.v:+.3g} {dv})")
            title += f", optimum {rp.optimum_rechecked:.3g}"
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"{lu} [{du}]")
        ax.set_ylabel(f"{lv} [{dv}]")
        ax.legend(loc="upper left", fontsize=7, framealpha=0.8)
    fig.colorbar(image, ax=list(axes[0]), label=f"{s.criterion} [{s.unit}]")
    fig.suptitle(f"{s.case} base {s.base} on {s.mount.object}: hatched = fragile (one step changes it > 25 %), "
                 "grey = base off the face or overlapping", fontsize=9)
    with atomic_path(out, root) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return Path(out)


def write_outputs(s: PlacementSweep, out_dir: str | Path) -> list[Path]:
    """placement_CASE_BASE.{md,json,png} in ``out_dir``."""
    out_dir = Path(out_dir)
    stem = placement_stem(s.case, s.base)
    md = [f"# {s.case} base {s.base}: placements on {s.mount.object} ({s.mount.kind})", "",
          *summary_lines(s), ""]
    if s.verdicts:
        md += [verdict_table(s), ""]
    for name in s.robots:
        md += [f"## {name}", "", table(s, name), ""]
    png = heat_map(s, out_dir / f"{stem}.png", out_dir)
    return [write_text(out_dir / f"{stem}.md", "\n".join(md), out_dir),
            write_text(out_dir / f"{stem}.json", json.dumps(record(s), sort_keys=True, indent=1) + "\n", out_dir), png]


def placement_stem(case: str, base: str) -> str:
    """The stem of a (case, base)'s placement files (issue 30: names are not paths)."""
    return f"placement_{joined(case, base)}"


__all__ = ["OUTPUTS", "heat_map", "placement_stem", "record", "summary_lines", "table", "verdict_table", "write_outputs"]
