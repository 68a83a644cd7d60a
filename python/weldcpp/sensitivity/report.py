"""What `weldcpp sensitivity` writes (spec/uncertainty.md "outputs"): sensitivity.json
(deterministic: sorted keys, floats rounded as in study.json), sensitivity.md (per case the
verdict at nominal, its share of the box and what flips it) and per case a plot: the
tornado of the one-at-a-time swings, or the Morris or Sobol indices. Every file is written
atomically (weldcpp.atomic)."""

from __future__ import annotations

import json
from pathlib import Path

from ..atomic import atomic_path, write_text
from ..file_names import safe_name

JSON, MARKDOWN = "sensitivity.json", "sensitivity.md"
STORE = "sensitivity_results.sqlite"
STORE_FILES = (STORE, STORE + "-journal")
# weldcpp.results_dir's patterns of what a run writes into --out.
OUTPUTS = (JSON, MARKDOWN, "plots")


def _winners(w: list[str]) -> str:
    return " = ".join(w) if w else "none"


def verdict(entry: dict) -> str:
    """One line: the winners at nominal, their share of the box, and the first flip."""
    w = entry["nominal"]["winners"]
    share = min((entry["share"][r] for r in w), default=entry["share"]["none"])
    pct = [f"{r} {v:+.0f} %" for r, v in entry["nominal"]["relative_pct"].items() if v is not None]
    text = (f"{_winners(w)} at nominal{' (' + ', '.join(pct) + ' vs ' + entry['reference'] + ')' if pct else ''}; "
            f"{'wins' if w else 'holds'} in {100 * share:.0f} % of the {entry['points']} points")
    flip = entry.get("flip")
    if entry["method"] == "oat":
        text += (f"; flipped first by {flip['parameter']} = {flip['value']:g} (nominal {flip['nominal']:g}, "
                 f"{100 * flip['change_of_range']:.0f} % of its range) to {_winners(flip['winners'])}"
                 if flip else "; no single parameter flips it within its range")
    return text


def markdown(data: dict) -> str:
    s = data["settings"]
    lines = [f"# Sensitivity ({s['method']}, robots {', '.join(s['robots'])}, reference {s['reference']})", "",
             ("What each verdict depends on: the criterion of every robot over the box of the uncertain "
              "parameters (docs/sensitivity.md)."), ""]
    for e in data["cases"]:
        lines += [f"## {e['case']}: {e['criterion']}", "", verdict(e), "",
                  "| parameter | scope | nominal | range | reason |", "|---|---|---|---|---|"]
        lines += [f"| {p['name']} | {p['scope']} | {p['nominal']:g} | {p['range'][0]:g} .. {p['range'][1]:g} | "
                  f"{p['reason']} |" for p in e["parameters"]]
        if e["method"] == "oat":
            robots = list(e["nominal"]["values"])
            lines += ["", "| parameter | value | " + " | ".join(robots) + " | winners |",
                      "|---|---|" + "---|" * len(robots) + "---|"]
            for row in e["oat"]:
                for i, x in enumerate(row["values"]):
                    lines.append(f"| {row['parameter']} | {x:g} | " +
                                 " | ".join(f"{row['criterion'][r][i]:g}" for r in robots) +
                                 f" | {_winners(row['winners'][i])} |")
        lines.append("")
    return "\n".join(lines)


def _series(entry: dict) -> list[tuple[str, str, float]]:
    """What a case's plot shows, one panel each: (label, key in the entry's outputs, nominal
    value in percent). Each robot's margin over the reference; a lone robot's criterion."""
    from .analyse import margin

    nom, ref = entry["nominal"]["values"], entry["reference"]
    others = [r for r in nom if r != ref]
    if not others:
        return [(f"{entry['criterion']} of {ref}, % of nominal", f"criterion:{ref}", 100.0)]
    return [(f"margin of {r} over {ref}, %", f"margin:{r}", 100 * margin(nom[r], nom[ref])) for r in others]


def _oat_swing(row: dict, key: str, nominal_value: float) -> list[float]:
    kind, robot = key.split(":")
    if kind == "margin":
        return [100 * x for x in row["margin"][robot]]
    ys = row["criterion"][robot]
    return [100 * y / nominal_value if nominal_value else 0.0 for y in ys]


def draw_case(entry: dict, out: Path, root: Path | None = None) -> None:
    """The case's plot (:func:`_series`): the swing per parameter over its values
    (one-at-a-time: a tornado, the widest on top, the nominal marked), or its Morris mu* or
    Sobol total order; written under ``root``, if given (weldcpp.atomic)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    series = _series(entry)
    fig = Figure(figsize=(6.5 * len(series), 0.5 * len(entry["parameters"]) + 1.8))
    FigureCanvasAgg(fig)  # a bare Figure with its own canvas: no pyplot state (as weldcpp.profiles)
    axes = fig.subplots(1, len(series), squeeze=False)[0]
    only = entry["nominal"]["values"][entry["reference"]]
    for ax, (label, key, nominal) in zip(axes, series):
        if entry["method"] == "oat":
            swings = {r["parameter"]: _oat_swing(r, key, only) for r in entry["oat"]}
            names = sorted(swings, key=lambda n: max(swings[n]) - min(swings[n]))
            for y, n in enumerate(names):
                ax.barh(y, max(swings[n]) - min(swings[n]), left=min(swings[n]), color="tab:blue")
            ax.axvline(nominal, color="k", lw=1)
            ax.margins(x=0.05)  # the nominal line stays visible at the edge of a swing
            ax.set_xlabel(label + " (line: nominal)")
        else:
            index = "mu_star" if entry["method"] == "morris" else "ST"
            values = {n: v[index] or 0.0 for n, v in entry[entry["method"]][key].items()}
            names = sorted(values, key=values.get)
            for y, n in enumerate(names):
                ax.barh(y, values[n], color="tab:blue")
            ax.set_xlabel(f"{index} of the {label.split(',')[0]}")
        ax.set_yticks(range(len(names)), names)
        ax.set_title(f"{entry['case']}: {entry['criterion']}")
    fig.tight_layout()
    with atomic_path(out, root) as tmp:
        fig.savefig(tmp, dpi=90)


def plot_name(case: str) -> str:
    return f"sensitivity_{safe_name(case)}.png"  # issue 30: names are not paths


def write_outputs(data: dict, out_dir: Path, plots: bool = True) -> list[Path]:
    """sensitivity.json, sensitivity.md and the plots into ``out_dir``; the paths written."""
    out_dir = Path(out_dir)
    written = [write_text(out_dir / JSON, json.dumps(data, indent=1, sort_keys=True) + "\n", out_dir),
               write_text(out_dir / MARKDOWN, markdown(data) + "\n", out_dir)]
    if plots:
        for e in data["cases"]:
            path = out_dir / "plots" / plot_name(e["case"])
            draw_case(e, path, out_dir)
            written.append(path)
    return written


__all__ = ["JSON", "MARKDOWN", "OUTPUTS", "STORE", "STORE_FILES", "draw_case", "markdown", "plot_name", "verdict",
           "write_outputs"]
