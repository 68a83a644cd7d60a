"""The general IK (issue 25, spec/robots.md "Every 6R arm: the general IK") against
independent oracles, on the arms no closed form solves: wrist_offset, a FANUC CRX-10iA/L
chain, a GoFa-like chain (a_5 offset) and a random 6R (tests/dh_chains.py).

Seeded random reachable poses (FK of random q), N_POSES per arm here and 1,000 from
benchmarks/bench_ik_general.py --full. Properties, as named in the issue:
(a) completeness: every solution the brute force (tests/ik_oracle.py, 2,000 seeds) finds,
    every solution ik-geo finds (tests/ik_geo_peer.py, polished) and the generating q are
    among weldcpp's, within 1e-6 rad (wrapped);
(b) every weldcpp solution reaches the pose within 1e-9 m and 1e-9 rad (the numpy FK of the
    DH chain and its tool, not weldcpp's);
(c) no two weldcpp solutions within 1e-6 rad.
Poses within ~1e-3 rad of a singularity (smallest singular value of the geometric
Jacobian below SINGULAR_SIGMA at the generating q or at a brute-force solution) are
counted and reported, not failed, for (a). Then the general solver equals the closed forms,
as sets, on 1,000 poses of each paper arm (`Robot.ik_general`).
"""

from __future__ import annotations

import functools
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
import weldcpp
from dh_chains import CLOSED_FORM, GENERAL, chain
from ik_geo_peer import SOLVERS, IkGeo, IkGeoAnswer, covers
from ik_oracle import BruteForce, angle_diff, brute_force, fk_error, sigma_min

N_POSES = 100  # per arm in CI; the benchmark's --full sets 1,000
N_PAPER_POSES = 1000
SEED = 2025
SEEDS = 2000  # brute-force starts per pose (spec: >= 2,000)
POSE_TOL = 1e-9  # m and rad
MERGE = 1e-6  # rad
# sigma_min of J (m and rad rows) below this at a pose's solutions: the pose is within
# about 1e-3 rad of a singular configuration (sigma_min falls linearly with the angular
# distance, times a lever arm of 0.1-1 m for the position rows).
SINGULAR_SIGMA = 1e-3


def general_robot(name: str) -> weldcpp.Robot:
    return weldcpp.Robot.from_urdf_string(chain(name).urdf(), tool="weld_tip")


def poses(name: str, n: int, seed: int = SEED):
    """n random reachable poses of arm `name`: (generating q (n, 6), poses (n, 4, 4))."""
    rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
    q = rng.uniform(-np.pi, np.pi, (n, 6))
    return q, chain(name).fk(q)


@dataclass
class Oracles:
    """Every oracle's answers for an arm's poses."""

    name: str
    q_gen: np.ndarray
    X: np.ndarray
    brute: list[BruteForce]
    geo: dict[str, list[IkGeoAnswer]]
    near_singular: np.ndarray  # (n,) bool

    def known(self, i: int) -> dict[str, np.ndarray]:
        """Pose i's solutions by oracle: 'generator', 'brute_force', 'ik_geo' (all solvers)."""
        geo = [a.q for answers in self.geo.values() for a in [answers[i]] if len(a)]
        return {"generator": self.q_gen[i:i + 1], "brute_force": self.brute[i].q,
                "ik_geo": np.vstack(geo) if geo else np.zeros((0, 6))}


@functools.cache
def oracles(name: str, n: int = N_POSES, seeds: int = SEEDS) -> Oracles:
    c = chain(name)
    q_gen, X = poses(name, n)
    brute = brute_force(c, X, seeds=seeds, rng=np.random.default_rng([SEED, 1, zlib.crc32(name.encode())]))
    geo = {solver: [IkGeo(c, solver).solve(x) for x in X] for solver in SOLVERS[name]}
    near = sigma_min(c, q_gen) < SINGULAR_SIGMA
    for i, b in enumerate(brute):
        if len(b):
            near[i] |= sigma_min(c, b.q).min() < SINGULAR_SIGMA
    return Oracles(name, q_gen, X, brute, geo, near)


@dataclass
class PoseCheck:
    count: int
    position_error: float  # max over the solutions, m
    rotation_error: float  # rad
    closest_pair: float  # min wrapped distance between two solutions, rad (inf for < 2)
    missed: dict[str, int] = field(default_factory=dict)  # oracle -> solutions weldcpp lacks
    near_singular: bool = False


def check_pose(name: str, q: np.ndarray, x: np.ndarray, known: dict[str, np.ndarray], near: bool) -> PoseCheck:
    """Properties (a)-(c) of one pose, given weldcpp's solutions q (k, 6)."""
    q = np.asarray(q, float).reshape(-1, 6)
    if len(q):
        dp, dr = fk_error(chain(name), q, x[None])
        pos, rot = float(dp.max()), float(dr.max())
    else:
        pos = rot = 0.0
    pair = np.inf
    if len(q) > 1:
        d = angle_diff(q[:, None], q[None]).max(axis=2) + np.eye(len(q)) * 10
        pair = float(d.min())
    missed = {oracle: int((~covers(q, ref, MERGE)).sum()) for oracle, ref in known.items()}
    return PoseCheck(len(q), pos, rot, pair, missed, bool(near))


@functools.cache
def report(name: str, n: int = N_POSES) -> list[PoseCheck]:
    """weldcpp's general IK on the arm's poses, checked against every oracle."""
    robot = general_robot(name)
    o = oracles(name, n)
    return [check_pose(name, robot.ik(x).q, x, o.known(i), o.near_singular[i]) for i, x in enumerate(o.X)]


def summary(name: str, checks: list[PoseCheck]) -> str:
    near = sum(c.near_singular for c in checks)
    parts = [f"{name}: {len(checks)} poses, {near} near a singularity"]
    for oracle in checks[0].missed:
        far = sum(1 for c in checks if c.missed[oracle] and not c.near_singular)
        close = sum(1 for c in checks if c.missed[oracle] and c.near_singular)
        parts.append(f"{oracle}: {far} poses missed away from singularities, {close} near one")
    return "; ".join(parts)


@pytest.fixture(params=GENERAL)
def arm(request):
    return request.param


# The method each arm's axis pattern gives (docs/ik.md "Which solver an arm gets").
METHODS = {"wrist_offset": "search_1d_joint4", "crx10ial": "search_1d_joint4", "gofa": "search_1d_joint6",
           "random6r": "polynomial_raghavan_roth", "random6r_a1": "polynomial_raghavan_roth",
           "random6r_a1_alpha5": "search_2d_joints56"}


def test_general_family_and_method(arm):
    robot = general_robot(arm)
    assert robot.ik_family == "general"
    assert robot.ik_method == METHODS[arm], robot.ik_method_reason


@pytest.mark.parametrize("name, why", [("random6r_a1", "reversed"), ("random6r_a1_alpha5", "degenerates")])
def test_a_degenerate_elimination_is_reversed_or_falls_back_to_the_2d_search(name, why):
    # dh_chains.py: with a_1 = 0 the elimination degenerates and the chain reversed is
    # solved; with alpha_5 = 0 as well it degenerates both ways and the 2D search answers.
    # Either is as complete against the brute force on 40 poses.
    robot = general_robot(name)
    assert robot.ik_method == METHODS[name]
    assert why in robot.ik_method_reason
    checks = report(name, 40)
    print(summary(name, checks))
    assert sum(c.count for c in checks) >= 2 * len(checks)
    for oracle in ("generator", "brute_force"):
        missed = [i for i, c in enumerate(checks) if c.missed[oracle] and not c.near_singular]
        assert not missed, f"{oracle}: poses {missed}"
    assert max(max(c.position_error, c.rotation_error) for c in checks) < POSE_TOL


def test_the_random_arm_urdf_of_the_cpp_tests_is_current():
    # cpp/tests/data/random6r.urdf (test_ik_polynomial.cpp, test_no_alloc.cpp) is this arm.
    path = Path(__file__).parents[1] / "cpp" / "tests" / "data" / "random6r.urdf"
    assert path.read_text() == chain("random6r").urdf()


@pytest.mark.parametrize("oracle", ["generator", "brute_force", "ik_geo"])
def test_every_oracle_solution_is_found(arm, oracle):
    checks = report(arm)
    print(summary(arm, checks))
    missed = [i for i, c in enumerate(checks) if c.missed[oracle] and not c.near_singular]
    assert not missed, f"{arm}: weldcpp misses solutions found by {oracle} at poses {missed[:10]}"


def test_every_solution_reaches_the_pose(arm):
    checks = report(arm)
    assert max(c.position_error for c in checks) <= POSE_TOL
    assert max(c.rotation_error for c in checks) <= POSE_TOL
    assert all(c.count >= 1 for c in checks)  # every pose is reachable (FK of some q)


def test_no_duplicates(arm):
    checks = report(arm)
    assert min(c.closest_pair for c in checks) > MERGE


def test_the_oracles_are_not_vacuous(arm):
    # The brute force finds several solutions per pose, and up to 16 are possible: the
    # comparison above means something. Runs without weldcpp's general solver.
    o = oracles(arm)
    counts = np.array([len(b) for b in o.brute])
    assert counts.min() >= 1 and counts.mean() >= 2
    assert counts.max() <= 16
    assert all(covers(b.q, o.q_gen[i:i + 1]).all() for i, b in enumerate(o.brute) if not o.near_singular[i])


def compare_with_closed_form(name: str, n: int = N_PAPER_POSES) -> dict[str, list[int]]:
    """Poses of a paper arm where Robot.ik_general equals Robot.ik as sets ('equal'), where
    it does not ('differ'), and near a singularity (a closed-form solution flagged singular
    or with sigma_min < SINGULAR_SIGMA: 'near', not compared)."""
    robot, c = weldcpp.robots.load(name), chain(name)
    _, X = poses(name, n)
    out = {"equal": [], "differ": [], "near": []}
    for i, x in enumerate(X):
        closed, general = robot.ik(x), robot.ik_general(x)
        if closed.singular.any() or (len(closed) and sigma_min(c, closed.q).min() < SINGULAR_SIGMA):
            out["near"].append(i)
        elif len(general) == len(closed) and covers(general.q, closed.q).all() and covers(closed.q, general.q).all():
            out["equal"].append(i)
        else:
            out["differ"].append(i)
    return out


@pytest.mark.parametrize("name", CLOSED_FORM)
def test_general_solver_equals_the_closed_form(name):
    res = compare_with_closed_form(name)
    print(f"{name}: {len(res['near'])} of {N_PAPER_POSES} poses near a singularity, not compared")
    assert not res["differ"], f"{name}: ik_general differs from ik at poses {res['differ'][:10]}"
    assert len(res["near"]) < N_PAPER_POSES // 10


@pytest.mark.parametrize("name", CLOSED_FORM)
def test_the_checks_pass_on_the_closed_forms(name):
    # The machinery above, run today on a solver known to be right (the closed forms of
    # the paper's arms), finds nothing wrong: a failure above is the general solver's.
    robot = weldcpp.robots.load(name)
    o = oracles(name, 20)
    checks = [check_pose(name, robot.ik(x).q, x, o.known(i), o.near_singular[i]) for i, x in enumerate(o.X)]
    print(summary(name, checks))
    assert all(not any(c.missed.values()) for c in checks)
    assert max(max(c.position_error, c.rotation_error) for c in checks) <= POSE_TOL
    assert min(c.closest_pair for c in checks) > MERGE
