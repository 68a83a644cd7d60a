"""A stop request survives a KeyboardInterrupt that Python swallowed (weldcpp.interrupts).

CI once lost a SIGTERM to `weldcpp place`: the handler's KeyboardInterrupt was raised inside
dask.distributed's gc callback, printed as "Exception ignored", and the sweep went on. Here
the handler's raise is taken as lost (only its record remains), and the loops must stop at
the next task boundary without running the remaining tasks."""

import signal
import sys

import pytest
from weldcpp import execution, interrupts, study


@pytest.fixture(autouse=True)
def _clear():
    interrupts.clear()
    yield
    interrupts.clear()


def test_run_tasks_stops_at_the_next_batch_after_a_swallowed_stop():
    ran = []

    def batch(items):  # the first batch "receives" the SIGTERM; its raise was lost
        ran.extend(k for k, _ in items)
        interrupts.request(signal.SIGTERM)
        return [(k, t, 0.0) for k, t in items]

    with pytest.raises(KeyboardInterrupt) as e:
        execution.run_tasks({i: i for i in range(10)}, batch, jobs=0, batch_size=2)
    assert e.value.args == (signal.SIGTERM,)
    assert ran == [0, 1]  # not the other four batches


def test_pool_map_stops_after_a_swallowed_stop():
    def fn(x):
        interrupts.request(signal.SIGINT)
        return x

    results = study.pool_map(fn, list(range(5)), jobs=1)
    with pytest.raises(KeyboardInterrupt):
        next(results)  # the first result is not handed on once the stop is known


def test_without_a_request_nothing_stops():
    out, stats = execution.run_tasks({i: i for i in range(6)}, lambda b: [(k, t * 2, 0.0) for k, t in b],
                                     jobs=0, batch_size=2)
    assert out == {i: 2 * i for i in range(6)} and stats.batches == 3


def test_a_signal_inside_deferred_is_raised_when_the_block_ends():
    from weldcpp import cli

    previous = signal.signal(signal.SIGTERM, cli._terminate)
    try:
        with pytest.raises(KeyboardInterrupt) as e, interrupts.deferred():
            with interrupts.deferred():  # nested: only the outermost block raises
                signal.raise_signal(signal.SIGTERM)
                inner_done = True
            outer_done = True
        assert inner_done and outer_done and e.value.args == (signal.SIGTERM,)
        with pytest.raises(KeyboardInterrupt):  # outside a deferred block: at once
            signal.raise_signal(signal.SIGTERM)
    finally:
        signal.signal(signal.SIGTERM, previous)


# A SIGTERM while a LocalCluster starts: the cluster is closed before KeyboardInterrupt
# leaves client_for, so Dask's exit hook has nothing left to close. Was: the workers stayed
# in "init" and the hook printed a traceback ("AssertionError: Status.init") after
# "stopped by SIGTERM", in about half of 24 tries of SIGINT/SIGTERM to `place --jobs 2`.
_STARTING = r"""
import os, signal, sys, threading
from weldcpp import cli, execution
signal.signal(signal.SIGTERM, cli._terminate)
threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGTERM)).start()  # while the cluster starts
try:
    execution.client_for(2)
except KeyboardInterrupt as e:
    from distributed.deploy.spec import SpecCluster
    open_ = [c.status.name for c in SpecCluster._instances if c.status.name != "closed"]  # a weak set
    print("stopped", e.args[0] == signal.SIGTERM, open_)
"""


def test_a_signal_while_a_dask_cluster_starts_closes_it_and_prints_nothing():
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-c", _STARTING], capture_output=True, text=True, timeout=120, check=False)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "stopped True []\n"  # no cluster left open
    assert p.stderr == ""


def test_a_second_cluster_prints_nothing_about_a_busy_port(recwarn):
    # Was: "UserWarning: Port 8787 is already in use ..." over three lines of stderr when a
    # second `place` (or anything else) held the dashboard's port.
    import socket

    with socket.socket() as busy:
        try:
            busy.bind(("127.0.0.1", 8787))
        except OSError:
            pass  # already busy: the same case
        client = execution.client_for(1)
        execution.close_client(client)
    assert [str(w.message) for w in recwarn if "already in use" in str(w.message)] == []


class _RaisesOnCollection:
    """Stands for dask.distributed's gc callback: where a KeyboardInterrupt raised inside it
    goes, Python prints "Exception ignored in ..." (sys.unraisablehook) and carries on."""

    def __del__(self):
        raise KeyboardInterrupt(signal.SIGTERM)


def test_a_recorded_stop_lost_in_a_del_is_not_reported_but_other_lost_raises_are(monkeypatch):
    reported = []

    def before(unraisable):
        reported.append(unraisable.exc_value)

    monkeypatch.setattr(sys, "unraisablehook", before)
    with interrupts.quiet_lost_raises():
        interrupts.request(signal.SIGTERM)
        obj = _RaisesOnCollection()
        del obj  # the handler's raise, landed in a __del__: not reported, still recorded
        assert reported == []
        with pytest.raises(KeyboardInterrupt):
            interrupts.check()
        interrupts.clear()
        obj = _RaisesOnCollection()
        del obj  # no stop was requested: reported to the hook that was there before
        assert len(reported) == 1 and isinstance(reported[0], KeyboardInterrupt)
    assert sys.unraisablehook is before  # the previous hook is back
