"""``weldcpp view``: argument checks (one line on stderr and exit 2 for a bad one), then
the live viewer or, with --export, the static page."""

from __future__ import annotations

import argparse
import sys

from .. import robot_options, robots
from ..messages import one_line, write_failure
from .run import ViewerError, build_run, load_case


def cmd_view(args: argparse.Namespace) -> int:
    from . import placement_layer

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
    p.add_argument("case", metavar="CASE", help="a bundled case id (case1 ... case5) or a case file")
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
    p.set_defaults(func=cmd_view)


__all__ = ["add_parser", "cmd_view"]
