"""issue 16: Python threads sharing one Robot, one Scene and one Case give the results of
serial calls, and Ctrl-C stops a long C++ call.

The oracle for the threads is the same calls made one after the other on objects of
their own (a fresh Case, so that no cached result is shared between the two runs)."""

import os
import signal
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import weldcpp
from forked_core import run_forked
from weldcpp.cases import bundled, load_case

CASE = next(p for p in bundled() if p.name.startswith("case5"))  # three bases, three seams
THREADS = 8


def tasks(case):
    """24 calls: 8 evaluations (distinct robot, base, seam, camera), 8 Scene.check sweeps
    and 8 ik_batch calls, each seeded by its index."""
    scene = case.scene()
    robots = {n: weldcpp.robots.load(n) for n in ("ur_like", "puma_like")}
    out = []
    combos = [(r, b, s, cam) for r in ("ur_like", "puma_like") for b in ("A", "B") for s, cam in
              (("1", "front"), ("2", "behind"))]
    for r, b, s, cam in combos:
        out.append(lambda r=r, b=b, s=s, cam=cam: summary(weldcpp.evaluate(case, r, b, s, cam)))
    for i in range(8):
        robot = robots["ur_like" if i % 2 else "puma_like"]
        base = case.bases["A"].pose

        def check(robot=robot, base=base, i=i):
            q = np.random.default_rng(i).uniform(-np.pi, np.pi, (40, 6))
            return [(c.ok, c.min_distance, [tuple(p) for p in c.pairs]) for c in
                    (scene.check(robot, qi, base, report="all", exact=True) for qi in q)]
        out.append(check)
    for i in range(8):
        robot = robots["puma_like" if i % 2 else "ur_like"]

        def ik(robot=robot, i=i):
            poses = robot.fk(np.random.default_rng(100 + i).uniform(-np.pi, np.pi, (3000, 6)))
            q, valid = robot.ik_batch(poses)
            return q, valid
        out.append(ik)
    return out


def summary(result):
    return (result.criterion.value, [(p.label, p.q, p.rules) for p in result.postures])


def same(a, b) -> bool:
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and np.isnan(a):
        return isinstance(b, float) and np.isnan(b)
    return a == b


def test_eight_threads_equal_serial_calls():
    serial = [t() for t in tasks(load_case(CASE))]
    shared = tasks(load_case(CASE))  # one Case, one Scene, two Robots for every thread
    order = list(range(len(shared)))
    np.random.default_rng(7).shuffle(order)  # threads start the kinds interleaved
    with ThreadPoolExecutor(THREADS) as pool:
        futures = {i: pool.submit(shared[i]) for i in order}
        threaded = [futures[i].result() for i in range(len(shared))]
    for i, (s, t) in enumerate(zip(serial, threaded)):
        assert same(s, t), f"task {i} differs between serial and {THREADS} threads"


def slow_scene(tmp):
    """A scene whose every check is slow: the robot sits inside a large open icosphere mesh
    (20,480 triangles), so that each robot body's distance to it is a BVH query that finds
    nothing within the margin."""
    import trimesh
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=3.0)
    sphere.update_faces(np.arange(1, len(sphere.faces)))  # open: no inside test, a shell
    path = os.path.join(tmp, "shell.stl")
    sphere.export(path)
    scene = weldcpp.Scene()
    scene.add_mesh("shell", path, workpiece=False)
    return scene


def sigint_raises():
    """Ctrl-C raises KeyboardInterrupt in this process, whatever it inherited: a test run
    started in the background by a shell without job control (nohup ... &) ignores SIGINT,
    and Python then leaves it ignored, so the timer's SIGINT would never arrive."""
    signal.signal(signal.SIGINT, signal.default_int_handler)


def test_ctrl_c_stops_a_long_check_batch(tmp_path):
    # A SIGINT 0.5 s into a call that would run for minutes: KeyboardInterrupt from the
    # call, well within the forked child's time limit (a hang otherwise: the GIL released
    # and no one polling signals).
    def call():
        sigint_raises()
        robot = weldcpp.robots.load("ur_like")
        scene = slow_scene(str(tmp_path))
        q = np.tile([0.1, -1.0, 1.2, -0.5, 1.1, 0.3], (2_000_000, 1))
        threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()
        try:
            scene.check_batch(robot, q)
        except KeyboardInterrupt:
            return "interrupted"
        return "finished"
    out = run_forked(call, timeout_s=60)
    assert out.kind == "ok" and out.value == "interrupted", str(out)


def test_ctrl_c_stops_a_long_evaluation(tmp_path):
    def call():
        sigint_raises()
        robot = weldcpp.robots.load("ur_like")
        scene = slow_scene(str(tmp_path))
        q = np.array([0.1, -1.0, 1.2, -0.5, 1.1, 0.3])
        n = 100_000
        poses = robot.fk(q + np.linspace(0, 1e-3, n)[:, None])
        threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()
        try:
            weldcpp._core.evaluate_path(robot, poses, np.arange(n) * 0.01, np.eye(4), scene, threads=1)
        except KeyboardInterrupt:
            return "interrupted"
        return "finished"
    out = run_forked(call, timeout_s=60)
    assert out.kind == "ok" and out.value == "interrupted", str(out)


def big_mesh(tmp):
    """A closed icosphere of 327,680 triangles: seconds to load and build its hierarchy."""
    import trimesh
    path = os.path.join(tmp, "big.stl")
    trimesh.creation.icosphere(subdivisions=7, radius=1.0).export(path)
    return path


def test_ctrl_c_stops_add_mesh_and_load_mesh_and_the_scene_stays_as_it_was(tmp_path):
    # Was: add_mesh held the GIL for the whole load (a 2-million-triangle STL: 40 s); the
    # SIGINT timer could not even fire until it returned, and the mesh was added.
    path = big_mesh(str(tmp_path))

    def call():
        sigint_raises()
        out = []
        for use_scene in (True, False):
            scene = weldcpp.Scene()
            threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
            try:
                if use_scene:
                    scene.add_mesh("m", path)
                else:
                    weldcpp.load_mesh(path)
                out.append("finished")
            except KeyboardInterrupt:
                out.append("interrupted")
            out.append("m" in scene)
        return out
    got = run_forked(call, timeout_s=120)
    assert got.kind == "ok" and got.value == ["interrupted", False, "interrupted", False], str(got)


_INTERRUPTED_LOAD = r"""
import os, signal, sys, threading
import weldcpp
signal.signal(signal.SIGINT, signal.default_int_handler)  # as sigint_raises() above
threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
try:
    weldcpp.Scene().add_mesh("m", sys.argv[1])
except KeyboardInterrupt:
    print("interrupted")
"""


def test_an_interpreter_exiting_after_an_interrupted_load_waits_for_it(tmp_path):
    # The given-up load still runs when Python exits: the exit hook waits for it, so that
    # it never runs while the libraries' statics are destroyed.
    import subprocess
    import sys

    path = big_mesh(str(tmp_path))
    p = subprocess.run([sys.executable, "-c", _INTERRUPTED_LOAD, path], capture_output=True, text=True, timeout=120,
                       check=False)
    assert (p.returncode, p.stdout, p.stderr) == (0, "interrupted\n", "")
