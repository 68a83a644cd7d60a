"""issue 16: property-based tests (hypothesis) of the array API of weldcpp._core, and of
the URDF loader under random mutations of its numbers.

Each example corrupts one argument of one call: a random shape, dtype (float16..64,
integers, bool, complex, object, strings), memory layout (Fortran order, strides, a
broadcast view, read-only) and special values (NaN, +-inf, 1e300, -0.0, 5e-324, small
perturbations). It runs in a forked child (tests/forked.py) with a time limit, so that a
crash or a hang fails the example instead of killing the runner.

The oracle is numpy's own reading of the input, written here independently of the C++
validation: it says whether the input is valid and, if not, which argument is wrong.
Invalid input must raise a ValueError whose message starts with that argument's name;
valid input must give results of the documented shape, finite, equal to the call on a
dense float64 copy (the conversion is exact), and for the IK FK(IK(X)) = X.

Examples: WELDCPP_HYPOTHESIS_EXAMPLES in total over the tests of this file (default 2400,
so that CI runs at least 2,000), with a fixed seed; raise it for a longer search."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest
import weldcpp
from forked_core import run_forked
from hypothesis import HealthCheck, Phase, given, seed, settings
from hypothesis import strategies as st
from weldcpp import _core

TOTAL_EXAMPLES = int(os.environ.get("WELDCPP_HYPOTHESIS_EXAMPLES", "2400"))
PROPERTY_TESTS = 8  # the @given tests below share TOTAL_EXAMPLES
SEED = 20261216
TIME_LIMIT_S = 30.0  # per example: a hang, not a speed limit (the machine is shared)

ROBOTS = {name: weldcpp.robots.load(name) for name in ("ur_like", "puma_like")}
SCENE = _core.Scene()
FLOOR = np.eye(4)
FLOOR[2, 3] = -0.02
SCENE.add_box("floor", np.array([3.0, 3.0, 0.02]), FLOOR)
SCENE.add_sphere("ball", 0.05, np.eye(4) + np.eye(4, k=3) * 2.0)  # at x = 2 m

PROPERTIES = settings(max_examples=max(1, TOTAL_EXAMPLES // PROPERTY_TESTS), deadline=None, database=None,
                      phases=(Phase.explicit, Phase.generate, Phase.shrink),
                      suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

SPECIAL = [np.nan, np.inf, -np.inf, 1e300, -1e300, 0.0, -0.0, 5e-324, 1.0, 1e-12, 1e-6]
REAL_KINDS = "biuf"


# --- the oracle: numpy's reading of the input -----------------------------------------

def as_float(a):
    """The input as the binding must read it (None when it is not real numbers)."""
    arr = np.asarray(a) if not isinstance(a, list) or _regular(a) else None
    if arr is None or arr.dtype.kind not in REAL_KINDS:
        return None
    return np.array(arr, dtype=np.float64, order="C")  # keeps 0-d (ascontiguousarray makes it 1-d)


def _regular(a) -> bool:
    try:
        np.asarray(a, dtype=object)
        np.asarray(a)
        return True
    except ValueError:
        return False


def joints_error(a, name: str, batch_only: bool = False, single_only: bool = False, bound: float = np.inf):
    q = as_float(a)
    if q is None:
        return name
    single = q.ndim == 1 and q.shape[0] == 6
    batch = q.ndim == 2 and q.shape[1] == 6
    if (single and batch_only) or (batch and single_only) or not (single or batch):
        return name
    return None if np.isfinite(q).all() and (np.abs(q) <= bound).all() else name


def pose_problem(m: np.ndarray) -> bool:
    """weldcpp/io/validate.hpp's rule, read independently: finite, last row exact, rotation
    within 1e-9, translation within 1e6 m."""
    if not np.isfinite(m).all() or not (m[3] == [0, 0, 0, 1]).all():
        return True
    R = m[:3, :3]
    with np.errstate(all="ignore"):  # 1e300 squares to inf: not a rotation either way
        if not np.abs(R.T @ R - np.eye(3)).max() <= 1e-9 or not abs(np.linalg.det(R) - 1) <= 1e-9:
            return True
    return np.abs(m[:3, 3]).max() > 1e6


def pose_error(a, name: str, batch: bool):
    m = as_float(a)
    if m is None:
        return name
    if batch:
        if m.ndim != 3 or m.shape[1:] != (4, 4):
            return name
        return name if any(pose_problem(x) for x in m) else None
    if m.shape != (4, 4):
        return name
    return name if pose_problem(m) else None


# --- strategies ------------------------------------------------------------------------

def random_rotation(rng) -> np.ndarray:
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def valid_pose(rng, reach: float = 0.8) -> np.ndarray:
    X = np.eye(4)
    X[:3, :3] = random_rotation(rng)
    X[:3, 3] = rng.uniform(-reach, reach, 3)
    return X


@st.composite
def hostile(draw, valid: np.ndarray, corrupt: bool = True):
    """`valid` or a corruption of it: shape, special values, dtype, layout."""
    a = valid.copy()
    if corrupt and draw(st.booleans()):
        # A different shape: more or fewer rows, a wrong last axis, a scalar, empty.
        shape = draw(st.lists(st.integers(0, 7), min_size=0, max_size=4))
        if draw(st.booleans()) and a.ndim >= 1:
            shape = [draw(st.integers(0, 5))] + list(a.shape[1:]) if a.ndim > 1 else [draw(st.integers(0, 8))]
        a = np.resize(a, shape) if a.size else np.zeros(shape)
    if corrupt and a.size and draw(st.booleans()):
        flat = a.reshape(-1)
        for _ in range(draw(st.integers(1, 3))):
            i = draw(st.integers(0, flat.size - 1))
            v = draw(st.sampled_from(SPECIAL))
            flat[i] = flat[i] + v if v in (1e-12, 1e-6) else v
    dtype = draw(st.sampled_from(["float64"] * 6 + ["float32", "float16", "int64", "int32", "uint8", "bool"]
                                 + (["complex128", "object", "<U8"] if corrupt else [])))
    with np.errstate(all="ignore"):
        a = a.astype(dtype)
    layout = draw(st.sampled_from(["c", "c", "fortran", "strided", "broadcast", "readonly", "list"]))
    if layout == "fortran":
        a = np.asfortranarray(a)
    elif layout == "strided" and a.ndim >= 1:
        big = np.zeros((a.shape[0] * 2,) + a.shape[1:], dtype=a.dtype)
        big[::2] = a
        a = big[::2]
    elif layout == "broadcast" and a.ndim >= 1 and a.shape[0] >= 1:
        a = np.broadcast_to(a[:1], a.shape)  # every row the first one, stride 0
    elif layout == "readonly":
        a.setflags(write=False)
    elif layout == "list" and a.dtype.kind in REAL_KINDS:
        return a.tolist()
    return a


# A bundled robot and a seeded generator for the valid values around the hostile one.
ROBOT_AND_RNG = st.tuples(st.sampled_from(sorted(ROBOTS)), st.integers(0, 2**32 - 1)).map(
    lambda t: (ROBOTS[t[0]], np.random.default_rng(t[1])))


def joints_strategy(n_min: int = 0, n_max: int = 6):
    return st.builds(lambda n, s: np.random.default_rng(s).uniform(-np.pi, np.pi, (n, 6)),
                     st.integers(n_min, n_max), st.integers(0, 2**32 - 1))


def check_outcome(out, expected_error: str | None):
    """The contract: no crash, no hang, no print; an error is a ValueError naming the
    argument; valid input returns."""
    assert out.kind not in ("crash", "hang"), str(out)
    assert out.stderr == b"", f"the library printed: {out.stderr[:300]!r}"
    if expected_error is None:
        assert out.kind == "ok", f"valid input refused: {out}"
        return out.value
    assert out.kind == "error", f"invalid {expected_error} accepted, returned {out.value!r:.200}"
    assert out.error_type == "ValueError", str(out)
    assert re.match(rf"{re.escape(expected_error)}\b", out.message), f"does not name {expected_error}: {out}"
    return None


# --- properties ------------------------------------------------------------------------

JOINT_CALLS = {
    "fk": lambda r, q: r.fk(q),
    "link_poses": lambda r, q: r.link_poses(q)["weld_tip"],
    "jacobian": lambda r, q: r.jacobian(q),
    "gravity_torques": lambda r, q: r.gravity_torques(q),
    "singularity": lambda r, q: np.asarray(r.singularity(q)["shoulder"], dtype=float),
    "is_singular": lambda r, q: np.asarray(r.is_singular(q)),
}
OUT_SHAPE = {"fk": (4, 4), "link_poses": (4, 4), "jacobian": (6, 6), "gravity_torques": (6,),
             "singularity": (), "is_singular": ()}


@seed(SEED)
@PROPERTIES
@given(data=st.data(), name=st.sampled_from(sorted(JOINT_CALLS)), robot=st.sampled_from(sorted(ROBOTS)),
       single=st.booleans())
def test_joint_arrays(data, name, robot, single):
    q = data.draw(hostile(data.draw(joints_strategy(1, 1))[0] if single else data.draw(joints_strategy())))
    r = ROBOTS[robot]
    out = run_forked(lambda: JOINT_CALLS[name](r, q), TIME_LIMIT_S)
    value = check_outcome(out, joints_error(q, "q"))
    if value is not None:
        dense = as_float(q)
        rows = () if dense.ndim == 1 else (dense.shape[0],)
        assert value.shape == rows + OUT_SHAPE[name]
        assert np.isfinite(value.astype(float)).all()
        # The conversion is exact: the same numbers as for a dense float64 copy.
        np.testing.assert_array_equal(value, JOINT_CALLS[name](r, dense))


@seed(SEED)
@PROPERTIES
@given(data=st.data(), robot=st.sampled_from(sorted(ROBOTS)))
def test_inverse_dynamics_arrays(data, robot):
    n = data.draw(st.integers(0, 4))
    which = data.draw(st.sampled_from(["q", "qd", "qdd"]))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    args = {k: rng.uniform(-2, 2, (n, 6)) for k in ("q", "qd", "qdd")}
    args[which] = data.draw(hostile(args[which]))
    r = ROBOTS[robot]
    out = run_forked(lambda: r.inverse_dynamics(args["q"], args["qd"], args["qdd"]), TIME_LIMIT_S)
    dense = as_float(args[which])
    # Speeds and accelerations within 1e6 rad/s (rad/s^2): beyond, RNE's products overflow.
    bad = joints_error(args[which], which, bound=np.inf if which == "q" else 1e6)
    if bad is None and dense.shape != (n, 6):
        bad = "qd" if which == "q" else which  # qd and qdd must have the shape of q (checked after q)
    value = check_outcome(out, bad)
    if value is not None:
        assert value.shape == (n, 6) and np.isfinite(value).all()


def fk_of_ik_holds(robot, X, q, valid):
    for k in np.flatnonzero(valid):
        if np.abs(robot.fk(q[k]) - X).max() > 1e-7:
            return False
    return True


@seed(SEED)
@PROPERTIES
@given(data=st.data(), robot_rng=ROBOT_AND_RNG, batch=st.booleans())
def test_pose_arrays_ik(data, robot_rng, batch):
    r, rng = robot_rng
    # Reachable poses: the FK of random joints.
    valid = r.fk(rng.uniform(-np.pi, np.pi, (data.draw(st.integers(0, 5)), 6)))
    poses = data.draw(hostile(valid if batch else valid[0] if len(valid) else np.eye(4)))
    if batch:
        out = run_forked(lambda: r.ik_batch(poses), TIME_LIMIT_S)
        result = check_outcome(out, pose_error(poses, "poses", batch=True))
        if result is not None:
            q, ok = result
            X = as_float(poses)
            assert q.shape == (len(X), 8, 6) and ok.shape == (len(X), 8)
            assert all(fk_of_ik_holds(r, X[i], q[i], ok[i]) for i in range(len(X)))
    else:
        out = run_forked(lambda: r.ik(poses).q, TIME_LIMIT_S)
        q = check_outcome(out, pose_error(poses, "pose", batch=False))
        if q is not None:
            assert fk_of_ik_holds(r, as_float(poses), q, np.ones(len(q), bool))


@seed(SEED)
@PROPERTIES
@given(data=st.data(), robot_rng=ROBOT_AND_RNG)
def test_base_pose_arrays(data, robot_rng):
    r, rng = robot_rng
    base = data.draw(hostile(valid_pose(rng)))
    q = rng.uniform(-np.pi, np.pi, 6)
    call = data.draw(st.sampled_from(["fk", "gravity_torques", "check"]))
    calls = {"fk": lambda b: r.fk(q, b), "gravity_torques": lambda b: r.gravity_torques(q, b),
             "check": lambda b: np.array(bool(SCENE.check(r, q, b)))}
    out = run_forked(lambda: calls[call](base), TIME_LIMIT_S)
    value = check_outcome(out, pose_error(base, "base_pose", batch=False))
    if value is not None:
        np.testing.assert_array_equal(value, calls[call](as_float(base)))


@seed(SEED)
@PROPERTIES
@given(data=st.data(), robot_rng=ROBOT_AND_RNG)
def test_check_batch_arrays(data, robot_rng):
    r, rng = robot_rng
    n = data.draw(st.integers(0, 5))
    q = rng.uniform(-np.pi, np.pi, (n, 6))
    per_row = data.draw(st.booleans())
    base = np.array([valid_pose(rng, 0.1) for _ in range(n)]).reshape(n, 4, 4) if per_row else valid_pose(rng, 0.1)
    which = data.draw(st.sampled_from(["q", "base_pose"]))
    if which == "q":
        q = data.draw(hostile(q))
        bad = joints_error(q, "q", batch_only=True)
    else:
        base = data.draw(hostile(base))
        b = as_float(base)
        bad = "base_pose" if b is None else (
            pose_error(base, "base_pose", batch=True) if b.ndim == 3 and b.shape[0] == n
            else pose_error(base, "base_pose", batch=False))
    if bad is None and per_row and which == "q" and len(as_float(q)) != n:
        bad = "base_pose"  # one base per row of q, checked after q
    out = run_forked(lambda: SCENE.check_batch(r, q, base), TIME_LIMIT_S)
    value = check_outcome(out, bad)
    if value is not None:
        # The oracle: Scene.check row by row (the single call shares no batch code).
        dq, db = as_float(q), as_float(base)
        expect = [bool(SCENE.check(r, dq[i], db if db.ndim == 2 else db[i])) for i in range(len(dq))]
        assert value.tolist() == expect


@seed(SEED)
@PROPERTIES
@given(data=st.data(), s=st.integers(0, 2**32 - 1))
def test_scene_arrays(data, s):
    rng = np.random.default_rng(s)
    which = data.draw(st.sampled_from(["size", "pose", "radius", "length"]))
    size = rng.uniform(0.01, 1.0, 3)
    pose = valid_pose(rng)
    radius, length = 0.1, 0.2
    if which == "size":
        size = data.draw(hostile(size))
        dense = as_float(size)
        bad = "size" if dense is None or dense.shape != (3,) else (
            "box size" if not all(0 < v <= 1e6 for v in dense) else None)
        call = lambda sc: sc.add_box("b", size, pose)
    elif which == "pose":
        pose = data.draw(hostile(pose))
        bad = pose_error(pose, "pose", batch=False)
        call = lambda sc: sc.add_sphere("s", radius, pose)
    else:
        v = data.draw(st.sampled_from(SPECIAL + [-1.0, 1e7, 0.3]))
        radius, length = (v, length) if which == "radius" else (radius, v)
        bad = None if 0 < v <= 1e6 else f"cylinder {which}"
        call = lambda sc: sc.add_cylinder("c", radius, length, pose)

    def run():
        sc = _core.Scene()
        call(sc)
        return len(sc)
    check_outcome(run_forked(run, TIME_LIMIT_S), bad)


@seed(SEED)
@PROPERTIES
@given(data=st.data(), s=st.integers(0, 2**32 - 1), free_spin=st.booleans())
def test_evaluate_path_arrays(data, s, free_spin):
    rng = np.random.default_rng(s)
    r = ROBOTS["ur_like"]
    n = data.draw(st.integers(1, 5))
    q0 = np.array([0.1, -1.0, 1.2, -0.5, 1.1, 0.3])
    poses = r.fk(q0 + np.linspace(0, 0.01, n)[:, None])
    times = np.arange(n, dtype=float) * 0.5
    base = np.eye(4)
    which = data.draw(st.sampled_from(["poses", "times", "base_pose"]))
    if which == "poses":
        poses = data.draw(hostile(poses))
        bad = pose_error(poses, "poses", batch=True)
        if bad is None and len(as_float(poses)) == 0:
            bad = "poses"  # a path needs a sample
        elif bad is None and len(as_float(poses)) != n:
            bad = "times"  # one time per pose
    elif which == "times":
        times = data.draw(hostile(times))
        t = as_float(times)
        bad = "times" if (t is None or t.ndim != 1 or len(t) != n or not np.isfinite(t).all()
                          or (np.diff(t) <= 0).any()) else None
    else:
        base = data.draw(hostile(base + np.eye(4, k=3) * rng.uniform(-0.01, 0.01)))
        bad = pose_error(base, "base_pose", batch=False)
    out = run_forked(lambda: [d["rules"] for d in _core.evaluate_path(
        r, poses, times, base, SCENE, free_spin=free_spin, threads=int(rng.integers(0, 3)))], TIME_LIMIT_S)
    rules = check_outcome(out, bad)
    if rules is not None:
        assert all(x.shape == (n,) for x in rules)


# A random attribute of the bundled URDF replaced by a hostile value.
URDF_XML = weldcpp.robots.urdf_path("ur_like").read_text()
URDF_NUMBERS = list(re.finditer(r'(?<==")[-+0-9.e ]+(?=")', URDF_XML))
HOSTILE_TEXT = ["nan", "inf", "-inf", "1e300", "-1", "0", "abc", "", "1 2", "nan nan nan", "1e-300", "0x10", "  ",
                "1e999", "1,5"]


@seed(SEED)
@PROPERTIES
@given(k=st.integers(0, len(URDF_NUMBERS) - 1), value=st.sampled_from(HOSTILE_TEXT))
def test_urdf_number_mutations(k, value):
    m = URDF_NUMBERS[k]
    xml = URDF_XML[:m.start()] + value + URDF_XML[m.end():]

    def load():
        robot = _core.Robot.from_urdf_string(xml)
        return robot.fk(np.zeros(6)), robot.gravity_torques(np.full(6, 0.3))
    out = run_forked(load, TIME_LIMIT_S)
    assert out.kind not in ("crash", "hang"), str(out)
    assert out.stderr == b"", f"the library printed: {out.stderr[:300]!r}"
    if out.kind == "error":
        assert out.error_type == "ValueError" and out.message.startswith("<string>: "), str(out)
    else:
        # Loaded: every number it kept is usable (no NaN pose or torque downstream).
        pose, tau = out.value
        assert np.isfinite(pose).all() and np.isfinite(tau).all(), f"{value!r} at {m.group()!r} loaded into NaN"


@pytest.mark.parametrize("robot", sorted(ROBOTS))
def test_oracle_accepts_the_valid_inputs(robot):
    # The oracle itself: valid inputs are read as valid (a test that could not fail would
    # otherwise pass on refusal alone).
    rng = np.random.default_rng(1)
    r = ROBOTS[robot]
    assert joints_error(rng.uniform(-3, 3, (4, 6)), "q") is None
    assert pose_error(r.fk(rng.uniform(-3, 3, (4, 6))), "poses", batch=True) is None
    assert pose_error(valid_pose(rng), "pose", batch=False) is None
    bad = valid_pose(rng)
    bad[0, 0] += 1e-6
    assert pose_error(bad, "pose", batch=False) == "pose"
