"""General IK (issue 25), all solutions of a pose: weldcpp against ik-geo and a multi-start
KDL LMA (Robot.ik_numeric), each from the same Python loop over the same poses, on the
four arms of tests/test_ik_general.py (wrist_offset, CRX-10iA/L, GoFa-like, random 6R) and,
for reference, the paper's two closed-form arms.

Speed: µs per pose, best of --repeat. ik-geo where it answers (its closed forms on the
paper's arms; its search solvers on the others): its time per call of get_ik alone, and
its misses against the reference set. The LMA from 8, 16, ..., 2048 random seeds per pose
(nested: the first S of one fixed set; it stops two rungs after it matches): the fraction of the reference solutions it finds
and its time at each S, the seeds it needs to match weldcpp's completeness (every
reference solution at every pose) and the time ratio to weldcpp there. The reference set
is weldcpp's solutions, with the brute force (tests/ik_oracle.py) standing in while the
general solver is not there; its union with the brute force's is used once it is.

--full: the completeness check of tests/test_ik_general.py on --full-poses (1,000) poses
per arm, and its table: per arm, poses, the histogram of solutions per pose, the misses of
each oracle (brute force, ik-geo, the generating q), near-singular poses and their misses;
then the general solver against the closed forms on the paper's arms.

The load average (uptime) is printed beside every figure: the machine may be shared.
Run: .venv/bin/python benchmarks/bench_ik_general.py [--poses 50] [--full [--full-arms ARM ..]] > benchmarks/bench_ik_general.txt
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
import weldcpp
from common import once_us

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import test_ik_general as tig
from dh_chains import CLOSED_FORM, GENERAL, chain
from ik_geo_peer import SOLVERS, IkGeo, covers
from ik_oracle import brute_force, merge

LADDER = [8, 16, 32, 64, 128, 256, 512, 1024, 2048]


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def weldcpp_general(robot: weldcpp.Robot) -> str | None:
    """None when the robot's IK answers; else why not (the general solver not there yet)."""
    try:
        robot.ik(np.eye(4))
    except (ValueError, AttributeError) as e:
        return str(e).splitlines()[0][:90]
    return None


def robot_for(name: str) -> weldcpp.Robot:
    return weldcpp.robots.load(name) if name in CLOSED_FORM else tig.general_robot(name)


def speed(name: str, n: int, repeat: int, rng: np.random.Generator) -> list[str]:
    c, robot = chain(name), robot_for(name)
    _, X = tig.poses(name, n, seed=tig.SEED + 1)
    lines = []
    missing = weldcpp_general(robot)
    ours_us = None
    if missing is None:
        ours = [robot.ik(x).q for x in X]
        before = load()
        ours_us = once_us(lambda: [robot.ik(x) for x in X], len(X), repeat)
        counts = [len(q) for q in ours]
        lines.append(f"| {name} | weldcpp ik ({getattr(robot, 'ik_method', robot.ik_family)}) | {ours_us:.2f} | "
                     f"{np.mean(counts):.2f} | 1 (reference) | | {before} |")
    else:
        ours = None
        lines.append(f"| {name} | weldcpp ik | n/a: {missing} | | | | {load()} |")
    brute = brute_force(c, X, rng=np.random.default_rng(7)) if name not in CLOSED_FORM or ours is None else None
    if ours is None:
        ref = [b.q for b in brute]
        ref_name = "brute force"
    elif brute is not None:
        ref = [merge(np.vstack([a, b.q]))[0] for a, b in zip(ours, brute)]
        ref_name = "weldcpp + brute force"
    else:
        ref, ref_name = ours, "weldcpp"
    total = sum(len(r) for r in ref)
    for solver in SOLVERS[name]:
        peer = IkGeo(c, solver)
        answers = [peer.solve(x) for x in X]
        found = sum(int(covers(a.q, r).sum()) for a, r in zip(answers, ref))
        empty = sum(1 for a in answers if len(a.raw) == 0 and not a.panic)
        panics = sum(1 for a in answers if a.panic)
        ls = sum(int(a.least_squares.sum()) for a in answers)
        exact = sum(len(a.raw) - int(a.least_squares.sum()) for a in answers)
        answered = [x for x, a in zip(X, answers) if not a.panic]
        before = load()

        def loop(poses=answered, peer=peer):
            for x in poses:
                peer.raw(x)

        us = once_us(loop, max(1, len(answered)), repeat) if answered else float("nan")
        ratio = f"{us / ours_us:.3g}" if ours_us else ""
        lines.append(f"| {name} | ik-geo {solver} | {us:.2f} | {(exact + ls) / n:.2f} raw ({ls} least squares) | "
                     f"{found / max(total, 1):.3f} ({empty} poses empty, {panics} panics) | {ratio} | {before} |")
    seeds = rng.uniform(-np.pi, np.pi, (n, LADDER[-1], 6))
    matched = None
    for S in LADDER:
        got = [robot.ik_numeric(x, seeds[i, :S]) for i, x in enumerate(X)]
        found = sum(int(covers(g, r).sum()) for g, r in zip(got, ref))
        complete = sum(bool(covers(g, r).all()) for g, r in zip(got, ref))
        extra = sum(int((~covers(r, g)).sum()) for g, r in zip(got, ref))  # found, not in the reference
        before = load()
        us = once_us(lambda S=S: [robot.ik_numeric(x, seeds[i, :S]) for i, x in enumerate(X)], n, 1)
        ratio = f"{us / ours_us:.3g}" if ours_us else ""
        lines.append(f"| {name} | KDL LMA x {S} seeds | {us:.0f} | {np.mean([len(g) for g in got]):.2f} | "
                     f"{found / max(total, 1):.3f} ({complete}/{n} poses complete, {extra} not in it) | {ratio} | {before} |")
        if complete == n and matched is None:
            matched = (S, us)
        if matched and S >= 4 * matched[0]:  # two more rungs show the plateau
            break
    if matched:
        ratio = f"{matched[1] / ours_us:.3g}" if ours_us else ""
        lines.append(f"| {name} | KDL LMA: seeds to match {ref_name} | {matched[0]} seeds, {matched[1]:.0f} µs | "
                     f"| 1.000 | {ratio} | |")
    else:
        lines.append(f"| {name} | KDL LMA: does not match {ref_name} by {LADDER[-1]} seeds | | | | | |")
    return lines


def histogram(counts) -> str:
    return " ".join(f"{k}:{v}" for k, v in sorted(Counter(counts).items()))


def full(n: int, arms: list[str]) -> list[str]:
    lines = [f"## Completeness, {n} poses per arm (tests/test_ik_general.py; brute force {tig.SEEDS} seeds)",
             ("| arm | poses | weldcpp solutions per pose (count:poses) | brute force (count:poses) | "
              "misses vs brute force (far / near singular) | vs ik-geo | vs generator | near-singular poses | "
              "ik-geo: poses answered, empty, panics | max FK error m, rad | load |"),
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in arms:
        t0 = time.perf_counter()
        o = tig.oracles(name, n)
        missing = weldcpp_general(tig.general_robot(name))
        geo = [a for answers in o.geo.values() for a in answers]
        total = sum(len(b) for b in o.brute)
        found = {solver: sum(int(covers(a.q, b.q).sum()) for a, b in zip(answers, o.brute))
                 for solver, answers in o.geo.items()}
        geo_stats = (f"{sum(1 for a in geo if len(a))}, {sum(1 for a in geo if len(a.raw) == 0 and not a.panic)}, "
                     f"{sum(1 for a in geo if a.panic)} (of {len(geo)} calls); finds "
                     + ", ".join(f"{found[s] / max(total, 1):.3f} ({s})" for s in found) + " of the brute force's")
        bf = histogram(len(b) for b in o.brute)
        near = int(o.near_singular.sum())
        if missing is None:
            checks = tig.report(name, n)

            def miss(oracle, checks=checks):
                far = sum(1 for c in checks if c.missed[oracle] and not c.near_singular)
                close = sum(1 for c in checks if c.missed[oracle] and c.near_singular)
                return f"{far} / {close}"

            ours = histogram(c.count for c in checks)
            err = f"{max(c.position_error for c in checks):.1e}, {max(c.rotation_error for c in checks):.1e}"
            lines.append(f"| {name} | {n} | {ours} | {bf} | {miss('brute_force')} | {miss('ik_geo')} | "
                         f"{miss('generator')} | {near} | {geo_stats} | {err} | {load()} |")
        else:
            lines.append(f"| {name} | {n} | n/a: {missing} | {bf} | | | | {near} | {geo_stats} | | {load()} |")
        print(f"# {name}: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    lines += ["", "## The general solver against the closed forms (as sets)",
              "| arm | poses | equal | differ | near a singularity (not compared) | load |", "|---|---|---|---|---|---|"]
    for name in CLOSED_FORM:
        robot = weldcpp.robots.load(name)
        if not hasattr(robot, "ik_general"):
            lines.append(f"| {name} | {n} | n/a: no Robot.ik_general yet | | | {load()} |")
            continue
        res = tig.compare_with_closed_form(name, n)
        lines.append(f"| {name} | {n} | {len(res['equal'])} | {len(res['differ'])} (poses {res['differ'][:8]}) | "
                     f"{len(res['near'])} | {load()} |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=50, help="poses per arm for the speed table")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--full", action="store_true", help="also the completeness table")
    ap.add_argument("--full-poses", type=int, default=1000)
    ap.add_argument("--arms", nargs="*", default=CLOSED_FORM + GENERAL)
    # random6r_a1: the polynomial of the reversed chain; random6r_a1_alpha5: the 2D search (tests/dh_chains.py)
    ap.add_argument("--full-arms", nargs="*", default=GENERAL + ["random6r_a1", "random6r_a1_alpha5"])
    args = ap.parse_args()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                            check=False).stdout
    print(f"# bench_ik_general.py --poses {args.poses}{' --full' if args.full else ''}   "
          f"({time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, at {commit.strip()}; {weldcpp.__file__})")
    print(f"# load before: {load()}")
    print(f"## Speed: {args.poses} poses per arm, one Python call per pose, one thread; ratio = peer time / weldcpp's")
    print("| arm | solver | µs / pose | solutions / pose | completeness (found / reference) | ratio | load |")
    print("|---|---|---|---|---|---|---|")
    rng = np.random.default_rng(2025)
    for name in args.arms:
        for line in speed(name, args.poses, args.repeat, rng):
            print(line, flush=True)
    if args.full:
        print()
        for line in full(args.full_poses, args.full_arms):
            print(line, flush=True)
    print(f"# load after: {load()}")


if __name__ == "__main__":
    main()
