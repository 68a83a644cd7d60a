"""What the closest-parameter search reuses (its speed, not its answers): the first-sample
check shared by candidates that differ only in the end transition, valid because no end
transition reaches the first sample, and the case's path cache, which holds a whole
search's paths within its byte budget."""

from __future__ import annotations

import numpy as np
import weldcpp
from weldcpp import cases, closest
from weldcpp.closest import END_TRANSITION_STEP_M, candidates, closest_feasible


def case3():
    return cases.load_case(next(p for p in cases.bundled() if p.name.startswith("case3")))


def test_no_end_transition_moves_case3s_first_pose():
    c = case3()
    w = c.welding.end_transition_m
    firsts = []
    for end in np.arange(w.min, w.max + 1e-12, END_TRANSITION_STEP_M):
        p = c.path("1", end_transition_m=float(end), tilt_deg=42.5, drag_deg=-5.0)
        assert all(w0 > 0 for w0, _ in p.end_transitions)
        firsts.append(p.contact_tips[0])
    for f in firsts[1:]:
        np.testing.assert_array_equal(f, firsts[0])  # bit for bit: the same rule frame at s = 0


def test_the_first_sample_is_checked_once_per_pose(monkeypatch):
    c = case3()
    calls = []
    real = closest.starts_feasible

    def counted(case, robot, base, seam, cam, **kw):
        calls.append((cam, kw["tilt_deg"], kw["drag_deg"], kw["corner_transition_m"], kw["end_transition_m"]))
        return real(case, robot, base, seam, cam, **kw)

    monkeypatch.setattr(closest, "starts_feasible", counted)
    assert closest_feasible(c, "ur_like", "A", "1", "front", threads=1) is None  # case 3 welds nowhere
    poses = {x[:4] for x in calls}
    assert len(calls) == len(poses)  # each first pose once, whatever the end transition
    # ... where the candidates try every end transition on each of them.
    ends = {x[6] for x in candidates(c, "1", "front", step_deg=5.0)}
    assert len(ends) == 5  # 0 to 0.20 m by 0.05


def test_the_path_cache_holds_a_search_within_its_budget():
    c = case3()
    p = c.path("1", tilt_deg=41.0)
    assert c.path("1", tilt_deg=41.0) is p
    for t in np.linspace(40, 50, 41):
        c.path("1", tilt_deg=float(t), end_transition_m=0.1)
    kept = sum(weldcpp.cases._path_bytes(x) for x in c._paths.values())
    assert kept <= weldcpp.cases._PATHS_BYTES
    assert len(c._paths) >= 42  # 0.27 MB each: the whole sweep stays
