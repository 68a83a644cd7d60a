"""Issue 28 item 9: `weldcpp export --format urscript|rapid`. Each program is read back with
a small parser written here (regexes on the program text) and compared with the trajectory
CSV the same export writes beside it: the program passes through the samples the posture
welds (the CSV's longest run of feasible rows) at their times, q within 1e-6 rad and times
within 1e-9 s. URScript's servoj streams at one period: where the times are not uniform
(case 3's end transition) the program is resampled at a constant period, and its
waypoints lie on the CSV's joint path (linear between samples) at the program's times."""

from __future__ import annotations

import csv
import math
import re

import numpy as np
import pytest
from weldcpp import cli
from weldcpp.programs import MIN_PERIOD_S, uniform

NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(NUM, text)]


def read_urscript(text: str) -> tuple[np.ndarray, np.ndarray]:
    """(times from 0, q (N, 6) rad): movej's target at t = 0, then each servoj's target at
    the previous time plus its t."""
    (first,) = re.findall(r"^\s*movej\(\[([^\]]*)\]", text, re.MULTILINE)
    q, t = [numbers(first)], [0.0]
    for target, dt in re.findall(r"^\s*servoj\(\[([^\]]*)\],\s*t=(" + NUM + r"),\s*lookahead_time=" + NUM
                                 + r",\s*gain=" + NUM + r"\)\s*$", text, re.MULTILINE):
        q.append(numbers(target))
        t.append(t[-1] + float(dt))
    return np.array(t), np.array(q)


def servoj_periods(text: str) -> set[str]:
    return set(re.findall(r"servoj\(.*,\s*t=(" + NUM + r"),", text))


def read_rapid(text: str) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(times from 0, q (N, 6) rad, zones): MoveAbsJ's jointtargets (degrees) and \\T times."""
    moves = re.findall(r"^\s*MoveAbsJ \[\[([^\]]*)\],\[9E9,9E9,9E9,9E9,9E9,9E9\]\],\s*v\d+(?:\\T:=(" + NUM
                       + r"))?,\s*(\w+),\s*tool0;\s*$", text, re.MULTILINE)
    assert moves and moves[0][1] == ""  # the first move, to the first waypoint, is untimed
    t = np.concatenate([[0.0], np.cumsum([float(dt) for _, dt, _ in moves[1:]])])
    return t, np.radians([numbers(j) for j, _, _ in moves]), [z for _, _, z in moves]


def read_csv(path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    with open(path) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    q = np.array([[float(r[f"q{j}"]) if r[f"q{j}"] else math.nan for j in range(1, 7)] for r in rows])
    return t, q, np.array([r["feasible"] == "1" for r in rows])


def longest_feasible(ok: np.ndarray) -> tuple[int, int]:
    best, start = (0, -1), None
    for i, v in enumerate(list(ok) + [False]):
        if v and start is None:
            start = i
        elif not v and start is not None:
            if i - 1 - start > best[1] - best[0]:
                best = (start, i - 1)
            start = None
    return best


def export(tmp_path, name: str, *extra: str, case: str = "case1", seam: str = "1") -> tuple[str, tuple]:
    out = tmp_path / name
    assert cli.main(["export", case, "--robot", "ur_like", "--base", "A", "--seam", seam, "--out", str(out),
                     *extra]) == 0
    return out.read_text(), read_csv(out.with_suffix(".csv"))


def test_urscript_passes_through_the_samples_at_their_times(tmp_path):
    text, (t_csv, q_csv, ok) = export(tmp_path, "weld.script")
    i0, i1 = longest_feasible(ok)
    assert i1 - i0 > 100 and not ok.all()  # case 1 reaches beyond the arm on purpose
    t, q = read_urscript(text)
    assert len(t) == i1 - i0 + 1
    np.testing.assert_allclose(q, q_csv[i0:i1 + 1], rtol=0, atol=1e-6)
    np.testing.assert_allclose(t + t_csv[i0], t_csv[i0:i1 + 1], rtol=0, atol=1e-9)
    assert len(servoj_periods(text)) == 1  # one period throughout


def test_rapid_passes_through_the_samples_at_their_times(tmp_path):
    text, (t_csv, q_csv, ok) = export(tmp_path, "weld.mod", "--format", "rapid")
    i0, i1 = longest_feasible(ok)
    t, q, zones = read_rapid(text)
    assert len(t) == i1 - i0 + 1
    np.testing.assert_allclose(q, q_csv[i0:i1 + 1], rtol=0, atol=1e-6)
    np.testing.assert_allclose(t + t_csv[i0], t_csv[i0:i1 + 1], rtol=0, atol=1e-9)
    assert zones[0] == zones[-1] == "fine" and set(zones[1:-1]) == {"z0"}
    assert text.startswith("MODULE ") and text.rstrip().endswith("ENDMODULE")


def test_urscript_resamples_uneven_times_at_one_period(tmp_path):
    # Case 3's seam 1: its end transition is sampled finer than the rest of the seam.
    text, (t_csv, q_csv, ok) = export(tmp_path, "weld.script", case="case3")
    i0, i1 = longest_feasible(ok)
    span_t, span_q = t_csv[i0:i1 + 1] - t_csv[i0], q_csv[i0:i1 + 1]
    steps = np.diff(span_t)
    assert steps.max() - steps.min() > 0.05  # the oracle's precondition: uneven times
    (period,) = servoj_periods(text)
    period = float(period)
    t, q = read_urscript(text)
    np.testing.assert_allclose(np.diff(t), period, rtol=0, atol=1e-12)
    assert period <= steps.min() + 1e-12  # no sample interval is skipped over
    assert abs(t[-1] - span_t[-1]) <= 1e-9  # the same duration, a whole number of periods
    expected = np.column_stack([np.interp(t, span_t, span_q[:, j]) for j in range(6)])
    np.testing.assert_allclose(q, expected, rtol=0, atol=1e-6)
    np.testing.assert_allclose(q[[0, -1]], span_q[[0, -1]], rtol=0, atol=1e-6)


def test_uniform_by_hand():
    # Times 0, 0.1, 0.15, 0.3 and q = 2 t: the smallest interval is 0.05 s, so six periods of
    # 0.05 s; q stays 2 t on the grid.
    t = np.array([0.0, 0.1, 0.15, 0.3])
    q = np.column_stack([2 * t] * 6)
    period, grid, qs = uniform(t, q)
    assert period == pytest.approx(0.05, abs=1e-15)
    np.testing.assert_allclose(grid, [0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3], atol=1e-15)
    np.testing.assert_allclose(qs[:, 3], 2 * grid, atol=1e-15)
    # Uniform times are kept as they are; an asked period is stretched to fit the duration.
    same = uniform(np.array([0.0, 0.1, 0.2]), np.zeros((3, 6)))
    assert same[0] == pytest.approx(0.1) and np.array_equal(same[1], [0.0, 0.1, 0.2])
    assert uniform(t, q, period=0.07)[0] == pytest.approx(0.06)  # 0.3 s in 5 periods
    with pytest.raises(ValueError, match="at least 0.002 s"):
        uniform(t, q, period=MIN_PERIOD_S / 2)


@pytest.mark.parametrize("argv, message", [
    (["--out", "w.txt"], "expected a .csv or .json file, or a robot program"),
    (["--out", "w.csv", "--format", "urscript"], "--format urscript writes a .script file"),
    (["--out", "w.mod", "--period", "0.01"], "--period: only for --format urscript"),
    (["--out", "w.script", "--period", "0.0001"], "expected at least 0.002 s"),
])
def test_program_bad_arguments(tmp_path, capsys, argv, message):
    argv = [a if not a.startswith("w.") else str(tmp_path / a) for a in argv]
    assert cli.main(["export", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not any(tmp_path.iterdir())  # nothing written
