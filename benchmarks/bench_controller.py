"""The controller's latency budget (issue 14): a 1 m straight seam sampled every 2 mm (500
samples), all postures, every rule, against case 1's scene, checked on one core by the C++
seam check (examples/cpp/check_seam --repeat, the files read once before), side by side
with the same engine called from Python (weldcpp._core.evaluate_path, threads=1) and the
whole weldcpp.evaluate-style Python call.

    cmake --install build/python --component dev --prefix build/install   # scripts/test.sh does it
    .venv/bin/python benchmarks/bench_controller.py [--repeat 20]

Prints median times in ms and the ratios, with the machine's load.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import weldcpp
from weldcpp import _core, export
from weldcpp.evaluation import bundled_robot, scene_of
from weldcpp.path import WeldParams, sample_path
from weldcpp.seams import Line, Seam

ROOT = Path(__file__).resolve().parents[1]


def build_check_seam(prefix: Path, build: Path) -> Path:
    subprocess.run(["cmake", "-S", ROOT / "examples" / "cpp", "-B", build, f"-DCMAKE_PREFIX_PATH={prefix}",
                    "-DCMAKE_BUILD_TYPE=Release"], check=True, capture_output=True)
    subprocess.run(["cmake", "--build", build], check=True, capture_output=True)
    return build / "check_seam"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--robot", default="ur_like")
    args = ap.parse_args()
    prefix = Path(os.environ.get("WELDCPP_INSTALL_PREFIX", ROOT / "build" / "install"))
    case = weldcpp.load_case(weldcpp.cases.bundled()[0])
    # 1 m of case 1's corner line (z from 0.1 to 1.1 m), 2 mm apart, camera in front.
    seam = Seam("bench", (Line((0, 0, 0.1), (0, 0, 1.1), (1, 0, 0), (0, -1, 0)),))
    path = sample_path(seam, WeldParams(), "front")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        check_seam = build_check_seam(prefix, tmp / "build")
        doc = export.scene_document(case, "A", threads=1)
        (tmp / "scene.json").write_text(json.dumps(doc))
        export.write_path(tmp / "path.csv", path.times, path.contact_tips)
        r = subprocess.run([check_seam, "--repeat", str(args.repeat), weldcpp.robots.urdf_path(args.robot),
                            tmp / "scene.json", tmp / "path.csv", tmp / "t.csv"], capture_output=True, text=True,
                           check=False)  # exit 1 (no feasible posture) is a result here
        m = re.search(r"median ([0-9.]+) ms over \d+ runs \((\d+) samples, (\d+) postures\)", r.stderr)
        assert m, r.stderr
        cpp_ms, samples, postures = float(m.group(1)), int(m.group(2)), int(m.group(3))
    robot = bundled_robot(args.robot, "contact_tip")
    scene, base = scene_of(case), case.bases["A"]

    def engine():
        _core.evaluate_path(robot, path.contact_tips, path.times, base.pose, scene, mount=base.mounted_on, threads=1)

    def python_all():
        p = sample_path(seam, WeldParams(), "front")  # the torch path built from the rules too
        _core.evaluate_path(robot, p.contact_tips, p.times, base.pose, scene, mount=base.mounted_on, threads=1)

    def median_ms(f):
        ts = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            f()
            ts.append((time.perf_counter() - t0) * 1e3)
        return float(np.median(ts))

    py_ms, all_ms = median_ms(engine), median_ms(python_all)
    load = os.getloadavg()
    print(f"# 1 m seam, {samples} samples, {postures} postures, every rule, case 1 scene, {args.robot}, one thread; "
          f"load {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; {os.cpu_count()} cores")
    print("| what | median ms | ratio to C++ |\n|---|---|---|")
    print(f"| C++ check_seam (SeamChecker::check) | {cpp_ms:.2f} | 1.00 |")
    print(f"| Python, the engine via weldcpp._core.evaluate_path | {py_ms:.2f} | {py_ms / cpp_ms:.2f} |")
    print(f"| Python, path sampling + engine | {all_ms:.2f} | {all_ms / cpp_ms:.2f} |")
    print(f"budget 20 ms: {'met' if cpp_ms <= 20 else 'NOT met'} ({cpp_ms:.2f} ms)")


if __name__ == "__main__":
    main()
