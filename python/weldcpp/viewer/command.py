"""``weldcpp view``: argument checks (one line on stderr and exit 2 for a bad one), then
the live viewer or, with --export, the static page; with ``--seams WORKPIECE.step`` instead
of a case, the seam picker (issue 29: weldcpp.viewer.seam_picker)."""

from __future__ import annotations

import argparse
import sys

from .. import robot_options, robots
from ..messages import one_line, write_failure
from .run import ViewerError, build_run, load_case

# The options of a run, which mean nothing to the seam picker: given with --seams, an error
# rather than silently ignored.
# The robot options too: the picker draws the workpiece and its seams, no robot.
RUN_ONLY = ("robot", "tool", "l_arm", "package_path", "base", "seam", "posture", "study", "export")


def _mode_error(args: argparse.Namespace) -> str | None:
    if args.case is None and args.seams is None:
        return "give a CASE to view, or --seams WORKPIECE.step to pick seams from a STEP file"
    if args.case is not None and args.seams is not None:
        return f"give a CASE ({args.case}) or --seams WORKPIECE.step, not both"
    if args.seams is None:
        extra = [f"--{o}" for o in ("out", "min_length", "mount") if getattr(args, o) is not None]
        return f"{', '.join(extra).replace('_', '-')}: only with --seams WORKPIECE.step" if extra else None
    extra = [f"--{o}".replace("_", "-") for o in RUN_ONLY if getattr(args, o) is not None]
    return f"{', '.join(extra)}: not with --seams (they choose a run of a case)" if extra else None


def cmd_view_seams(args: argparse.Namespace) -> int:
    """``weldcpp view --seams WORKPIECE.step``: the candidates drawn, picked into a case file."""
    from .seam_picks import CASE_SUFFIXES, SeamPicks

    min_length = 0.02 if args.min_length is None else args.min_length
    try:
        if not (0 <= args.port <= 65535):
            raise ViewerError(f"--port {args.port}: expected a port number 0-65535")
        if not min_length >= 0:
            raise ViewerError(f"--min-length: expected a length >= 0 m, got {min_length}")
        if args.out is not None and not args.out.lower().endswith(CASE_SUFFIXES):
            raise ViewerError(f"--out {args.out}: expected a .yaml case file")
        from ..cad import find_seams, read_step

        parts = read_step(args.seams)
        names = [p.name for p in parts]
        if args.mount is not None and args.mount not in names:
            raise ViewerError(f"--mount: no part {args.mount!r} in {args.seams} (its parts: {', '.join(names)})")
        picks = SeamPicks(args.seams, parts, find_seams(parts, min_length_m=min_length), args.out, args.mount)
        from .seam_picker import start

        picker, port = start(picks, args.host, args.port)
    except ValueError as e:  # ViewerError, CadError
        print(f"weldcpp view: {one_line(e)}", file=sys.stderr)
        return 2
    if args.port and port != args.port:
        print(f"weldcpp view: port {args.port} is busy; serving on port {port} instead", flush=True)
    print(f"weldcpp view: {args.seams}: {len(parts)} part(s), {len(picks.candidates)} candidate seam(s) of at least "
          f"{min_length:g} m at http://{args.host}:{port}/; picked seams are written to {picks.out} "
          "(Ctrl+C stops)", flush=True)
    from .app import serve_forever

    serve_forever(picker)
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    from . import placement_layer

    problem = _mode_error(args)
    if problem is not None:
        print(f"weldcpp view: {problem}", file=sys.stderr)
        return 2
    if args.seams is not None:
        return cmd_view_seams(args)
    try:
        case = load_case(args.case)
        base = args.base or next(iter(case.bases))
        seam = args.seam or case.seams[0]
        run = build_run(case, args.robot, base, seam, args.camera, args.posture)
        if not (0 <= args.port <= 65535):
            raise ViewerError(f"--port {args.port}: expected a port number 0-65535")
        placement = placement_layer.read(args.study) if args.study else None
    except ValueError as e:  # ViewerError, a study.json that cannot be read
        print(f"weldcpp view: {one_line(e)}", file=sys.stderr)
        return 2
    if args.study and not placement:
        print(f"weldcpp view: {args.study}/study.json has no placement results: no heat map drawn", file=sys.stderr)
    if args.export:
        from .export_html import export

        try:
            out = export(run, args.export, placement)
        except ValueError as e:
            print(f"weldcpp view: {one_line(e)}", file=sys.stderr)
            return 2
        except OSError as e:  # named by --export, not by the hidden temporary file
            return write_failure("view", "--export", args.export, e)
        print(f"wrote {out} ({case.id} {robots.info(run.robot).name} base {run.base} seam {run.seam} camera {run.camera}, posture "
              f"{run.posture.label}); open it in a browser, no server needed")
        return 0
    from .app import serve_forever, start

    viewer, port = start(run, args.host, args.port, placement)
    if args.port and port != args.port:
        print(f"weldcpp view: port {args.port} is busy; serving on port {port} instead", flush=True)
    print(f"weldcpp view: {case.id} {robots.info(run.robot).name} base {run.base} seam {run.seam} at http://{args.host}:{port}/ "
          "(Ctrl+C stops)", flush=True)
    serve_forever(viewer)
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("view", help="the 3D viewer in the browser (viser), or a static HTML page of one run")
    p.add_argument("case", metavar="CASE", nargs="?",
                   help="a bundled case id (case1 ... case5) or a case file (not with --seams)")
    p.add_argument("--robot", metavar="ROBOT",
                   help="a bundled robot, a URDF or xacro file (default: the case file's robot:, else ur_like)")
    robot_options.add_arguments(p, default_robots="ur_like")
    p.add_argument("--base", metavar="BASE", help="default: the case's first base")
    p.add_argument("--seam", metavar="SEAM", help="default: the case's first seam")
    p.add_argument("--camera", default="front", metavar="CAMERA", help="front (default), behind or free")
    p.add_argument("--posture", metavar="LABEL", help="default: the run's best posture")
    p.add_argument("--port", type=int, default=8080, metavar="P",
                   help="default 8080; when busy, the next free port (printed)")
    p.add_argument("--host", default="127.0.0.1", metavar="HOST", help="default 127.0.0.1 (this machine only)")
    p.add_argument("--study", metavar="DIR", help="the --out folder of a `weldcpp study --placement`: its placement heat map")
    p.add_argument("--export", metavar="FILE.html", help="write a self-contained page of the run instead of serving")
    # issue 29: the seam picker, instead of a case
    p.set_defaults(without_robot=lambda a: a.seams is not None)  # robot_options.apply leaves them for RUN_ONLY
    p.add_argument("--seams", metavar="WORKPIECE.step",
                   help="instead of a CASE: the fillet seams found on a STEP assembly, to pick into a case file")
    p.add_argument("--out", metavar="CASE.yaml",
                   help="with --seams: the case file to write (default: WORKPIECE.yaml beside the STEP file)")
    p.add_argument("--min-length", type=float, metavar="M",
                   help="with --seams: leave out seams shorter than this (default 0.02 m)")
    p.add_argument("--mount", metavar="PART",
                   help="with --seams: stand base A on this part (default: on a floor added under the workpiece)")
    p.set_defaults(func=cmd_view)


__all__ = ["RUN_ONLY", "add_parser", "cmd_view", "cmd_view_seams"]
