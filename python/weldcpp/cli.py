"""The weldcpp command line."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from . import cases, robots


def _summary(name: str) -> str:
    robot = robots.load(name)
    lines = [f"{name}  (URDF {robots.urdf_path(name)}; IK family: {robot.ik_family})"]
    lines.append("  standard DH, read from the URDF:")
    lines.append("   i     d [m]     a [m]  alpha [rad]  offset [rad]")
    for i, (d, a, alpha, offset) in enumerate(robot.dh(), start=1):
        lines.append(f"  {i:>2} {d + 0:9.4f} {a + 0:9.4f} {alpha + 0:12.4f} {offset + 0:13.4f}")
    lines.append(f"  L_arm = {robot.l_arm:.3f} m")
    lines.append("  joint   speed limit         torque limit")
    for j, (v, t) in enumerate(zip(robot.speed_limits, robot.torque_limits), start=1):
        lines.append(f"  {j}       {v:.4f} rad/s ({v * 60 / (2 * np.pi):.0f} rpm)  {t:.0f} N·m")
    q = np.array([0.0, -np.pi / 4, np.pi / 2, 0.0, np.pi / 4, 0.0])
    T = robot.fk(q)
    tau = robot.gravity_torques(q)
    lines.append(f"  at q = {np.array2string(q, precision=3)} rad, floor-mounted:")
    lines.append(f"    weld tip at {np.array2string(T[:3, 3], precision=4)} m, wire along {np.array2string(T[:3, 2], precision=3)}")
    lines.append(f"    holding torques {np.array2string(tau, precision=2)} N·m")
    return "\n".join(lines)


def cmd_robots(args: argparse.Namespace) -> int:
    args.robots = args.robots or robots.names()
    unknown = [n for n in args.robots if n not in robots.names()]
    if unknown:
        print(f"weldcpp robots: unknown robot {unknown[0]!r}; choose from {', '.join(robots.names())}", file=sys.stderr)
        return 2
    print("\n\n".join(_summary(n) for n in args.robots))
    return 0


def _find_case(name: str):
    """A bundled case by id (case1 ... case5), or a case file by path."""
    for path in cases.bundled():
        if path.name.split("_")[0] == name:
            return cases.load_case(path)
    return cases.load_case(name)


def cmd_show(args: argparse.Namespace) -> int:
    from .plot import draw_case  # matplotlib only when drawing

    try:
        case = _find_case(args.case)
    except ValueError as e:
        ids = ", ".join(p.name.split("_")[0] for p in cases.bundled())
        print(f"weldcpp show: {e}\n(bundled cases: {ids})", file=sys.stderr)
        return 2
    out = args.out or f"{case.id}.png"
    print(draw_case(case, out))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="weldcpp", description="Welding-robot morphology and base placement.")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("robots", help="summary of the bundled robots")
    p.add_argument("robots", nargs="*", metavar="ROBOT", help=f"default: all ({', '.join(robots.names())})")
    p.set_defaults(func=cmd_robots)
    p = sub.add_parser("show", help="draw a case: workpiece, seams, bases (PNG)")
    p.add_argument("case", metavar="CASE", help="a bundled case id (case1 ... case5) or a case file")
    p.add_argument("--out", metavar="FILE.png", help="output file (default: CASE_ID.png)")
    p.set_defaults(func=cmd_show)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
