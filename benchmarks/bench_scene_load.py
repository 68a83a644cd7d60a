"""Loading a controller scene of N objects (issue 30: 100,000 objects took 95 s, quadratic):
check_seam's wall time on a scene of N spheres far from the robot and a one-row path, so
that reading the scene dominates. Best of --repeat runs per N, with the machine's load
(uptime) before and after.

    .venv/bin/python benchmarks/bench_scene_load.py CHECK_SEAM [CHECK_SEAM_BEFORE] [--sizes 10000 30000 100000]
        [--labels after before]

CHECK_SEAM: an examples/cpp build (tests/conftest.py builds one; bench_controller.py says
how). With a second binary the two are run alternately, size by size.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

import weldcpp
from weldcpp import export

ROW = "0.0,0.3,0.0,0.5,0.0,1.0,0.0,0.0"  # one tool pose: a sample, so that a check runs


def scene_with(n: int) -> dict:
    doc = export.scene_document(weldcpp.load_case(weldcpp.cases.bundled()[0]), "A", threads=1)
    doc["objects"] += [{"name": f"s{i}", "kind": "sphere", "radius_m": 0.01, "workpiece": False,
                        "pose": {"xyz_m": [50.0 + 0.05 * (i % 1000), 50.0 + 0.05 * (i // 1000), 0.0]}}
                       for i in range(n)]
    return doc


def best_s(check_seam: str, urdf: Path, scene: Path, path: Path, out: Path, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run([check_seam, urdf, scene, path, out], capture_output=True, text=True, check=False)
        best = min(best, time.perf_counter() - t0)
        assert r.returncode in (0, 1), r.stderr  # 1: no feasible posture, a result here
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("check_seam", nargs="+", help="the binary, and optionally the one before")
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 30_000, 100_000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--labels", nargs="+", help="a column name per binary (default: its path)")
    args = ap.parse_args()
    urdf = weldcpp.robots.urdf_path("ur_like")
    print(f"# load before: {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "path.csv").write_text("t,x,y,z,qx,qy,qz,qw\n" + ROW + "\n")
        labels = args.labels or args.check_seam
        print("| objects | " + " | ".join(f"{label} s" for label in labels) + " |")
        print("|---|" + "---|" * len(args.check_seam))
        for n in args.sizes:
            scene = tmp / f"scene{n}.json"
            scene.write_text(json.dumps(scene_with(n)))
            times = [best_s(b, urdf, scene, tmp / "path.csv", tmp / "t.csv", args.repeat) for b in args.check_seam]
            print(f"| {n} | " + " | ".join(f"{t:.2f}" for t in times) + " |", flush=True)
    print(f"# load after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
