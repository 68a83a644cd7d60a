"""STEP import and seam detection (issue 29): the bundled case 5 (beam, stiffener, floor) and
a synthetic assembly of N parts (N/2 T-joints, a base plate and an upright each, on a grid
with gaps between them, so that no two stations touch).

For each: reading the STEP file, finding the seams with the bounding-box pruning of pairs
(weldcpp.cad.find_seams), and, as the baseline, every pair searched (``every_pair=True``:
the same seams, each pair's edges and faces tried). The baseline on the large assembly
runs on its first --baseline-parts parts only (it is quadratic), and its time per pair is
scaled to all pairs. Best of --repeat runs, CPU time of this process, with the machine's
load (uptime) before and after.

    .venv/bin/python benchmarks/bench_cad.py [--parts 200] [--baseline-parts 40] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import weldcpp
from common import best_s
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
from OCP.gp import gp_Pnt
from weldcpp.cad import Part, case_parts, find_seams, read_step, write_step

PITCH_M = 0.5  # between stations: 0.1 m of gap round each 0.4 x 0.3 m base plate


def _box(x0, y0, z0, dx, dy, dz):
    return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), dx, dy, dz).Shape()


def stations(n_parts: int) -> list[Part]:
    parts = []
    side = max(1, round((n_parts // 2) ** 0.5))
    for k in range(n_parts // 2):
        x, y = (k % side) * PITCH_M, (k // side) * PITCH_M
        parts.append(Part(f"plate_{k}", _box(x, y, 0.0, 0.4, 0.3, 0.012)))
        parts.append(Part(f"upright_{k}", _box(x + 0.05, y + 0.1, 0.012, 0.25, 0.01, 0.2)))
    return parts


def _load() -> str:
    return "load {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def measure(name: str, parts: list[Part], baseline_parts: int, repeat: int, folder: Path) -> list[str]:
    path = folder / f"{name}.step"
    write_step(parts, path)
    read = best_s(lambda: read_step(path), repeat, time.process_time)
    solids = read_step(path)
    found = []
    pruned = best_s(lambda: found.append(len(find_seams(solids))), repeat, time.process_time)
    subset = solids[:baseline_parts]
    every = best_s(lambda: find_seams(subset, every_pair=True), repeat, time.process_time)
    pairs_subset = len(subset) * (len(subset) - 1)
    pairs_all = len(solids) * (len(solids) - 1)
    every_all = every / pairs_subset * pairs_all
    assert len(find_seams(subset, every_pair=True)) == len(find_seams(subset))  # the same seams
    scaled = "" if len(subset) == len(solids) else f" (from {len(subset)} parts)"
    return [f"| {name} | {len(solids)} | {found[0]} | {read:.3f} | {pruned:.3f} | {every_all:.3f}{scaled} | "
            + f"{every_all / pruned:.1f} |"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=200)
    ap.add_argument("--baseline-parts", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"# weldcpp.cad: STEP import and seam detection, CPU s (best of {args.repeat}); before: {_load()}")
    print("| assembly | parts | seams | read STEP s | find seams s (pruned) | every pair s | every pair / pruned |")
    print("|---|---|---|---|---|---|---|")
    case5 = case_parts(weldcpp.cases.load_case(next(p for p in weldcpp.cases.bundled() if p.name.startswith("case5"))))
    with tempfile.TemporaryDirectory() as tmp:
        for line in measure("case5", case5, len(case5), args.repeat, Path(tmp)):
            print(line)
        for line in measure(f"stations_{args.parts}", stations(args.parts), args.baseline_parts, args.repeat,
                            Path(tmp)):
            print(line)
    print(f"# after: {_load()}")


if __name__ == "__main__":
    main()
