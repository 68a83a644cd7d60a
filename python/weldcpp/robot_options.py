"""The robot options every command that evaluates a robot shares: ``--tool``, ``--l-arm``
and ``--package-path``, and a case file's ``robot:`` and ``tool:`` entries. They are applied
before the command runs, by rewriting its ``--robot``, ``--compare`` and ``--robots`` into
the URDF copies weldcpp.tools writes (the commands then load them by path like any URDF).

A case file's entries are the defaults of ``--robot`` / ``--robots`` and ``--tool`` for a
command given that one case (relative paths from the case file's folder)."""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from . import robots, tools


def add_arguments(p: argparse.ArgumentParser, default_robots=None) -> None:
    """The options, on a command's parser; ``default_robots``: what its --robot/--robots
    means when neither the command line nor the case names a robot (None: required)."""
    p.add_argument("--tool", metavar="TCP",
                   help="the torch: its contact tip as a pose x,y,z,roll,pitch,yaw in the flange frame (m, deg; write "
                        "--tool=-0.1,... for a leading minus), a link name of the URDF, or a tool file (YAML, "
                        "docs/robots.md); default the URDF's own, or the case file's tool:")
    p.add_argument("--l-arm", type=float, metavar="M",
                   help="the arm length L_arm that normalises criteria 1 and 2 (default the URDF's <weldcpp l_arm>, "
                        "else upper arm plus forearm)")
    p.add_argument("--package-path", action="append", metavar="DIR",
                   help="where package:// URIs of a URDF or xacro file are looked for, before ROS_PACKAGE_PATH "
                        "(repeatable)")
    p.set_defaults(_default_robots=default_robots)


def _flat(values) -> list[str]:
    return [x.strip() for v in values for x in str(v).split(",") if x.strip()]


def _case_entries(args: argparse.Namespace):
    """(robot, tool, folder) of the one case of the command line, or Nones."""
    from . import study

    cases = [args.case] if getattr(args, "case", None) else _flat(getattr(args, "cases", None) or [])
    if len(cases) != 1:
        return None, None, None
    try:
        case = study.load_case_cached(str(study.resolve_case(cases[0])))
    except ValueError:  # a bad case: the command names it, in its own words
        return None, None, None
    folder = case.file.parent
    robot = case.spec.robot
    if robot is not None and robot not in robots.names() and not Path(robot).expanduser().is_absolute():
        robot = str(folder / robot)
    return robot, case.spec.tool, folder


def apply(args: argparse.Namespace) -> None:
    """Rewrite ``args``' robots with the tool and L_arm (module docstring); a note on stderr
    for what a tool's fitting assumed; ValueError (one line) for a bad option."""
    if not hasattr(args, "tool"):
        return
    # A command that draws no robot in this mode (view --seams) refuses these options itself.
    without_robot = getattr(args, "without_robot", None)
    if without_robot is not None and without_robot(args):
        return
    case_robot, case_tool, folder = _case_entries(args)
    tool, base_dir = (args.tool, None) if args.tool is not None else (case_tool, folder)
    pkg = args.package_path

    def ref(robot: str) -> str:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", tools.ToolWarning)
            out = tools.with_tool(robot, tool, args.l_arm, pkg, base_dir).ref
        for w in caught:
            print(f"weldcpp {args.command}: note: {w.message}", file=sys.stderr)
        return out

    # Without a tool, an L_arm or a package path the robots are left as given (the command
    # names a bad one itself); a case's robot still fills a missing --robot / --robots.
    changes = tool is not None or args.l_arm is not None or bool(pkg)
    if hasattr(args, "robot"):
        if args.robot is None:
            args.robot = case_robot or args._default_robots
        if args.robot is None:
            raise ValueError("--robot: required (a bundled name or a URDF file), unless the case file names a robot:")
        if changes:
            args.robot = ref(args.robot)
            if getattr(args, "compare", None):
                args.compare = ref(args.compare)
    if hasattr(args, "robots"):
        if args.robots is not None:
            items = _flat(args.robots)
        else:
            items = [case_robot] if case_robot else list(args._default_robots) if changes else []
        if items and (changes or args.robots is None):  # an empty --robots stays, for the command's error
            args.robots = [ref(r.ref) if changes else r.ref for r in robots.select(items, pkg)]


__all__ = ["add_arguments", "apply"]
