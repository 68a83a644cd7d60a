"""A stop request survives a KeyboardInterrupt that Python swallowed (weldcpp.interrupts).

CI once lost a SIGTERM to `weldcpp place`: the handler's KeyboardInterrupt was raised inside
dask.distributed's gc callback, printed as "Exception ignored", and the sweep went on. Here
the handler's raise is taken as lost (only its record remains), and the loops must stop at
the next task boundary without running the remaining tasks."""

import signal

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
