"""The `ik-geo` package (PyPI, Rust; Elias & Wen's IK-Geo) as a second oracle and benchmark
peer for the general IK (issue 25), on the standard-DH chains of tests/dh_chains.py.

IK-Geo takes a product of exponentials: joint axes h_i (6, 3) and offsets p (7, 3) in the
base frame at q = 0, with R_0T(q) = R(h1, q1) ... R(h6, q6) and
p_0T = p_01 + R_01 p_12 + ... + R_06 p_6T. From DH rows (dh_chains): axis i is z of DH
frame i-1 at q = 0 (the offsets applied); the point of joint i is where the common normal
to axis i+1 leaves it, o_{i-1} + d_i z_{i-1} (joint 6: o_5), so that intersecting axes give
the exact zero offsets IK-Geo's decompositions test for. Parallel axes must have equal h,
not opposite (the CRX's alpha_2 = 180 deg): such an axis is turned over and its angle's
sign with it. The tool's rotation at q = 0 is taken out of the target.

Which decomposition fits which arm (its README's table; a wrong one gives wrong answers):
- `spherical_two_parallel`, `spherical_two_intersecting`: spherical wrist (PUMA-like);
- `three_parallel_two_intersecting`: axes 2, 3, 4 parallel, 5 and 6 meet (UR-like);
- `two_intersecting`: axes 5 and 6 meet, 1D search over q4 (wrist_offset, CRX);
- `two_parallel`: axes 2 and 3 parallel, 1D search over q1 (wrist_offset, CRX, GoFa);
- `gen_six_dof`: any 6R, 2D search over q1, q2 (the random arm).
Its answers are seeds for our own Newton polish (tests/ik_oracle.polish): a search root is
only as exact as the search, and least-squares ones are flagged by it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import ik_geo
import numpy as np
from dh_chains import DhChain
from ik_oracle import angle_diff, fk_error, merge, polish, wrap

SOLVERS = {
    "puma_like": ["spherical_two_parallel", "spherical_two_intersecting"],
    "ur_like": ["three_parallel_two_intersecting"],
    "wrist_offset": ["two_intersecting", "two_parallel"],
    "crx10ial": ["two_intersecting", "two_parallel"],
    "gofa": ["two_parallel"],
    "random6r": ["gen_six_dof"],
    # the reversed polynomial's and the 2D search's arms: the brute force is their oracle
    "random6r_a1": [],
    "random6r_a1_alpha5": [],
}
# A polished answer that moved further than this from ik-geo's is a different solution
# found by our Newton, not ik-geo's: it is not counted as ik-geo's.
POLISH_MOVE = 1e-3


def _snap(a: np.ndarray) -> np.ndarray:
    """Round-off to exact zeros and units, which IK-Geo's decompositions compare exactly."""
    a = np.where(np.abs(a) < 1e-12, 0.0, a)
    return np.where(np.abs(np.abs(a) - 1) < 1e-12, np.sign(a), a)


@dataclass(frozen=True)
class Poe:
    h: np.ndarray  # (6, 3)
    p: np.ndarray  # (7, 3)
    sign: np.ndarray  # (6,): q_ikgeo = sign * q_dh
    R0: np.ndarray  # tool rotation at q = 0


def poe_from_dh(chain: DhChain) -> Poe:
    F = chain.frames(np.zeros(6))[0]  # DH frames 0..6 at q = 0
    rows = chain.rows
    h = np.array([F[i, :3, 2] for i in range(6)])
    points = [F[i, :3, 3] + rows[i, 0] * F[i, :3, 2] for i in range(5)] + [F[5, :3, 3]]
    T0 = F[6] @ chain.tool
    p = np.array([points[0]] + [points[i] - points[i - 1] for i in range(1, 6)] + [T0[:3, 3] - points[5]])
    sign = np.ones(6)
    for i in range(1, 6):  # parallel but opposite: turn axis i over
        if h[i] @ h[i - 1] < -1 + 1e-12:
            h[i], sign[i] = -h[i], -1.0
    return Poe(_snap(h), _snap(p), sign, T0[:3, :3])


@dataclass
class IkGeoAnswer:
    """ik-geo on one pose: its raw answers, which were exact or least squares, and those
    that our polish confirms (within CONVERGED of the pose, and within POLISH_MOVE of
    ik-geo's answer), merged."""

    raw: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    least_squares: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    raw_error: np.ndarray = field(default_factory=lambda: np.zeros(0))  # max(m, rad) before polish
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))  # confirmed, merged
    panic: str = ""
    seconds: float = 0.0

    def __len__(self) -> int:
        return len(self.q)


class IkGeo:
    def __init__(self, chain: DhChain, solver: str):
        self.chain, self.solver = chain, solver
        self.poe = poe_from_dh(chain)
        self.robot = getattr(ik_geo.Robot, solver)(self.poe.h.tolist(), self.poe.p.tolist())

    def fk(self, q) -> np.ndarray:
        """ik-geo's own FK of DH angles q, as a (4, 4) tool pose (checks the POE)."""
        R, t = self.robot.forward_kinematics(list(self.poe.sign * np.asarray(q, float)))
        T = np.eye(4)
        T[:3, :3] = np.asarray(R).T @ self.poe.R0  # it returns R as a list of columns (see raw)
        T[:3, 3] = t
        return T

    def raw(self, X: np.ndarray):
        """ik-geo's answers for pose X: (q (k, 6) in DH angles, least-squares flags)."""
        R = X[:3, :3] @ self.poe.R0.T
        # ik-geo 1.0.3 reads R as a list of columns, not rows (its .pyi does not say; found
        # with its closed forms on the PUMA-like, exact with R^T, wrong by ~0.7 with R).
        sols = self.robot.get_ik(R.T.tolist(), X[:3, 3].tolist())
        if not sols:
            return np.zeros((0, 6)), np.zeros(0, bool)
        q = np.array([s[0] for s in sols], float) * self.poe.sign
        return wrap(q), np.array([bool(s[1]) for s in sols])

    def solve(self, X: np.ndarray) -> IkGeoAnswer:
        out = IkGeoAnswer()
        t0 = time.perf_counter()
        try:
            q, ls = self.raw(X)
        except BaseException as e:  # a Rust panic is a pyo3 PanicException (a BaseException)
            if isinstance(e, (KeyboardInterrupt, SystemExit)):
                raise
            out.panic = f"{type(e).__name__}: {e}"
            out.seconds = time.perf_counter() - t0
            return out
        out.seconds = time.perf_counter() - t0
        finite = np.isfinite(q).all(axis=1)
        q, ls = q[finite], ls[finite]
        out.raw, out.least_squares = q, ls
        if len(q) == 0:
            return out
        dp, dr = fk_error(self.chain, q, X[None])
        out.raw_error = np.maximum(dp, dr)
        polished, ok, moved = polish(self.chain, X, q)
        out.q = merge(polished[ok & (moved < POLISH_MOVE)])[0]
        return out


def covers(found: np.ndarray, reference: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    """For each row of `reference`, whether some row of `found` is within tol (wrapped)."""
    if len(reference) == 0:
        return np.zeros(0, bool)
    if len(found) == 0:
        return np.zeros(len(reference), bool)
    return angle_diff(found[:, None], reference[None]).max(axis=2).min(axis=0) < tol

