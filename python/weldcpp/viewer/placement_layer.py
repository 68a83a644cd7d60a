"""The placement heat map of a study (spec/placement.md "Heat maps"), read from study.json
and drawn on the mount surface. Its source is `weldcpp study --placement`: the section
weldcpp.placement.study_section writes ({"sweeps": [...]}, each robot's "cells", made by
weldcpp.placement.report.record). The format belongs to the placement module (issue 12);
this reads any top-level section whose name holds "placement", and also, per entry with
"case", "robot" and "base":
- "cells": [{"xyz_m": [x, y, z], "value": v}, ...]  (world positions on the mount), or
- "grid": {"u_m": [...], "v_m": [...], "values": [[...]]}  (offsets along the base's own
  x and y axes on a plane mount).
Anything else is no heat map, and the viewer says so (the line ``draw`` returns)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np


def _entries(data: dict) -> list[dict]:
    out = []
    for key, section in data.items():
        if "placement" not in key.lower():
            continue
        items = section if isinstance(section, list) else section.get("entries", []) if isinstance(section, dict) else []
        out += [e for e in items if isinstance(e, dict)]
        # The study's own section (weldcpp.placement.study_section): its sweeps, one entry
        # per robot with the cells' world positions.
        for sw in section.get("sweeps", []) if isinstance(section, dict) else []:
            for robot, r in (sw.get("robots") or {}).items() if isinstance(sw, dict) else []:
                if isinstance(r, dict) and r.get("cells"):
                    out.append({"case": sw.get("case"), "robot": robot, "base": sw.get("base"), "cells": r["cells"]})
    return out


def read(study_dir: str | Path) -> list[dict]:
    """The placement entries of ``study_dir``/study.json ([] when it has none); a missing
    or unreadable study.json is a ValueError naming the file."""
    f = Path(study_dir) / "study.json"
    try:
        data = json.loads(f.read_text())
    except OSError as e:
        raise ValueError(f"--study {study_dir}: cannot read {f} ({e.strerror})") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"--study {study_dir}: {f} is not valid JSON ({e.msg}, line {e.lineno})") from None
    return _entries(data)


def cells(entries: list[dict], case: str, robot: str, base: str, base_pose: np.ndarray):
    """(positions (K, 3), values (K,), step in m) of the (case, robot, base) heat map, or None."""
    for e in entries:
        if (e.get("case"), e.get("robot"), e.get("base")) != (case, robot, base):
            continue
        if isinstance(e.get("cells"), list) and e["cells"]:
            pts = np.array([c["xyz_m"] for c in e["cells"]], float)
            vals = np.array([c["value"] for c in e["cells"]], float)
            d = np.linalg.norm(pts[:, None] - pts[None], axis=2) + np.eye(len(pts)) * 1e9
            return pts, vals, float(d.min()) if len(pts) > 1 else 0.05
        g = e.get("grid")
        if isinstance(g, dict) and {"u_m", "v_m", "values"} <= set(g):
            u, v, vals = np.asarray(g["u_m"], float), np.asarray(g["v_m"], float), np.asarray(g["values"], float)
            # Offsets along the base's own x and y (a plane mount, spec/placement.md).
            pts = np.array([(base_pose @ np.array([x, y, 0.0, 1.0]))[:3] for x in u for y in v])
            step = float(np.min(np.diff(u))) if len(u) > 1 else 0.05
            return pts, vals.reshape(-1), step
    return None


def colours(values: np.ndarray) -> np.ndarray:
    """RdYlGn over [0, max]: red 0, green the best (as the study's base pictures)."""
    import matplotlib

    top = float(np.nanmax(values)) if values.size else 0.0
    x = np.where(np.isfinite(values), values / top if top > 0 else 0.0, 0.0)
    rgba = matplotlib.colormaps["RdYlGn"](0.05 + 0.9 * x)
    return (255 * rgba[:, :3]).astype(np.uint8)


def draw(scene, entries: list[dict], run) -> str:
    """Draw the heat map of ``run``'s (case, robot, base) if the entries hold one; returns
    one line saying what was drawn or why nothing was."""
    got = cells(entries, run.case.id, run.robot, run.base, run.base_pose)
    node = "/placement"
    scene.remove_by_name(node)
    if got is None:
        return (f"no placement results for {run.case.id} {run.robot} base {run.base} in the study: "
                "no heat map drawn")
    pts, vals, step = got
    # Lifted 2 mm off the mount along the base's z (the surface normal) so it is not hidden.
    lift = run.base_pose[:3, 2] * 0.002
    scene.add_point_cloud(f"{node}/cells", (pts + lift).astype(np.float32), colours(vals),
                          point_size=max(step, 1e-3) * math.sqrt(0.8), point_shape="square", precision="float32")
    return f"placement heat map: {len(vals)} placements around base {run.base} (red 0, green the best)"


__all__ = ["cells", "colours", "draw", "read"]
