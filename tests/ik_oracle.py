"""Brute-force IK oracle for the general solver (issue 25): multi-start Levenberg-Marquardt
on the pose error of a standard-DH chain, vectorised in numpy over poses x seeds. Its own
FK and geometric Jacobian (tests/dh_chains.py): nothing here calls weldcpp.

spec/robots.md "Every 6R arm": >= 2,000 random seeds per pose; a seed counts when it
reaches the pose within 1e-10 m and 1e-10 rad; converged seeds are merged at 1e-6 rad
(every joint, wrapped to (-pi, pi]).

The step is Sugihara's LM (IEEE T-RO 27(5), 2011: damping |e|^2 + a small bias, no line
search), which converges from far away and quadratically near a regular solution. Seeds
stuck at a local minimum of the error are dropped early so that a pose costs ~30 ms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from dh_chains import DhChain

SEEDS = 2000
CONVERGED = 1e-10  # m and rad
MERGE = 1e-6  # rad


def wrap(q):
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(q, float), 2 * np.pi)


def angle_diff(a, b):
    """|a - b| per joint, wrapped to [0, pi]."""
    return np.abs(wrap(np.asarray(a) - np.asarray(b)))


def _frames(rows: np.ndarray, Q: np.ndarray):
    """DH frames 0..6 as lists of axes x, y, z and origins o, each (3, N): the products of
    dh_chains.dh_matrices done column by column (Rz(theta) mixes x and y, Rx(alpha) mixes y
    and z, o += d z + a x) on contiguous rows, several times faster than 4x4 products."""
    n = len(Q)
    e = np.eye(3)[:, :, None] * np.ones(n)
    x, y, z, o = [e[0]], [e[1]], [e[2]], [np.zeros((3, n))]
    t = (Q + rows[:, 3]).T
    ct, st = np.cos(t), np.sin(t)
    for i, (d, a, alpha, _) in enumerate(rows):
        c, s = ct[i], st[i]
        xi = c * x[i] + s * y[i]
        yi = c * y[i] - s * x[i]
        ca, sa = np.cos(alpha), np.sin(alpha)
        x.append(xi)
        y.append(ca * yi + sa * z[i])
        z.append(ca * z[i] - sa * yi)
        o.append(o[i] + d * z[i] + a * xi)
    return x, y, z, o


def pose_and_jacobian(chain: DhChain, Q: np.ndarray):
    """Tool poses (N, 4, 4) and geometric Jacobians (N, 6, 6) at the tool origin in the base
    frame (rows 0-2 linear, 3-5 angular velocity), as weldcpp's Robot.jacobian."""
    x, y, z, o = _frames(chain.rows, Q)
    n = len(Q)
    R6 = np.stack([x[6], y[6], z[6]], axis=1)  # (3 rows, 3 columns, N)
    tool = chain.tool
    R = np.einsum("ijn,jk->nik", R6, tool[:3, :3])
    p = o[6] + np.einsum("ijn,j->in", R6, tool[:3, 3])  # (3, N)
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = R
    T[:, :3, 3] = p.T
    T[:, 3, 3] = 1.0
    J = np.empty((6, 6, n))  # (row, joint, N)
    for j in range(6):  # joint j + 1 turns about z of DH frame j
        zj, r = z[j], p - o[j]
        J[0, j] = zj[1] * r[2] - zj[2] * r[1]
        J[1, j] = zj[2] * r[0] - zj[0] * r[2]
        J[2, j] = zj[0] * r[1] - zj[1] * r[0]
        J[3:, j] = zj
    return T, np.ascontiguousarray(J.transpose(2, 0, 1))


def jacobian(chain: DhChain, Q) -> np.ndarray:
    return pose_and_jacobian(chain, np.atleast_2d(np.asarray(Q, float)))[1]


def sigma_min(chain: DhChain, Q) -> np.ndarray:
    """Smallest singular value of the geometric Jacobian, (N,)."""
    return np.linalg.svd(jacobian(chain, Q), compute_uv=False)[:, -1]


def pose_error(T: np.ndarray, X: np.ndarray):
    """(e (N, 6), position error (N,), rotation angle (N,)): e is X - T as (position,
    rotation vector of R_X R_T^T), both in the base frame."""
    R = X[..., :3, :3] @ np.swapaxes(T[..., :3, :3], -1, -2)
    v = 0.5 * np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    s = np.linalg.norm(v, axis=-1)
    c = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1, 1)
    angle = np.arctan2(s, c)
    scale = np.where(s > 1e-12, angle / np.maximum(s, 1e-300), 1.0)  # rotation vector = angle * axis
    ep = X[..., :3, 3] - T[..., :3, 3]
    return np.concatenate([ep, v * scale[..., None]], -1), np.linalg.norm(ep, axis=-1), angle


def fk_error(chain: DhChain, Q, X):
    """Position error (m) and rotation angle (rad) of FK(Q) against X (broadcast)."""
    _, dp, dr = pose_error(chain.fk(np.atleast_2d(Q)), X)
    return dp, dr


def _lm_step(J, e, bias):
    """dq = (J^T J + (|e|^2 + bias) I)^-1 J^T e."""
    lam = (e * e).sum(axis=1) + bias
    Jt = np.swapaxes(J, 1, 2)
    A = Jt @ J
    A[:, range(6), range(6)] += lam[:, None]
    return np.linalg.solve(A, Jt @ e[..., None])[..., 0]


def solve(chain: DhChain, X: np.ndarray, Q0: np.ndarray, owner: np.ndarray, iterations: int = 120,
          bias: float = 1e-9, tol: float = CONVERGED):
    """LM from each row of Q0 towards pose X[owner[row]]. Returns (Q, ok): final angles
    (wrapped) and whether each row reached its pose within `tol` m and rad."""
    Q = np.array(Q0, float)
    ok = np.zeros(len(Q), bool)
    active = np.arange(len(Q))
    best = np.full(len(Q), np.inf)
    checkpoint = np.full(len(Q), np.inf)
    for it in range(iterations):
        if len(active) == 0:
            break
        T, J = pose_and_jacobian(chain, Q[active])
        e, dp, dr = pose_error(T, X[owner[active]])
        done = (dp < tol * 0.1) & (dr < tol * 0.1)
        ok[active[done]] = True
        err = np.maximum(dp, dr)
        best[active] = np.minimum(best[active], err)
        keep = ~done
        if it % 10 == 9:  # drop seeds that stopped improving far from any solution
            stuck = (best[active] > 0.5 * checkpoint[active]) & (best[active] > 1e-6)
            checkpoint[active] = best[active]
            keep &= ~stuck
        Q[active[keep]] += _lm_step(J[keep], e[keep], bias)
        active = active[keep]
    # Rows still active at the end may have got there on their last step.
    if len(active):
        dp, dr = fk_error(chain, Q[active], X[owner[active]])
        ok[active] = (dp < tol) & (dr < tol)
    return wrap(Q), ok


def merge(Q: np.ndarray, tol: float = MERGE):
    """Distinct rows of Q (wrapped angles, within `tol` rad on every joint are one), and how
    many rows each stands for; sorted lexicographically (a canonical order)."""
    reps, counts = [], []
    rest = np.asarray(Q)
    while len(rest):
        near = angle_diff(rest, rest[0]).max(axis=1) < tol
        reps.append(rest[0])
        counts.append(int(near.sum()))
        rest = rest[~near]
    if not reps:
        return np.zeros((0, 6)), np.zeros(0, int)
    reps, counts = np.array(reps), np.array(counts)
    order = np.lexsort(reps.T[::-1])
    return reps[order], counts[order]


@dataclass
class BruteForce:
    """One pose's brute-force result: the distinct solutions and each one's seed count."""

    q: np.ndarray
    hits: np.ndarray
    converged: int  # seeds that reached the pose

    def __len__(self) -> int:
        return len(self.q)


def brute_force(chain: DhChain, X: np.ndarray, seeds: int = SEEDS, rng=None, chunk: int = 12_000) -> list[BruteForce]:
    """Every solution that `seeds` uniform random starts in [-pi, pi]^6 converge to, for each
    pose of X (N, 4, 4)."""
    rng = np.random.default_rng(0) if rng is None else rng
    X = np.asarray(X, float).reshape(-1, 4, 4)
    out = []
    per = max(1, chunk // seeds)
    for start in range(0, len(X), per):
        Xs = X[start:start + per]
        owner = np.repeat(np.arange(len(Xs)), seeds)
        Q, ok = solve(chain, Xs, rng.uniform(-np.pi, np.pi, (len(owner), 6)), owner)
        for i in range(len(Xs)):
            sel = ok & (owner == i)
            q, hits = merge(Q[sel])
            out.append(BruteForce(q, hits, int(sel.sum())))
    return out


def polish(chain: DhChain, X: np.ndarray, Q: np.ndarray, steps: int = 8):
    """A few LM steps from each row of Q (N, 6) to the one pose X: for another solver's
    approximate answers. Returns (Q wrapped, ok at CONVERGED, distance moved in rad)."""
    Q = np.atleast_2d(np.asarray(Q, float))
    if len(Q) == 0:
        return Q.reshape(0, 6), np.zeros(0, bool), np.zeros(0)
    out, ok = solve(chain, X[None], Q, np.zeros(len(Q), int), iterations=steps, bias=1e-12)
    return out, ok, angle_diff(out, Q).max(axis=1)
