"""The feasibility engine on one seam of ~1,000 samples, every posture (case 1, seam "1",
base A, on case 1's scene): weldcpp._core.evaluate_path, next to the same work glued from
peers in Python in the same run — ur-analytic-ik for IK, numpy for the nearest-solution
tracking, joint speeds and singularity tests, Pinocchio for static torques, and coal
through Pinocchio's geometry model for collisions with the 0.01 m margin.

ur-analytic-ik only knows real UR arms, so its part is a stand-in: the same number of
closed-form solves (one per sample, 8 solutions each) on UR5e poses. The solutions the glue
then tracks are ur_like's, computed outside the timed region by weldcpp's ik_batch.
The glue's per-rule counts are printed next to weldcpp's as a check that both do the same
work.

Run: .venv/bin/python benchmarks/bench_evaluation.py
"""

from __future__ import annotations

import gc
import time
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import ur_analytic_ik
import weldcpp
from common import table

ROOT = Path(__file__).resolve().parents[1]
MARGIN = 0.01  # spec/robots.md: collision margin, metres
SING_DEG = 6.0  # spec/robots.md: singularity margin
D1 = 0.117  # spec/robots.md: ur_like's d_1
JUMP_TOL = np.radians(10.0)  # evaluate_path's default jump_tol_deg: a branch change
RULES = weldcpp._core.RULES


def best_of(f, repeats: int):
    """(best wall time in s, that run's result) over `repeats` calls of f(), with the garbage
    collector off while timing (as timeit does)."""
    best, out = float("inf"), None
    for _ in range(repeats):
        gc.collect()
        gc.disable()
        try:
            t0 = time.perf_counter()
            r = f()
            t = time.perf_counter() - t0
        finally:
            gc.enable()
        if t < best:
            best, out = t, r
    return best, out


class Glue:
    """The check of evaluate_path rebuilt from peers: a Pinocchio model and geometry model
    of urdf/ur_like.urdf plus the case's scene objects, with the pairs spec/robots.md checks."""

    def __init__(self, case, base):
        urdf = str(weldcpp.robots.urdf_path("ur_like"))
        self.model = pin.buildModelFromUrdf(urdf)
        self.data = self.model.createData()
        R = base.pose[:3, :3]
        self.model.gravity.linear = R.T @ np.array([0.0, 0.0, -9.81])  # gravity seen from the base
        gm = pin.buildGeomFromUrdf(self.model, urdf, pin.GeometryType.COLLISION)
        robot_ids = list(range(gm.ngeoms))
        # Scene objects fixed to the universe, placed in the robot's base frame.
        inv = np.linalg.inv(base.pose)
        scene_ids = []
        for o in case.scene_objects.values():
            if o.kind != "box":
                raise NotImplementedError("case 1's scene is boxes only")
            T = inv @ o.pose
            g = pin.GeometryObject(o.name, 0, 0, pin.SE3(T[:3, :3], T[:3, 3]), coal.Box(*o.size))
            scene_ids.append((gm.addGeometryObject(g), o))
        # spec/robots.md allowed collisions (cpp/src/collision/collision_allowed.cpp, written again):
        # the bodies are the parent joints (link6, flange, torch, nozzle and camera are
        # one body on joint 6, the base is body 0).
        body = [gm.geometryObjects[i].parentJoint for i in robot_ids]
        names = [gm.geometryObjects[i].name for i in robot_ids]
        for a in robot_ids:
            for b in robot_ids:
                if a < b and abs(body[a] - body[b]) > 1:  # not one body, not adjacent
                    gm.addCollisionPair(pin.CollisionPair(a, b))
        for a in robot_ids:
            for i, o in scene_ids:
                if body[a] == 0 and o.name == base.mounted_on:  # the base on its mount
                    continue
                if names[a].startswith("nozzle") and o.workpiece:  # the nozzle on the work
                    continue
                gm.addCollisionPair(pin.CollisionPair(a, i))
        self.gm = gm
        self.gd = pin.GeometryData(gm)
        for r in self.gd.collisionRequests:
            r.security_margin = MARGIN
        self.n_self = sum(1 for p in gm.collisionPairs if p.second < len(robot_ids))
        self.n_scene = len(gm.collisionPairs) - self.n_self
        self.idx_q = [self.model.joints[j].idx_q for j in range(1, 7)]
        self.speed_limits, self.torque_limits = self.model.velocityLimit, self.model.effortLimit

    def run(self, ur5e_poses, sols, valid, local, times):
        """The whole check; returns (rules (P, N) bit flags, tracked q (P, N, 6), seconds per stage)."""
        stages = {}
        t0 = time.perf_counter()
        # 1. IK, the stand-in: the same number of closed-form solves, 8 solutions each.
        for X in ur5e_poses:
            ur_analytic_ik.ur5e.inverse_kinematics(X)
        t1 = time.perf_counter()
        stages["IK (ur-analytic-ik, UR5e stand-in)"] = t1 - t0
        # 2. Postures at the seed sample, each followed by the nearest solution (max-norm,
        # unwrapped), as evaluate_path does.
        n = len(times)
        reach = valid.any(axis=1)
        seed = 0 if reach[0] else int(np.argmin(np.where(reach, np.linalg.norm(local[:, :3, 3], axis=1), np.inf)))
        q0 = sols[seed][valid[seed]]
        P = len(q0)
        Q = np.full((P, n, 6), np.nan)
        rules = np.zeros((P, n), np.uint8)
        Q[:, seed] = q0
        for d in (+1, -1):
            prev = q0.copy()
            i = seed + d
            while 0 <= i < n:
                s = sols[i][valid[i]]
                if len(s) == 0:
                    rules[:, i] |= RULES["reach"]
                else:
                    u = s[None] + 2 * np.pi * np.round((prev[:, None] - s[None]) / (2 * np.pi))  # (P, k, 6)
                    dist = np.abs(u - prev[:, None]).max(axis=2)
                    k = dist.argmin(axis=1)
                    q = u[np.arange(P), k]
                    rules[dist[np.arange(P), k] > JUMP_TOL, i] |= RULES["reach"]
                    Q[:, i] = prev = q
                i += d
        t2 = time.perf_counter()
        stages["tracking (numpy)"] = t2 - t1
        # 3. Torques (Pinocchio) and collisions (coal via Pinocchio) at every tracked sample;
        # continuous joints are (cos, sin) pairs in Pinocchio.
        ok = ~np.isnan(Q[..., 0])
        X = np.empty((P, n, self.model.nq))
        X[..., self.idx_q], X[..., np.add(self.idx_q, 1)] = np.cos(Q), np.sin(Q)
        X = X[ok]
        model, data, gm, gd = self.model, self.data, self.gm, self.gd
        tau = np.full((P, n, 6), np.nan)
        tau[ok] = [pin.computeGeneralizedGravity(model, data, x) for x in X]
        tb = time.perf_counter()
        coll = np.zeros((P, n), bool)
        wrist = np.full((P, n, 3), np.nan)
        c, w = [], []
        for x in X:
            pin.updateGeometryPlacements(model, data, gm, gd, x)
            c.append(pin.computeCollisions(gm, gd, True))
            w.append(data.oMi[6].translation)  # origin of DH frame 5, for the shoulder test
        coll[ok], wrist[ok] = c, w
        t3 = time.perf_counter()
        stages["(cos, sin) q, gravity (Pinocchio)"] = tb - t2
        stages["collision (Pinocchio + coal)"] = t3 - tb
        # 4. Singularity (joint-angle tests of ik.hpp), joint speeds and torque limits, numpy.
        to_pi = lambda a: np.degrees(np.abs(np.remainder(a + np.pi / 2, np.pi) - np.pi / 2))
        # spec/robots.md: theta_i = q_i. Wrist: q5 near 0 or pi; elbow: q3 near 0 or pi; shoulder:
        # the wrist point's angle seen from axis 1, in the arm's plane (D1 above the base).
        rho = np.cos(Q[..., 0]) * wrist[..., 0] + np.sin(Q[..., 0]) * wrist[..., 1]
        shoulder = np.degrees(np.arctan2(np.abs(rho), np.abs(wrist[..., 2] - D1)))
        sing = (shoulder < SING_DEG) | (to_pi(Q[..., 2]) < SING_DEG) | (to_pi(Q[..., 4]) < SING_DEG)
        rules[ok & sing] |= RULES["singularity"]
        rules[ok & (np.abs(tau) / self.torque_limits >= 1).any(axis=2)] |= RULES["torque"]
        rules[coll] |= RULES["collision"]
        # spec/welding.md: finite differences, central where both neighbours are tracked.
        qd = np.full_like(Q, np.nan)
        prev_ok = np.zeros_like(ok)
        prev_ok[:, 1:] = ok[:, :-1] & ok[:, 1:]
        next_ok = np.zeros_like(ok)
        next_ok[:, :-1] = ok[:, 1:] & ok[:, :-1]
        dq_f = np.zeros_like(Q)
        dq_f[:, :-1] = (Q[:, 1:] - Q[:, :-1]) / np.diff(times)[None, :, None]
        dq_b = np.zeros_like(Q)
        dq_b[:, 1:] = dq_f[:, :-1]
        dq_c = np.zeros_like(Q)
        dq_c[:, 1:-1] = (Q[:, 2:] - Q[:, :-2]) / (times[2:] - times[:-2])[None, :, None]
        both, fwd, bwd = prev_ok & next_ok, next_ok & ~prev_ok, prev_ok & ~next_ok
        qd[both], qd[fwd], qd[bwd] = dq_c[both], dq_f[fwd], dq_b[bwd]
        qd[ok & ~prev_ok & ~next_ok] = 0.0
        rules[(np.abs(qd) / self.speed_limits >= 1).any(axis=2)] |= RULES["speed"]
        stages["singularity, speed, torque limits (numpy)"] = time.perf_counter() - t3
        return rules, Q, stages


def counts(rules) -> dict:
    return {name: int(((rules & bit) != 0).sum()) for name, bit in RULES.items()}


def main() -> None:
    case = weldcpp.load_case(ROOT / "cases" / "case1_upward_seam.yaml")
    base = case.bases["A"]
    path = case.path("1", max_step_m=0.0012)
    n = len(path.times)
    robot = weldcpp.robots.load("ur_like", tool="contact_tip")
    scene = case.scene()

    def ours(threads=0):
        return weldcpp._core.evaluate_path(robot, path.contact_tips, path.times, base.pose, scene,
                                           mount=base.mounted_on, threads=threads)

    ours()  # warm-up: the scene's collision model for this robot is built on first use
    t_ours, tracks = best_of(ours, 20)  # postures over both cores (the default)
    t_ours_1, _ = best_of(lambda: ours(threads=1), 20)
    # What a placement sweep asks (weldcpp.placement): the same verdicts and figures, without
    # the exact pair distances, the dynamic torques or the torques of samples rules 1-3 fail.
    t_lean_1, lean = best_of(lambda: weldcpp._core.evaluate_path(
        robot, path.contact_tips, path.times, base.pose, scene, mount=base.mounted_on, threads=1,
        verdicts_only=True), 20)
    ours_rules = np.array([t["rules"] for t in tracks])
    t_ours_free, _ = best_of(lambda: weldcpp._core.evaluate_path(robot, path.contact_tips, path.times, base.pose), 20)
    P = len(tracks)

    # Inputs of the glue, prepared outside its timed region: ur_like's IK solutions of the
    # path (what the glue tracks) and 1,000 reachable UR5e poses for the IK stand-in (UR5e
    # FK of ur_like's tracked joints: a smooth path of the same kind, 8 solutions each).
    local = np.linalg.inv(base.pose) @ path.contact_tips
    sols, valid = robot.ik_batch(local)
    q_ref = tracks[0]["q"]
    q_ref = q_ref[np.isfinite(q_ref).all(axis=1)]
    q_ref = q_ref[np.arange(n) % len(q_ref)]
    ur5e_poses = [np.ascontiguousarray(ur_analytic_ik.ur5e.forward_kinematics(*q)) for q in q_ref]
    n_ur5e_sols = sum(len(ur_analytic_ik.ur5e.inverse_kinematics(X)) for X in ur5e_poses)

    glue = Glue(case, base)
    # The glue's time: the best of 10 runs for each stage, summed (each stage's least disturbed
    # run on a shared machine; a lower bound on the glue's best run, so the ratio is not flattered).
    stages = {}
    for _ in range(10):
        gc.collect()
        gc.disable()
        try:
            glue_rules, glue_q, run_stages = glue.run(ur5e_poses, sols, valid, local, path.times)
        finally:
            gc.enable()
        for k, v in run_stages.items():
            stages[k] = min(stages.get(k, np.inf), v)
    t_glue = sum(stages.values())
    assert glue_rules.shape == ours_rules.shape, (glue_rules.shape, ours_rules.shape)
    # The same postures in weldcpp's order (matched on their tracked joints), to compare per pair.
    order = [int(np.argmin([np.nanmax(np.abs(g - t["q"])) for g in glue_q])) for t in tracks]
    assert sorted(order) == list(range(P)), order
    glue_rules = glue_rules[order]

    per_pair = lambda t: t / (n * P) * 1e6
    print(f"Case 1, seam \"1\", base A: {n} samples, {P} postures, ur_like (contact tip), scene "
          f"{', '.join(case.scene_objects)} (mount {base.mounted_on}); all rules at every sample")
    print(f"Glue: {glue.n_self} self and {glue.n_scene} scene collision pairs, security margin {MARGIN} m, "
          f"stop at the first collision (as weldcpp)")
    print(f"IK stand-in: ur_analytic_ik.ur5e.inverse_kinematics on {len(ur5e_poses)} UR5e poses "
          f"({n_ur5e_sols / len(ur5e_poses):.2f} solutions per pose); the glue tracks ur_like's solutions "
          "from weldcpp's ik_batch, computed outside its timing\n")
    t_glue_coll = stages["collision (Pinocchio + coal)"]
    rows = [
        ("complete check, per (sample, posture)", per_pair(t_ours), per_pair(t_glue)),
        ("complete check on one thread, per (sample, posture)", per_pair(t_ours_1), per_pair(t_glue)),
        ("verdicts only (placement sweeps) on one thread, per (sample, posture)", per_pair(t_lean_1),
         per_pair(t_glue)),
        (f"complete check, per sample ({P} postures)", t_ours / n * 1e6, t_glue / n * 1e6),
        ("without collision (weldcpp: scene=None, both cores), per (sample, posture)", per_pair(t_ours_free),
         per_pair(t_glue - t_glue_coll)),
        ("collision alone (weldcpp: the difference), per (sample, posture)", per_pair(t_ours - t_ours_free),
         per_pair(t_glue_coll)),
    ]
    print(table(rows, "weldcpp", "Python glue"))
    ratio, us = t_glue / t_ours, t_ours / n * 1e6
    met = lambda ok: "met" if ok else "NOT met"
    print(f"\nGoal (issue 6): >= 5x faster than the glue: {ratio:.1f}x on both cores "
          f"({t_glue / t_ours_1:.1f}x on one), {met(ratio >= 5)}; "
          f"< 40 µs per sample for all postures: {us:.1f} µs, {met(us < 40)}")
    # The rules' verdicts are the check issue 11 names (reach, tracking, collision, singularity,
    # speed, static torque); the full report adds FCL's exact distance of every pair within
    # the margin and the dynamic torques (a second KDL RNE per sample and posture).
    lean_us, full_us, lean_x = per_pair(t_lean_1), per_pair(t_ours_1), t_glue / t_lean_1
    print(f"Goal (issue 11): <= 1.5 µs per (sample, posture) on one thread: the rules' verdicts {lean_us:.2f} µs, "
          f"{met(lean_us <= 1.5)}; the full report {full_us:.2f} µs, {met(full_us <= 1.5)}; "
          f">= 25x the glue: {lean_x:.1f}x (verdicts), {met(lean_x >= 25)}")
    assert all((a["rules"] == 0).tolist() == (b["rules"] == 0).tolist() for a, b in zip(lean, tracks))
    print("\nGlue, by stage (best of 10 each) | µs per (sample, posture)\n|---|---|")
    for what, t in stages.items():
        print(f"| {what} | {per_pair(t):.3f} |")
    a, b = counts(ours_rules), counts(glue_rules)
    print(f"\nSanity: flagged (sample, posture) pairs out of {n * P}, per rule\n| rule | weldcpp | glue |\n|---|---|---|")
    for name in RULES:
        print(f"| {name} | {a[name]} | {b[name]} |")
    both = ((ours_rules & RULES["collision"]) != 0) & ((glue_rules & RULES["collision"]) != 0)
    one = ((ours_rules ^ glue_rules) & RULES["collision"]) != 0
    print(f"| collision, the same (sample, posture) flagged by both | {int(both.sum())} | {int(both.sum())} |")
    print(f"| collision, flagged by only one of them | {int(one.sum())} | {int(one.sum())} |")
    print(f"| feasible | {int((ours_rules == 0).sum())} | {int((glue_rules == 0).sum())} |")
    if a["collision"] and abs(a["collision"] - b["collision"]) > 0.03 * a["collision"]:
        print("WARNING: the collision counts differ by more than 3 %")


if __name__ == "__main__":
    main()
