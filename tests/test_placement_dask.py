"""Placement sweeps on Dask give the results of a serial run (spec/placement.md "Scale":
results do not depend on the number of workers or their order): a LocalCluster of two
workers, and a real `dask scheduler` + `dask worker` started here as separate processes
on 127.0.0.1, reached through `weldcpp place --scheduler`. The oracle is the same sweep
computed in this process without Dask."""

import json
import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from placement_cases import floor_seam
from weldcpp.placement.sweep import sweep

BIN = Path(sys.executable).parent
ARGS = ["--robot", "puma_like", "--compare", "ur_like", "--base", "A", "--span-m", "0.1", "--grid-step", "0.05",
        "--quiet"]
ROBOTS = ("puma_like", "ur_like")


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    return floor_seam(tmp_path_factory.mktemp("dask"))


@pytest.fixture(scope="module")
def serial(case_file):
    return sweep(case_file, "A", ROBOTS, span_m=0.1, step_m=0.05, jobs=0)


def test_local_cluster_of_two_workers_equals_serial(case_file, serial):
    s = sweep(case_file, "A", ROBOTS, span_m=0.1, step_m=0.05, jobs=2)
    assert s.stats[0].workers == 2 and s.stats[0].batches >= 2  # the work was split
    for robot in serial.robots:
        np.testing.assert_array_equal(s.robots[robot].values, serial.robots[robot].values)
        assert (s.robots[robot].reasons == serial.robots[robot].reasons).all()
    assert s.share == serial.share and s.verdicts == serial.verdicts


def _profiler_enabled() -> bool:
    import dask
    import dask.distributed  # registers distributed's configuration

    return dask.config.get("distributed.worker.profile.enabled")


def test_the_local_clusters_workers_do_not_run_dasks_profiler():
    # execution.WORKER_CONFIG: Dask's statistical profiler, on by default, samples the task's
    # stack every 10 ms; 2 workers made about 5 % fewer placements a minute with it (issue
    # 12). This process's own configuration is left as it was.
    from weldcpp.execution import client_for, close_client

    before = _profiler_enabled()
    client = client_for(2)
    try:
        assert client.run(_profiler_enabled) == {w: False for w in client.scheduler_info()["workers"]}
    finally:
        close_client(client)
    assert _profiler_enabled() == before


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_a_running_scheduler_and_worker_give_the_serial_results(case_file, serial, tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    procs = [subprocess.Popen([BIN / "dask", "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                              start_new_session=True)]
    try:
        procs.append(subprocess.Popen([BIN / "dask", "worker", address, "--nworkers", "1", "--nthreads", "1",
                                       "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                      env=env, start_new_session=True))
        from dask.distributed import Client

        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=120)
        out = tmp_path / "out"
        run = subprocess.run([BIN / "weldcpp", "place", case_file, *ARGS, "--scheduler", address, "--out", out],
                             capture_output=True, text=True, timeout=600, check=False)
        assert run.returncode == 0, run.stderr
        got = json.loads((out / "placement_floorseam_A.json").read_text())
        for robot, rp in serial.robots.items():
            assert got["robots"][robot]["values"] == rp.values.tolist()
    finally:
        for p in reversed(procs):
            os.killpg(p.pid, 15)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, 9)
                p.wait()


def test_an_unreachable_scheduler_is_a_clear_error(case_file, tmp_path):
    address = f"tcp://127.0.0.1:{_free_port()}"
    shown = [a for a in ARGS if a != "--quiet"]  # with the progress bar
    run = subprocess.run([BIN / "weldcpp", "place", case_file, *shown, "--scheduler", address, "--out", tmp_path],
                         capture_output=True, text=True, timeout=300, check=False)
    assert run.returncode == 2
    assert f"--scheduler {address}: cannot connect" in run.stderr
    # One line: the connection is tried before the progress bar is drawn (was: the bar's
    # line, then the error), and before the result store is made (was: left in --out).
    assert run.stderr.count("\n") == 1 and run.stderr.startswith("weldcpp place: "), run.stderr
    assert list(tmp_path.iterdir()) == []
