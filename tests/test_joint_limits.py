"""Joint position limits, rule 0 of feasibility (spec/robots.md "Joint position limits"): a
revolute joint's <limit lower upper> bounds the tracked, unwrapped angle, with no margin;
continuous joints are unlimited. The oracle is this file's own tracking: robot.ik at every
sample, the solution nearest the previous one, and numpy's unwrap of the chosen angles."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import weldcpp
from weldcpp import _core
from weldcpp.evaluation import _first_failure

PUMA = (Path(__file__).resolve().parents[1] / "urdf" / "puma_like.urdf").read_text()
LIMIT = _core.RULES["joint limit"]


def limited(joint: str, lower: float, upper: float, text: str = PUMA) -> str:
    """The PUMA-like URDF with ``joint`` made revolute with these position limits."""
    pattern = re.compile(rf'(<joint name="{joint}" type=")continuous(">.*?<limit )', re.DOTALL)
    out, n = pattern.subn(lambda m: f'{m.group(1)}revolute{m.group(2)}lower="{lower!r}" upper="{upper!r}" ', text)
    assert n == 1
    return out


def robot_of(tmp_path, text: str, name: str = "limited") -> weldcpp.Robot:
    f = tmp_path / f"{name}.urdf"
    f.write_text(text)
    return weldcpp.Robot.from_urdf(f, tool="weld_tip")


def rz(a: float) -> np.ndarray:
    T = np.eye(4)
    T[:2, :2] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
    return T


Q0 = np.array([2.5, 0.6, -0.9, 0.4, 1.0, 0.2])  # no posture collides with itself on the path
TURN = math.radians(90)  # the path turns the tool about the base's z axis by this much
N = 241


def turning_path(robot) -> tuple[np.ndarray, np.ndarray]:
    """The tool pose at Q0 turned about the base's z axis by 0..90 deg: joint 1 turns with
    it in every posture (the S+ postures from 2.5 rad past pi to 4.07 rad), at 0.2 rad/s,
    the other joints stay."""
    T0 = robot.fk(Q0)
    phi = np.linspace(0.0, TURN, N)
    return np.array([rz(p) @ T0 for p in phi]), np.arange(N) * (phi[1] / 0.2)


def oracle_angles(robot, poses: np.ndarray, start: np.ndarray) -> np.ndarray:
    """(N, 6) angles tracked from ``start`` (an IK solution of poses[0], wrapped): at every
    sample the IK solution nearest the previous one (max over joints of the angle between
    them), then np.unwrap over the samples, shifted by the turns the start was given."""
    chosen = [np.asarray(start, float)]
    for T in poses[1:]:
        sol = robot.ik(T).q
        gap = np.abs(np.angle(np.exp(1j * (sol - chosen[-1])))).max(axis=1)
        chosen.append(sol[int(np.argmin(gap))])
    return np.unwrap(np.array(chosen), axis=0)


def oracle_start(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """spec/robots.md: a joint whose wrapped IK value is outside its limits starts from the
    value + or - 2 pi where that is within them."""
    out = q.copy()
    for j in range(6):
        for turned in (q[j] + 2 * math.pi, q[j] - 2 * math.pi):
            if not lower[j] <= q[j] <= upper[j] and lower[j] <= turned <= upper[j]:
                out[j] = turned
    return out


def outside(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    return ((q < lower) | (q > upper)).any(axis=1)


def test_limits_are_read_from_revolute_joints_and_continuous_ones_are_unlimited(tmp_path):
    r = robot_of(tmp_path, limited("joint3", -2.5, 1.25))
    np.testing.assert_array_equal(r.position_lower, [-np.inf, -np.inf, -2.5, -np.inf, -np.inf, -np.inf])
    np.testing.assert_array_equal(r.position_upper, [np.inf, np.inf, 1.25, np.inf, np.inf, np.inf])
    for name in weldcpp.robots.paper():  # the paper's arms: continuous joints
        b = weldcpp.robots.load(name)
        assert np.isneginf(b.position_lower).all() and np.isposinf(b.position_upper).all()


@pytest.mark.parametrize(("lower", "upper"), [(1.0, -1.0), (0.5, 0.5)])
def test_an_empty_range_is_an_error_naming_the_joint(tmp_path, lower, upper):
    with pytest.raises(ValueError, match=r"joint 'joint4': <limit lower=\"[-0-9.]+\" upper=\"[-0-9.]+\"> expected "
                                         r"lower < upper"):
        robot_of(tmp_path, limited("joint4", lower, upper))


def test_a_revolute_joint_without_lower_and_upper_is_refused(tmp_path):
    # urdfdom reads both as 0 (the URDF default): a joint that cannot move.
    text = PUMA.replace('<joint name="joint2" type="continuous">', '<joint name="joint2" type="revolute">')
    with pytest.raises(ValueError, match="joint 'joint2'.*lower < upper.*without lower and upper"):
        robot_of(tmp_path, text)


@pytest.mark.parametrize(("lower", "upper"), [(-1.0, 3.6), (0.0, 6.0)])
def test_rule0_fails_exactly_where_the_unwrapped_angle_leaves_the_limits(tmp_path, lower, upper):
    """(-1, 3.6): the S+ postures' joint 1 passes pi (its IK value wraps to about -3.1,
    below the lower limit) and leaves at 3.6 rad. (0, 6): the S- postures start at
    -0.64 rad, outside, so they start at -0.64 + 2 pi and leave past 6 rad."""
    r = robot_of(tmp_path, limited("joint1", lower, upper))
    lo, hi = r.position_lower, r.position_upper
    poses, times = turning_path(r)
    s = np.linspace(0.0, 1.0, N)
    ik0 = r.ik(poses[0])
    tracks = _core.evaluate_path(r, poses, times, np.eye(4))
    assert len(tracks) == 8
    crossings = 0
    for t in tracks:
        start = ik0.q[list(ik0.labels).index(t["label"])]
        q = oracle_angles(r, poses, oracle_start(start, lo, hi))
        np.testing.assert_allclose(t["q"], q, atol=1e-9, rtol=0)
        out = outside(q, lo, hi)
        flagged = (t["rules"] & LIMIT) != 0
        np.testing.assert_array_equal(flagged, out, err_msg=t["label"])
        assert (t["limit_joint"][out] == 0).all() and (t["limit_joint"][~out] == -1).all()
        assert not (t["rules"] & ~np.uint8(LIMIT)).any(), "nothing else fails on this path"
        if out.any() and not out[0]:
            crossings += 1
            k = int(np.argmax(out))  # the first sample outside
            assert q[k - 1, 0] <= hi[0] < q[k, 0]
            f = _first_failure(t, s)
            assert (f.rule, f.what, f.sample) == ("joint limit", "joint 1", k)
    assert crossings == 4  # the four postures of one shoulder side cross the limit


def test_continuous_joints_never_fail_rule0(tmp_path):
    r = robot_of(tmp_path, PUMA, "continuous")
    poses, times = turning_path(r)
    for free in (False, True):
        tracks = _core.evaluate_path(r, poses[::4], times[::4], np.eye(4), free_spin=free)
        assert tracks and all(not (t["rules"] & LIMIT).any() for t in tracks)
        assert all((t["limit_joint"] == -1).all() for t in tracks)
        assert any(np.nanmax(t["q"][:, 0]) > math.pi for t in tracks)  # joint 1 turned past pi


def test_the_screen_stops_at_rule0(tmp_path):
    """whole_seam (the closest-parameter search's screen): a posture is checked up to its
    first failure, rule 0 included; the later samples are left unchecked (reach)."""
    r = robot_of(tmp_path, limited("joint1", -1.0, 3.6))
    poses, times = turning_path(r)
    ik0 = r.ik(poses[0])
    stopped = 0
    for t in _core.evaluate_path(r, poses, times, np.eye(4), whole_seam=True):
        start = ik0.q[list(ik0.labels).index(t["label"])]
        out = outside(oracle_angles(r, poses, oracle_start(start, r.position_lower, r.position_upper)),
                      r.position_lower, r.position_upper)
        if not out.any():
            assert not t["rules"].any()
            continue
        stopped += 1
        k = int(np.argmax(out))
        assert t["rules"][k] == LIMIT and not t["rules"][:k].any()
        assert (t["rules"][k + 1:] == _core.RULES["reach"]).all()
    assert stopped == 4


@pytest.mark.parametrize(("lower", "upper"), [(-0.3, 0.5), (0.0, 0.4), (-math.pi, 0.6)])
def test_free_spin_keeps_the_limits_and_does_at_least_as_well_as_the_front_spin(tmp_path, lower, upper):
    """A straight seam at a constant torch orientation, joint 6 limited: the spin turns
    joint 6, so the free spin's DP must choose spins within its limits (a DP that ignored
    rule 0 chose spins whose joint 6 is outside and lost to the front spin on several
    postures). Every returned track is judged on its own angles."""
    r = robot_of(tmp_path, limited("joint6", lower, upper))
    T0 = r.fk(np.array([0.3, -0.6, 0.3, 0.4, 1.0, 0.2]))
    poses = np.repeat(T0[None], 101, axis=0)
    poses[:, 0, 3] += np.linspace(0.0, 0.2, 101)
    times = np.arange(101) * (0.002 / 0.015)
    front = {t["label"]: t for t in _core.evaluate_path(r, poses, times, np.eye(4))}
    free = _core.evaluate_path(r, poses, times, np.eye(4), free_spin=True)

    def run(t) -> int:
        return 0 if t["interval"] is None else t["interval"][1] - t["interval"][0] + 1

    assert any((t["rules"] & LIMIT).any() for t in front.values())  # the front spin meets the limits
    for t in free:
        tracked = np.isfinite(t["q"]).all(axis=1)
        np.testing.assert_array_equal((t["rules"] & LIMIT) != 0,
                                      tracked & outside(np.nan_to_num(t["q"]), r.position_lower, r.position_upper))
        if t["label"] in front:
            assert run(t) >= run(front[t["label"]]), t["label"]


def test_a_free_spin_run_starts_within_the_limits(tmp_path):
    """One sample: the DP's run is its start alone. The front spin (the DP's first
    candidate) has joint 6 at 0.2 rad, below the limits; some of the other spins (every
    10 deg, each pose solved here by robot.ik) put a posture's joint 6 within them. Exactly
    the postures that have such a spin come back within the limits."""
    r = robot_of(tmp_path, limited("joint6", 0.5, 1.0))
    T0 = r.fk(np.array([0.3, -0.6, 0.3, 0.4, 1.0, 0.2]))
    fronts = [t for t in _core.evaluate_path(r, T0[None], [0.0], np.eye(4)) if abs(t["q"][0, 5] - 0.2) < 1e-9]
    assert fronts and all(t["rules"][0] == LIMIT for t in fronts)
    within = set()
    for k in range(36):
        sol = r.ik(T0 @ rz(math.radians(10 * k)))
        within |= {lab for lab, q in zip(sol.labels, sol.q) if 0.5 <= q[5] <= 1.0}
    assert 0 < len(within) < 8
    free = _core.evaluate_path(r, T0[None], [0.0], np.eye(4), free_spin=True)
    assert len(free) == 8
    for t in free:
        assert (t["rules"][0] == 0) == (t["label"] in within), (t["label"], t["q"][0], t["spin"])
