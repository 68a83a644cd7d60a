"""weldcpp.evaluate on the bundled cases: criteria recomputed here from the postures'
per-sample verdicts and the path (spec/welding.md), the best posture's ranking, free spin,
and closest_feasible re-checked by a fresh evaluation."""

import numpy as np
import pytest
import weldcpp

RULES = weldcpp._core.RULES


def longest_run(mask):
    """(start, end) of the longest run of True, first one on ties; None if none."""
    best, start = None, None
    for i, m in enumerate(list(mask) + [False]):
        if m and start is None:
            start = i
        elif not m and start is not None:
            if best is None or i - 1 - start > best[1] - best[0]:
                best = (start, i - 1)
            start = None
    return best


@pytest.mark.parametrize("robot", ["ur_like", "puma_like"])
def test_case1_height_and_case2_length(robot):
    r1 = weldcpp.evaluate("case1", robot=robot, base="A", seam="1")
    r2 = weldcpp.evaluate("case2", robot=robot, base="A", seam="1")
    l_arm = weldcpp.robots.load(robot).l_arm
    for res, axis, scale in ((r1, 2, l_arm), (r2, 1, 2 * l_arm)):
        values = []
        for p in res.postures:
            run = longest_run(p.rules == 0)
            assert p.interval == run
            coord = res.path.poses[:, axis, 3]
            v = 0.0 if run is None else (coord[run[1]] - coord[run[0]]) / scale
            assert p.criterion_value == pytest.approx(v, abs=1e-12)
            values.append(v)
        assert res.criterion.value == pytest.approx(max(values), abs=1e-12)
        top = max(values)
        assert top > 0  # both robots weld part of both seams from base A
        assert res.criterion.similar == sum(abs(v - top) <= 0.05 * top for v in values)
    assert r1.criterion.value > 0.3  # the arm welds a good part of the 1.2 m corner


def test_best_posture_ranking():
    res = weldcpp.evaluate("case1", robot="puma_like", base="A", seam="1")
    ranked = sorted(res.postures, key=lambda p: (-p.criterion_value, p.tau_mean_pct, p.qd_mean_pct))
    assert res.best is ranked[0]
    # Figures are percentages of the limits over the interval, recomputed here.
    robot = weldcpp.robots.load("puma_like")
    i0, i1 = res.best.interval
    qd = np.abs(res.best.qd[i0 : i1 + 1]) / robot.speed_limits * 100
    tau = np.abs(res.best.tau[i0 : i1 + 1]) / robot.torque_limits * 100
    assert res.best.qd_mean_pct == pytest.approx(qd.mean(), rel=1e-12)
    assert res.best.tau_max_pct == pytest.approx(tau.max(), rel=1e-12)
    assert res.best.tau_max_joint == int(np.unravel_index(tau.argmax(), tau.shape)[1])


def test_case3_v_max_without_collisions_scales_to_80_percent():
    res = weldcpp.evaluate("case3", robot="ur_like", base="A", seam="1", collisions=False)
    assert res.criterion.name == "max_cartesian_speed" and res.criterion.value > 0
    robot = weldcpp.robots.load("ur_like")
    best = res.best
    ratio = np.max(np.abs(best.qd) / robot.speed_limits)
    assert res.criterion.value == pytest.approx(90 * 0.8 / ratio, rel=1e-12)
    # Welding at v_max (within the case's range, else its maximum) gives 80 % (or less).
    v = min(res.criterion.value, 90.0)
    again = weldcpp.evaluate("case3", robot="ur_like", base="A", seam="1", collisions=False, speed_cm_min=v)
    same = next(p for p in again.postures if p.label == best.label)
    assert np.max(np.abs(same.qd) / robot.speed_limits) == pytest.approx(0.8 * v / res.criterion.value, rel=1e-6)


def test_free_spin_on_a_case():
    res = weldcpp.evaluate("case4", robot="ur_like", base="B", seam="1.2", camera="free")
    assert res.postures and all(p.spin is not None for p in res.postures)
    # Each tracked configuration puts the contact tip on the path's pose turned about the
    # wire by the chosen spin.
    robot = weldcpp.robots.load("ur_like", tool="contact_tip")
    base = weldcpp.load_case(weldcpp.cases.bundled()[3]).bases["B"].pose
    for p in res.postures:
        for i in np.flatnonzero(np.isfinite(p.q).all(axis=1))[::25]:
            c, s = np.cos(p.spin[i]), np.sin(p.spin[i])
            Rz = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
            np.testing.assert_allclose(robot.fk(p.q[i], base_pose=base), res.path.contact_tips[i] @ Rz, atol=1e-9)


def test_closest_feasible_gives_parameters_that_work():
    found = weldcpp.closest_feasible("case4", robot="ur_like", base="B", seam="1.2")
    assert found is not None
    case = weldcpp.load_case(weldcpp.cases.bundled()[3])
    w = case.welding
    assert w.tilt_deg.min <= found.tilt_deg <= w.tilt_deg.max
    assert w.drag_deg.min <= found.drag_deg <= w.drag_deg.max
    assert w.speed_cm_min.min <= found.speed_cm_min <= w.speed_cm_min.max
    again = weldcpp.evaluate("case4", robot="ur_like", base="B", seam="1.2", camera=found.camera,
                             tilt_deg=found.tilt_deg, drag_deg=found.drag_deg, speed_cm_min=found.speed_cm_min)
    assert any(p.feasible for p in again.postures)
    defaults = weldcpp.evaluate("case4", robot="ur_like", base="B", seam="1.2")
    assert not any(p.feasible for p in defaults.postures)
    assert found.changed


def test_bad_arguments():
    with pytest.raises(ValueError, match="no base 'Z'"):
        weldcpp.evaluate("case1", base="Z")
    with pytest.raises(ValueError, match="no seam '7'"):
        weldcpp.evaluate("case1", seam="7")
    with pytest.raises(ValueError, match="unknown robot 'kuka'"):
        weldcpp.evaluate("case1", robot="kuka")
    with pytest.raises(ValueError, match="outside its range"):
        weldcpp.evaluate("case1", tilt_deg=70)


def _longest_run_by_loop(ok):
    """The first longest run of True, by walking the samples (the oracle)."""
    best, start = None, None
    for i, good in enumerate(ok):
        if not good:
            start = None
            continue
        start = i if start is None else start
        if best is None or i - start > best[1] - best[0]:
            best = (start, i)
    return best


def test_longest_run_is_the_first_longest_run_of_feasible_samples():
    from weldcpp.evaluation import _longest_run

    rng = np.random.default_rng(11)
    cases = [np.zeros(0, bool), np.zeros(5, bool), np.ones(7, bool), np.array([True]), np.array([False, True])]
    for _ in range(3000):  # ties between equal runs, runs at both ends, single samples
        n = int(rng.integers(1, 40))
        cases.append(rng.random(n) < rng.uniform(0.1, 0.95))
    for ok in cases:
        assert _longest_run(ok) == _longest_run_by_loop(ok), ok.astype(int).tolist()
    assert _longest_run(np.array([1, 1, 0, 1, 1, 0, 1], bool)) == (0, 1)  # the first of two equal runs
