"""Offline search for tests/test_cuspidal_crx.py's path: a straight tool line (constant
orientation) on the CRX-10iA/L chain (tests/dh_chains.py) along which a tracked posture
loses its IK solution while its previous sample is clear of the 6-degree singularity
margin, so that weldcpp flags a cuspidal change.

How: find fold singularities (sigma_min of the flange Jacobian, linear rows / L_arm, driven
to 0 by BFGS from random q), take the line through the fold's tool pose along the linear
part of the Jacobian's left null vector (the fold's normal in task space), and place the
samples so that sample k-1 is `e` before the fold and sample k is `h - e` past it. Every
candidate is run through weldcpp's engine; the ones where the posture through the fold is
feasible up to k-1 and flagged cuspidal first at k are printed, best margins first
(distance to the margin at k-1, distance of the nearest IK solution at k to q[k-1]).

The margin is wide on this arm: the 6-degree margin (sigma < sqrt(1 - cos 6 deg) = 0.0740)
holds on ~47% of random configurations, and near a fold sigma grows as the square root of
the distance to it, so that the margin ends ~15-20 mm before a fold along its normal. A sample step of a few mm always has
a sample inside the margin before the fold (at 4 mm, random lines reach at most 2.3
degrees there): the flag needs a step of ~20 mm or more.

The test's path: `--folds 400 --seed 2 --k 8 --n 16` (~4 minutes on two cores), the
candidate at h = 30 mm with the P4 posture (fold 238.6 mm from its q0, direction
[-0.388676, 0.446269, -0.806086]); its Q0 is that posture tracked 2.5 mm further along the
line (rounded to 1e-6 rad), so that sample 7 is 26 mm before the fold and sample 8 is 4 mm
past it.

Run: .venv/bin/python benchmarks/find_cuspidal_path.py [--folds 300] [--seed 0] [--k 8] [--n 16]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import weldcpp
from scipy.optimize import minimize
from weldcpp import _core

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from dh_chains import chain
from ik_oracle import angle_diff, jacobian

REACH = _core.RULES["reach"]
CRX = chain("crx10ial")
FLANGE = chain("crx10ial", tool=np.eye(4))
ROBOT = weldcpp.Robot.from_urdf_string(CRX.urdf(), tool="weld_tip")


def normalized_jacobian(q):
    J = jacobian(FLANGE, q)[0]
    J[:3] /= ROBOT.l_arm
    return J


def folds(rng, n):
    """(q_s, unit direction d of the fold's normal, linear part) for n random starts."""
    for _ in range(n):
        res = minimize(lambda q: np.linalg.svd(normalized_jacobian(q), compute_uv=False)[-1] ** 2,
                       rng.uniform(-np.pi, np.pi, 6), method="BFGS", options={"gtol": 1e-14})
        U, S, _ = np.linalg.svd(normalized_jacobian(res.x))
        lin = np.linalg.norm(U[:3, -1])
        if S[-1] < 1e-5 and S[-2] > 0.02 and lin > 0.3:
            yield res.x, U[:3, -1] / lin


def line(X0, d, h, n):
    poses = np.repeat(X0[None], n, axis=0)
    poses[:, :3, 3] += np.outer(np.arange(n) * h, d)
    return poses


def candidate(qs, d, h, e, k, n, speed=0.01):
    """The path with sample k-1 at e before the fold's pose and k at h - e past it, and the
    verdict of the track through the fold there (None unless it is the wanted one)."""
    Xs = CRX.fk(qs)
    X0 = Xs.copy()
    X0[:3, 3] -= (e + (k - 1) * h) * d
    poses = line(X0, d, h, n)
    tracks = _core.evaluate_path(ROBOT, poses, np.arange(n) * h / speed, np.eye(4))
    near = [t for t in tracks if np.isfinite(t["q"][k - 1]).all() and angle_diff(t["q"][k - 1], qs).max() < 0.5]
    if not near:
        return None
    t = min(near, key=lambda t: angle_diff(t["q"][k - 1], qs).max())
    if t["rules"][:k].any() or not t["cuspidal"][k] or t["cuspidal"][:k].any():
        return None
    sol = ROBOT.ik(poses[k])
    nearest = np.degrees(angle_diff(sol.q, t["q"][k - 1]).max(axis=1).min()) if len(sol) else np.inf
    sing = ROBOT.singularity(t["q"][k - 1])["jacobian"]
    return {"q0": t["q"][0], "X0": X0, "d": d, "h": h, "k": k, "n": n, "sing": sing, "nearest": nearest,
            "label": t["label"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--folds", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--k", type=int, default=8)
    ap.add_argument("--n", type=int, default=16)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    found = []
    for qs, d in folds(rng, args.folds):
        for sgn in (1.0, -1.0):
            for h in (0.020, 0.025, 0.030, 0.040):
                for e in np.arange(0.5, 1.0, 0.05) * h:
                    c = candidate(qs, sgn * d, h, e, args.k, args.n)
                    if c and c["sing"] > 6.0 and c["nearest"] > 10.0:
                        found.append(c)
    found.sort(key=lambda c: -min((c["sing"] - 6.0) / 6.0, (c["nearest"] - 10.0) / 10.0) + c["h"])
    for c in found[:10]:
        print(f"h {c['h'] * 1000:.0f} mm, k {c['k']}, sing(k-1) {c['sing']:.2f} deg, nearest at k "
              f"{c['nearest']:.1f} deg, {c['label']}\n  q0 {np.round(c['q0'], 6).tolist()}\n  d {np.round(c['d'], 6).tolist()}")
    print(len(found), "candidates")


if __name__ == "__main__":
    main()
