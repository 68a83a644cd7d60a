"""Resumable sweeps (spec/placement.md "Scale"): a sweep killed with SIGKILL halfway
resumes, evaluates only the tasks the store lacks (counted in the store itself), and ends
with the results of an uninterrupted run; a damaged store is a clear error naming the
file, and --fresh starts over; a changed case invalidates its own tasks only."""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from placement_cases import floor_seam, user_urdf
from weldcpp.placement.tasks import PlacementTask, task_key
from weldcpp.result_store import FILENAME, ResultStore, StoreError

BIN = Path(sys.executable).parent
# 13 x 13 placements x 2 robots (--robot and --compare) = 338 tasks, in this process (one
# store write per task).
ARGS = ["--robot", "puma_like", "--compare", "ur_like", "--base", "A", "--span-m", "0.3", "--grid-step", "0.05",
        "--jobs", "0", "--quiet"]
TASKS = 2 * 13 * 13


def _place(case_file, out, *extra, **kw):
    return subprocess.run([BIN / "weldcpp", "place", case_file, *ARGS, "--out", out, *extra], capture_output=True,
                          text=True, timeout=900, check=False, **kw)


def _stored(out: Path) -> int:
    try:
        with sqlite3.connect(out / FILENAME, timeout=30) as db:
            return db.execute("SELECT COUNT(*) FROM results").fetchone()[0]
    except sqlite3.OperationalError:  # not created yet
        return 0


def _values(out: Path) -> dict:
    data = json.loads((out / "placement_floorseam_A.json").read_text())
    return {r: data["robots"][r]["values"] for r in data["robots"]}


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    return floor_seam(tmp_path_factory.mktemp("resume"))


@pytest.fixture(scope="module")
def uninterrupted(case_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("whole")
    run = _place(case_file, out)
    assert run.returncode == 0, run.stderr
    assert f"{TASKS} tasks evaluated, 0 from the store" in run.stdout
    return _values(out)


def test_killed_halfway_resumes_with_only_the_missing_tasks(case_file, uninterrupted, tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen([BIN / "weldcpp", "place", case_file, *ARGS, "--out", out], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 600
    while _stored(out) < TASKS // 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL  # killed, not finished
    done = _stored(out)
    assert TASKS // 2 <= done < TASKS
    assert not (out / "placement_floorseam_A.json").exists()  # nothing half-written
    run = _place(case_file, out)
    assert run.returncode == 0, run.stderr
    assert f"{TASKS - done} tasks evaluated, {done} from the store" in run.stdout
    assert _values(out) == uninterrupted
    again = _place(case_file, out)
    assert f"0 tasks evaluated, {TASKS} from the store" in again.stdout


def test_a_damaged_store_is_named_and_fresh_starts_over(case_file, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / FILENAME).write_bytes(b"this is not an SQLite database" * 100)
    run = _place(case_file, out)
    assert run.returncode == 2
    assert str(out / FILENAME) in run.stderr and "damaged result store" in run.stderr and "--fresh" in run.stderr
    assert "Traceback" not in run.stderr
    run = _place(case_file, out, "--fresh")
    assert run.returncode == 0, run.stderr
    assert f"{TASKS} tasks evaluated, 0 from the store" in run.stdout


def test_a_store_of_another_layout_is_named(tmp_path):
    path = tmp_path / FILENAME
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE results (id INTEGER, value REAL)")
    with pytest.raises(StoreError, match="damaged result store"):
        ResultStore(path)


def test_keys_follow_the_inputs(tmp_path):
    for name in "abc":
        (tmp_path / name).mkdir()
    a = floor_seam(tmp_path / "a")
    b = floor_seam(tmp_path / "b")  # the same contents elsewhere: the same keys
    t = PlacementTask(a, "puma_like", "A", 0.05, 0.0, "1", "front")
    assert task_key(t) == task_key(PlacementTask(b, "puma_like", "A", 0.05, 0.0, "1", "front"))
    for other in (PlacementTask(a, "ur_like", "A", 0.05, 0.0, "1", "front"),
                  PlacementTask(a, "puma_like", "A", 0.10, 0.0, "1", "front"),
                  PlacementTask(a, "puma_like", "A", 0.05, 0.0, "1", "behind"),
                  PlacementTask(a, "puma_like", "A", 0.05, 0.0, "1", "front", torque_model="dynamic")):
        assert task_key(other) != task_key(t)
    c = floor_seam(tmp_path / "c", base_x=-0.55)  # a changed case file: its own keys change
    assert task_key(PlacementTask(c, "puma_like", "A", 0.05, 0.0, "1", "front")) != task_key(t)



def test_a_user_urdf_is_keyed_by_its_name_and_contents_not_its_path(tmp_path):
    from weldcpp.placement.sweep import sweep

    case = floor_seam(tmp_path)
    here, there = user_urdf(tmp_path / "a"), user_urdf(tmp_path / "b")  # one file in two places
    def key(robot):
        return task_key(PlacementTask(case, robot, "A", 0.0, 0.0, "1", "front"))

    assert key(here) == key(there) != key("ur_like")
    Path(there).write_text(Path(there).read_text() + "\n")  # changed contents: new keys
    assert key(there) != key(here)
    # A sweep of it names it by its name, and runs it against a bundled robot.
    with ResultStore(tmp_path / FILENAME) as store:
        s = sweep(case, "A", [here, "ur_like"], reference="ur_like", span_m=0.0, jobs=0, store=store)
        assert len(store) == 2
    assert list(s.robots) == ["my_arm", "ur_like"] and s.robots["my_arm"].ref == here
    assert set(s.verdicts) == {"my_arm"} and s.verdicts["my_arm"]["at_base"] == "tie"  # the same arm
