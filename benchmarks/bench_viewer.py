"""The exported 3D page (issue 13) of case 4, UR-like, base A, seam 1.2: the time to build
weldcpp's page (viser's serialisation of the scene, the robot's collision shapes and one
pose per sample, 182 frames, with viser's client inlined) side by side with trimesh's own
HTML export of the same meshes at the first sample (one static pose; trimesh's page loads
three.js from a CDN, so it is not self-contained: a peer for the work, not the result),
and the evaluation the page is drawn from. Best of N, with the machine's load.

    .venv/bin/python benchmarks/bench_viewer.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import trimesh
from trimesh.viewer.notebook import scene_to_html
from weldcpp.cases import load_case
from weldcpp.evaluation import evaluate
from weldcpp.viewer.export_html import page
from weldcpp.viewer.geometry import link_meshes, scene_object_mesh
from weldcpp.viewer.run import build_run


def best_s(f, repeat: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def trimesh_page(run) -> str:
    scene = trimesh.Scene()
    for name, o in run.case.scene_objects.items():
        scene.add_geometry(scene_object_mesh(o), node_name=name)
    poses = run.link_poses
    for link, mesh in link_meshes(run.model).items():
        scene.add_geometry(mesh, node_name=link, transform=poses[link][0])
    return scene_to_html(scene)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    run = build_run("case4", "ur_like", "A", "1.2", "front")
    load0 = os.getloadavg()[0]
    # A fresh Case each time: evaluate remembers recent runs of a case object (and the case
    # builds its collision scene once), so this is the viewer's first evaluation of a run.
    t_eval, _ = best_s(lambda: evaluate(load_case(run.case.file), "ur_like", "A", "1.2", "front"), args.repeat)
    t_ours, ours = best_s(lambda: page(run), args.repeat)
    t_peer, peer = best_s(lambda: trimesh_page(run), args.repeat)
    load1 = os.getloadavg()[0]
    print(f"load (1 min) {load0:.2f} before, {load1:.2f} after; {run.samples} samples, {len(run.link_poses)} links")
    print("| what | s | page bytes |")
    print("|---|---|---|")
    print(f"| weldcpp.evaluate (the run, fresh case: scene built, all postures) | {t_eval:.3f} | |")
    print(f"| weldcpp page: viser serialisation, {run.samples} frames, client inlined | {t_ours:.3f} | {len(ours)} |")
    print(f"| trimesh scene_to_html, one static pose, three.js inlined | {t_peer:.3f} | {len(peer)} |")
    print(f"ratio weldcpp page / trimesh page: {t_ours / t_peer:.1f} (time), {len(ours) / len(peer):.1f} (bytes)")
    assert np.isfinite(t_ours)


if __name__ == "__main__":
    main()
