"""Dynamic torques (issue 15) against independent oracles: Pinocchio's rnea on the same
URDF (inertias included), the statics at rest, joint 1 turning alone against a closed form
derived by hand, and the engine's path accelerations converging at second order. Then the
torque model and the study's dynamic-minus-static figures."""

import math

import numpy as np
import pinocchio as pin
import pytest
import weldcpp
from oracles import BASES, CYLINDERS, HOSE, MASSES, frames, joint_frames
from test_statics import pinocchio_model, pinocchio_q
from weldcpp import _core


@pytest.mark.parametrize("base_name", list(BASES))
def test_matches_pinocchio_rnea(robot, robot_name, base_name, rng):
    base = BASES[base_name]
    model, data = pinocchio_model(robot_name, base)
    Q = rng.uniform(-np.pi, np.pi, (1000, 6))
    QD = rng.uniform(-2, 2, (1000, 6))
    QDD = rng.uniform(-10, 10, (1000, 6))
    ours = robot.inverse_dynamics(Q, QD, QDD, base_pose=base)
    expected = np.array([pin.rnea(model, data, pinocchio_q(model, q), qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)])
    np.testing.assert_allclose(ours, expected, rtol=0, atol=1e-6)
    # The inertias matter here: the dynamic part is far from zero.
    assert np.abs(ours - robot.gravity_torques(Q, base_pose=base)).max() > 1.0


@pytest.mark.parametrize("base_name", list(BASES))
def test_at_rest_equals_the_statics(robot, base_name, rng):
    Q = rng.uniform(-np.pi, np.pi, (200, 6))
    zero = np.zeros_like(Q)
    base = BASES[base_name]
    np.testing.assert_allclose(robot.inverse_dynamics(Q, zero, zero, base_pose=base),
                               robot.gravity_torques(Q, base_pose=base), rtol=0, atol=1e-12)
    q = Q[0]
    np.testing.assert_allclose(robot.inverse_dynamics(q, np.zeros(6), np.zeros(6), base_pose=base),
                               robot.gravity_torques(q, base_pose=base), rtol=0, atol=1e-12)


def centripetal_load_j2(robot_name: str, q) -> float:
    """The torque joint 2 adds, per (rad/s)^2, when joint 1 turns at constant speed w with
    the other joints held, floor-mounted, q1 = 0. Derived by hand:

    With q1 = 0, joint 2's axis is z1 = (0, -1, 0) through o1 = (0, 0, d1) on the vertical
    axis of joint 1. Every body k carried by joint 2 (bodies 2..6 and the hose) turns
    rigidly about that axis at w: its centre of mass c_k = (x, y, z) accelerates by
    -w^2 (x, y, 0), and its angular momentum about c_k, I_k w (I_k its inertia tensor there,
    world axes, w = w e_z), changes by w x I_k w. The motor of joint 2 supplies
        tau_2 = z1 . sum_k [(c_k - o1) x m_k a_k + w x I_k w]  (+ the static part).
    (c - o1) x (-w^2)(x, y, 0) = w^2 (z' y, -z' x, 0) with z' = z - d1, so its z1 component is
    w^2 m x z': the outward pull m w^2 x at height z' above the shoulder axis. For a solid
    cylinder of axis u, I = I_t (1 - u u^T) + I_a u u^T (I_t = m (3 r^2 + L^2) / 12,
    I_a = m r^2 / 2), and w x I w = w^2 (I_a - I_t) u_z (-u_y, u_x, 0), whose z1 component is
    w^2 (I_t - I_a) u_x u_z. So
        tau_2 / w^2 = sum_k m_k x_k (z_k - d1) + sum_k (I_t,k - I_a,k) u_x,k u_z,k,
    the y coordinates dropping out, the hose a point mass (no second term)."""
    T, F = frames(robot_name, q), joint_frames(robot_name, q)  # F[k - 1]: body k's frame
    d1 = T[1][2, 3]
    total = 0.0
    for k in range(2, 7):
        m, com = MASSES[robot_name][k - 1]
        c = F[k - 1] @ np.array([*com, 1.0])
        total += m * c[0] * (c[2] - d1)
        r, length, axis = CYLINDERS[robot_name][k - 1]
        u = F[k - 1][:3, "xyz".index(axis)]
        total += (m * (3 * r**2 + length**2) / 12 - m * r**2 / 2) * u[0] * u[2]
    hose = T[2][:3, 3]
    total += HOSE * hose[0] * (hose[2] - d1)
    return total


@pytest.mark.parametrize("w", [0.5236, 2.0])
def test_joint1_alone_matches_the_closed_form(robot, robot_name, rng, w):
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, 6)
        q[0] = 0.0
        qd = np.array([w, 0, 0, 0, 0, 0])
        tau = robot.inverse_dynamics(q, qd, np.zeros(6))
        static = robot.gravity_torques(q)
        assert abs(tau[0]) < 1e-12  # a vertical joint 1 carries nothing at constant speed
        assert tau[1] - static[1] == pytest.approx(w**2 * centripetal_load_j2(robot_name, q), abs=1e-10)
    # A magnitude check of the load: at 5 rpm it is a small share of the 65 N·m limit.
    assert abs(0.5236**2 * centripetal_load_j2(robot_name, q)) < 6.5


def test_path_accelerations_converge_at_second_order():
    """The engine's accelerations (central second differences of the tracked joints) on case
    1's straight seam sampled at h, h/2 and h/4: the differences between levels shrink by 4
    (Richardson: error ~ h^2). h is chosen so that the finer samples contain the coarser."""
    h = 1.2 / 600.9  # the seam is 1.2 m long: 601, 1202 and 2404 samples
    res = {k: weldcpp.evaluate("case1", "ur_like", "A", "1", "front", max_step_m=h / k) for k in (1, 2, 4)}
    label = res[1].best.label
    acc = {}
    for k, r in res.items():
        p = next(x for x in r.postures if x.label == label)
        acc[k] = p.qdd[::k]  # the samples of the coarsest path
        np.testing.assert_allclose(r.path.s[::k], res[1].path.s, atol=1e-9)
    ok = np.isfinite(acc[1]).all(1) & np.isfinite(acc[2]).all(1) & np.isfinite(acc[4]).all(1)
    idx = np.flatnonzero(ok)
    idx = idx[10:-10]  # away from the ends of the tracked part (one-sided there)
    assert len(idx) > 100
    e1 = np.abs(acc[1][idx] - acc[2][idx]).max()
    e2 = np.abs(acc[2][idx] - acc[4][idx]).max()
    assert 3.5 < e1 / e2 < 4.5, (e1, e2)


def test_torque_model():
    static = weldcpp.evaluate("case2", "puma_like", "A", "1", "front")
    default = weldcpp.evaluate("case2", "puma_like", "A", "1", "front", torque_model="static")
    dynamic = weldcpp.evaluate("case2", "puma_like", "A", "1", "front", torque_model="dynamic")
    robot = weldcpp.robots.load("puma_like")
    for a, b, c in zip(static.postures, default.postures, dynamic.postures):
        np.testing.assert_array_equal(a.rules, b.rules)
        np.testing.assert_array_equal(a.q, c.q)
        np.testing.assert_array_equal(a.tau_dyn, c.tau_dyn)
        ok = np.isfinite(c.q).all(1)
        over_static = (np.abs(a.tau) / robot.torque_limits >= 1).any(1) & ok
        over_dynamic = (np.abs(c.tau_dyn) / robot.torque_limits >= 1).any(1) & ok
        np.testing.assert_array_equal(a.failing("torque"), over_static)
        np.testing.assert_array_equal(c.failing("torque"), over_dynamic)
        # The other rules do not depend on the torque model.
        other = ~np.uint8(weldcpp.evaluation.RULE_BITS["torque"])
        np.testing.assert_array_equal(a.rules & other, c.rules & other)
    with pytest.raises(ValueError, match="torque_model"):
        weldcpp.evaluate("case2", "puma_like", "A", "1", "front", torque_model="quasi")


def test_figures_and_shapes(rng):
    res = weldcpp.evaluate("case1", "puma_like", "A", "1", "front")
    robot = weldcpp.robots.load("puma_like")
    base = weldcpp.load_case(weldcpp.cases.bundled()[0]).bases["A"].pose
    p = res.best
    assert p.qdd.shape == p.tau_dyn.shape == p.q.shape
    i0, i1 = p.interval
    sl = slice(i0, i1 + 1)
    np.testing.assert_allclose(p.tau_dyn[sl], robot.inverse_dynamics(p.q[sl], p.qd[sl], p.qdd[sl], base_pose=base),
                               atol=1e-12)
    diff = np.abs(p.tau_dyn[sl] - p.tau[sl])
    assert p.tau_diff_max_nm == pytest.approx(diff.max(), abs=1e-12)
    pct = 100 * diff / robot.torque_limits
    assert p.tau_diff_max_pct == pytest.approx(pct.max(), abs=1e-10)
    assert p.tau_diff_max_joint == int(np.unravel_index(pct.argmax(), pct.shape)[1])
    dyn = 100 * np.abs(p.tau_dyn[sl]) / robot.torque_limits
    assert p.tau_dyn_mean_pct == pytest.approx(dyn.mean(), abs=1e-10)
    assert p.tau_dyn_max_pct == pytest.approx(dyn.max(), abs=1e-10)
    assert p.tau_dyn_max_joint == int(np.unravel_index(dyn.argmax(), dyn.shape)[1])


def test_inverse_dynamics_arguments(robot, rng):
    Q = rng.uniform(-np.pi, np.pi, (40, 6))
    QD, QDD = rng.normal(size=(40, 6)), rng.normal(size=(40, 6))
    batch = robot.inverse_dynamics(Q, QD, QDD, base_pose=BASES["wall"])
    assert batch.shape == (40, 6)
    for q, qd, qdd, t in zip(Q, QD, QDD, batch):
        np.testing.assert_array_equal(robot.inverse_dynamics(q, qd, qdd, base_pose=BASES["wall"]), t)
    # Non-contiguous input is copied, not misread.
    wide = np.zeros((40, 12))
    wide[:, ::2] = QD
    np.testing.assert_array_equal(robot.inverse_dynamics(Q, wide[:, ::2], QDD, base_pose=BASES["wall"]), batch)
    with pytest.raises(ValueError, match="qd: expected the shape of q"):
        robot.inverse_dynamics(Q, QD[0], QDD)
    with pytest.raises(ValueError, match="qdd"):
        robot.inverse_dynamics(Q[0], QD[0], np.zeros(5))
    bad = QDD.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match="qdd.*row 3"):
        robot.inverse_dynamics(Q, QD, bad)


def test_v_max_scaling_equals_an_engine_run_at_that_speed():
    """weldcpp.study.dynamics.at_speed rescales the speeds by k and the accelerations by k^2;
    the engine on the same path with its times divided by k gives the same torques."""
    from weldcpp.study import dynamics

    case = weldcpp.load_case(weldcpp.cases.bundled()[2])
    res = weldcpp.evaluate(case, "ur_like", "D", "1.1", "behind")
    p = res.best
    assert p.feasible or res.criterion.value > 0
    k = 863.8 / 90.0
    fig = dynamics.at_speed(case, "ur_like", "D", "1.1", "behind", p.label, 90.0 * k)
    robot = weldcpp.robots.load("ur_like", tool="contact_tip")
    raw = _core.evaluate_path(robot, res.path.contact_tips, res.path.times / k, case.bases["D"].pose, None)
    d = next(x for x in raw if x["label"] == p.label)
    limits = robot.torque_limits
    diff = np.abs(d["tau_dyn"] - d["tau"])
    assert fig["tau_diff_max_nm"] == pytest.approx(np.nanmax(diff), rel=1e-5)
    assert fig["tau_diff_max_pct"] == pytest.approx(np.nanmax(100 * diff / limits), rel=1e-5)
    # And it grows with the square of the speed.
    assert fig["tau_diff_max_nm"] == pytest.approx(k**2 * np.nanmax(np.abs(p.tau_dyn - p.tau)), abs=1e-6)


def test_study_dynamics_table():
    from weldcpp import study
    from weldcpp.tables import all_tables

    st = study.run_study(["case1", "case3"], robots=["ur_like"], cameras=["front", "behind"], relaxed=False)
    rows = st.dynamics
    assert [(r["case"], r["at"]) for r in rows] == [("case1", "default"), ("case3", "default"), ("case3", "v_max")]
    for r in rows:
        assert r["tau_diff_max_nm"] >= 0 and 1 <= r["tau_diff_max_joint"] <= 6
    c1 = next(s for s in st.summary if s["case"] == "case1")
    rec = next(x for x in st.records if x["best"] and (x["base"], x["seam"], x["camera"], x["posture"])
               == (c1["best_base"], c1["best_seam"], c1["best_camera"], c1["best_posture"]))
    assert rows[0]["tau_diff_max_nm"] == rec["tau_diff_max_nm"]
    assert rows[2]["speed_cm_min"] > 90 and math.isfinite(rows[2]["speed_cm_min"])
    table = next(t for t in all_tables(st.to_json())["summary"] if t.name == "dynamics")
    assert len(table.rows) == 3 and "tau_diff_max_nm" in table.markdown()
    assert st.settings["torque_model"] == "static"
