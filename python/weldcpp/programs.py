"""A posture's joint trajectory as a robot program (``weldcpp export --format urscript|rapid``):
the program passes through the sampled joint waypoints at their times, over the samples
the posture welds (its longest feasible interval: the whole seam for a feasible posture;
criteria 1 and 2 extend seams beyond reach on purpose, spec/welding.md).

- URScript (Universal Robots): ``movej`` to the first waypoint (untimed, from wherever the
  robot is), then one ``servoj(q, t=dt, lookahead_time, gain)`` per waypoint. servoj streams
  at one period, so a path whose times are not uniform (corner and end transitions are
  sampled finer, weldcpp.path) is resampled at a constant period: the smallest sample
  interval, stretched so that the seam's duration is a whole number of periods (no interval
  is skipped over), each joint interpolated linearly between the samples.
- RAPID (ABB): ``MoveAbsJ`` to the first waypoint (untimed, a stop point), then one
  ``MoveAbsJ`` per sample with its jointtarget in degrees and ``\\T:=`` its interval's
  duration, in zone z0 (the smallest fly-by zone: no stop between samples), the last one a
  stop point (fine). Timed moves take any interval, so RAPID keeps the samples as they are.

The angles are the robot model's (its URDF joints'): a controller reads them as its own
only when the model's zeros and directions are the controller's (true of a manufacturer's
published URDF, not necessarily of the paper's arms). Numbers are written in full (the
shortest text that reads back to the same double); a controller may round them further
(RAPID's num is a single-precision float).
"""

from __future__ import annotations

import math
import re

import numpy as np

# UR controllers run at 500 Hz (e-series; 125 Hz on CB3): a period under one cycle means
# nothing to servoj. servoj's documented ranges: lookahead_time 0.03-0.2 s, gain 100-2000.
MIN_PERIOD_S = 0.002
LOOKAHEAD_S = 0.1
GAIN = 300
# The untimed approach to the first waypoint (rad/s^2, rad/s; RAPID: v100, 100 mm/s TCP).
APPROACH_A, APPROACH_V = 0.5, 0.3
# Times uniform within this are kept as they are (no resampling).
UNIFORM_TOL_S = 1e-9
MAX_WAYPOINTS = 1_000_000  # a bigger program is a mistaken --period, not a weld
FORMATS = ("urscript", "rapid")


def _g(x: float) -> str:
    return repr(float(x))


def uniform(times: np.ndarray, q: np.ndarray, period: float | None = None) -> tuple[float, np.ndarray, np.ndarray]:
    """(period, grid times, joint angles on the grid): the samples themselves when their times
    are uniform (and no ``period`` is asked), else resampled (see the module docstring;
    ``period``: at most this period instead of the smallest interval)."""
    times = np.asarray(times, float)
    duration = float(times[-1] - times[0])
    n = len(times) - 1
    if n < 1 or duration <= 0:
        raise ValueError("a robot program needs at least two samples at distinct times")
    even = times[0] + duration * np.arange(n + 1) / n
    if period is None and np.max(np.abs(times - even)) <= UNIFORM_TOL_S:
        return duration / n, times, np.asarray(q, float)
    if period is None:
        period = max(float(np.min(np.diff(times))), MIN_PERIOD_S)
    elif not (math.isfinite(period) and period >= MIN_PERIOD_S):
        raise ValueError(f"--period {period}: expected at least {MIN_PERIOD_S} s (the controller's cycle)")
    steps = math.ceil(duration / period - 1e-9)
    if steps + 1 > MAX_WAYPOINTS:
        raise ValueError(f"--period {period:g}: {steps + 1} waypoints over {duration:.6g} s exceed {MAX_WAYPOINTS}")
    grid = times[0] + duration * np.arange(steps + 1) / steps
    grid[-1] = times[-1]
    resampled = np.column_stack([np.interp(grid, times, q[:, j]) for j in range(q.shape[1])])
    return duration / steps, grid, resampled


def welded(res, p) -> tuple[int, int]:
    """The samples a program drives through, (first, last): the posture's longest feasible
    interval (the whole seam for a feasible posture). A program never drives the robot
    through a sample where a rule fails (a collision, an unreachable pose)."""
    q = np.asarray(p.q)
    if q.ndim != 2 or q.shape[1] != 6:
        raise ValueError(f"a robot program needs 6 joints, posture {p.label} has {q.shape[-1]}")
    if p.interval is None or p.interval[1] <= p.interval[0]:
        raise ValueError(f"posture {p.label} is feasible on no two consecutive samples: no program to write; "
                         "choose another --posture")
    return int(p.interval[0]), int(p.interval[1])


def _span(res, p) -> tuple[np.ndarray, np.ndarray, str]:
    """Times (from 0 at the first waypoint), joint angles and a note of the welded samples."""
    i0, i1 = welded(res, p)
    t, s = np.asarray(res.path.times, float), np.asarray(res.path.s, float)
    n = len(t)
    note = ("the whole seam" if (i0, i1) == (0, n - 1) else
            f"samples {i0 + 1}-{i1 + 1} of {n} (s = {s[i0]:.3f}-{s[i1]:.3f} m, the posture's longest feasible "
            f"interval; t = 0 here is {_g(t[i0])} s of the trajectory)")
    return t[i0:i1 + 1] - t[i0], np.asarray(p.q, float)[i0:i1 + 1], note


def _name(res, p) -> str:
    # An identifier both languages take (RAPID: a letter first, at most 32 characters).
    return re.sub(r"\W", "_", f"weldcpp_{res.case}_{res.base}_{res.seam}")[:32]


def _header(res, p, times: np.ndarray, note: str, extra: str) -> list[str]:
    f = p.first_failure
    verdict = "FEASIBLE" if p.feasible else f"infeasible ({100 * p.feasible_fraction:.1f} % of samples; first failure {f})"
    run = f"case {res.case}, robot {res.robot}, base {res.base}, seam {res.seam}, camera {res.camera}"
    return [f"weldcpp export: {run}, posture {p.label}: {verdict}",
            f"{len(times)} samples over {_g(times[-1])} s: {note}",
            "joint angles of the robot model (its URDF); the tool frame tracked is the contact tip", extra]


def urscript(res, p, period: float | None = None) -> str:
    """The URScript program (see the module docstring)."""
    times, q, note = _span(res, p)
    dt, grid, qs = uniform(times, q, period)
    kept = ("the samples as they are" if len(grid) == len(times) and np.array_equal(grid, times)
            else f"resampled at a constant period (servoj streams at one): {len(grid)} waypoints")
    lines = [f"def {_name(res, p)}():"]
    lines += [f"  # {c}" for c in _header(res, p, times, note, f"servoj every {_g(dt)} s, {kept}; q in rad")]
    lines.append(f"  movej({_list(qs[0])}, a={APPROACH_A}, v={APPROACH_V})  # to t = 0, untimed")
    lines += [f"  servoj({_list(row)}, t={_g(dt)}, lookahead_time={LOOKAHEAD_S}, gain={GAIN})" for row in qs[1:]]
    lines += ["  stopj(2.0)", "end"]
    return "\n".join(lines) + "\n"


def _list(row) -> str:
    return "[" + ", ".join(_g(v) for v in row) + "]"


def rapid(res, p) -> str:
    """The RAPID module (see the module docstring)."""
    times, q, note = _span(res, p)
    if np.any(np.diff(times) <= 0):
        raise ValueError("a timed move needs increasing sample times")
    deg = np.degrees(q)
    lines = [f"MODULE {_name(res, p)}"]
    lines += [f"  ! {c}" for c in _header(res, p, times, note, "jointtargets in degrees; each move timed (\\T) to "
                                                                 "its sample")]
    lines += ["  PROC main()", f"    MoveAbsJ {_target(deg[0])}, v100, fine, tool0;"]
    for i in range(1, len(times)):
        zone = "fine" if i == len(times) - 1 else "z0"
        lines.append(f"    MoveAbsJ {_target(deg[i])}, v1000\\T:={_g(times[i] - times[i - 1])}, {zone}, tool0;")
    lines += ["  ENDPROC", "ENDMODULE"]
    return "\n".join(lines) + "\n"


def _target(row) -> str:
    return "[[" + ",".join(_g(v) for v in row) + "],[9E9,9E9,9E9,9E9,9E9,9E9]]"  # 9E9: no external axes


def program(fmt: str, res, p, period: float | None = None) -> str:
    """The program text of ``fmt`` (FORMATS); ``period`` only for URScript."""
    if fmt == "urscript":
        return urscript(res, p, period)
    if fmt == "rapid":
        if period is not None:
            raise ValueError("--period: only for --format urscript (RAPID times each move)")
        return rapid(res, p)
    raise ValueError(f"format: expected one of {', '.join(FORMATS)}, got {fmt!r}")


__all__ = ["FORMATS", "MIN_PERIOD_S", "program", "rapid", "uniform", "urscript"]
