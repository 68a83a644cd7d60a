"""The weldcpp command line."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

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


def _split(values):
    """Names given as separate words or comma-separated (--robots ur_like,puma_like)."""
    return [x for v in values or () for x in v.split(",") if x] or None


def cmd_study(args: argparse.Namespace) -> int:
    import contextlib
    import time
    from concurrent.futures import ProcessPoolExecutor

    from tqdm import tqdm

    from . import report, study

    t0 = time.perf_counter()
    try:
        specs = study.plan(args.cases or None, _split(args.robots), _split(args.bases), _split(args.seams),
                           _split(args.cameras), args.spin_step_deg, args.torque_model)
    except ValueError as e:  # StudyError, or a case file that does not validate
        print(f"weldcpp study: {e}", file=sys.stderr)
        return 2
    if args.jobs < 1:
        print(f"weldcpp study: --jobs must be at least 1, got {args.jobs}", file=sys.stderr)
        return 2
    # One pool of workers for the evaluations and the closest-parameter search: they keep
    # the cases and scenes they have loaded.
    with contextlib.ExitStack() as stack:
        pool = stack.enter_context(ProcessPoolExecutor(max_workers=args.jobs)) if args.jobs > 1 else None
        with tqdm(total=len(specs), desc="evaluating", unit="run", file=sys.stderr, disable=args.quiet) as bar:
            result = study.run_study(args.cases or None, _split(args.robots), _split(args.bases), _split(args.seams),
                                     _split(args.cameras), jobs=args.jobs, spin_step_deg=args.spin_step_deg,
                                     relaxed=False, progress=bar.update, torque_model=args.torque_model, pool=pool)
        if not args.no_relaxed:
            from . import relaxed

            with tqdm(total=len(relaxed.targets(result)), desc="closest parameters", unit="seam", file=sys.stderr,
                      disable=args.quiet) as bar:
                relaxed.add_relaxed(result, jobs=args.jobs, progress=bar.update, pool=pool)
            study.compare(result.summary)
    links_3d = None
    if args.export_3d:  # issue 13: one 3D page per run, linked from study.html
        from .viewer.export_html import export_study

        with tqdm(total=len(result.runs), desc="3D pages", unit="page", file=sys.stderr, disable=args.quiet) as bar:
            links_3d = export_study(result, args.out, progress=bar.update)
    n_plots = len(report.plot_tasks(result, args.out)) if not args.no_plots else 0
    with tqdm(total=n_plots, desc="plotting", unit="plot", file=sys.stderr, disable=args.quiet or not n_plots) as bar:
        written = report.write_report(result, args.out, jobs=args.jobs, plots=not args.no_plots,
                                      progress=bar.update, links_3d=links_3d)
    print(report.relative_text(result))
    print(f"{len(specs)} runs, {len(result.records)} posture records; {len(written)} files in {args.out}/ "
          f"(study.json, study.md, study.html, tables/, plots/{', 3d/' if args.export_3d else ''})")
    print(f"total time {time.perf_counter() - t0:.1f} s (--jobs {args.jobs})")
    return 0


_REASONS = {"reach": "the pose is out of reach or the tracked solution jumped",
            "collision": "bodies closer than the 0.01 m margin",
            "singularity": "within 6 deg of a singularity",
            "speed": "a joint speed over its limit",
            "torque": "a static torque over its limit"}
_DYNAMIC_TORQUE = "a dynamic torque (inverse dynamics along the path) over its limit"


def cmd_check(args: argparse.Namespace) -> int:
    import json

    from . import study
    from .evaluation import evaluate

    try:
        path = study.resolve_case(args.case)
        case = study._load(str(path))
        if args.robot not in robots.names():
            raise study.StudyError(f"unknown robot {args.robot!r}; bundled robots: {', '.join(robots.names())}")
        if args.base not in case.bases:
            raise study.StudyError(f"case {case.id}: unknown base {args.base!r}; bases: {', '.join(case.bases)}")
        if args.seam is not None and args.seam not in case.seams:
            raise study.StudyError(f"case {case.id}: unknown seam {args.seam!r}; seams: {', '.join(case.seams)}")
        if args.camera not in study.CAMERAS:
            raise study.StudyError(f"unknown camera {args.camera!r}; cameras: {', '.join(study.CAMERAS)}")
    except ValueError as e:
        print(f"weldcpp check: {e}", file=sys.stderr)
        return 2
    out = []
    for seam in [args.seam] if args.seam else case.seams:
        spec = study.RunSpec(str(path), case.id, args.robot, args.base, seam, args.camera,
                             torque_model=args.torque_model)
        res = evaluate(case, args.robot, args.base, seam, args.camera, torque_model=args.torque_model)
        out.append((res, study.run_record(spec, res), [study.posture_record(spec, res, p) for p in res.postures]))
    if args.json:
        print(json.dumps([{"run": run, "postures": recs} for _, run, recs in out], indent=1, sort_keys=True))
        return 0
    for res, run, recs in out:
        print(f"{case.id} {args.robot} base {args.base} seam {run['seam']} camera {args.camera}: "
              f"{run['criterion']} = {run['value']:.4g} {run['unit']} (best posture {run['best_posture']}, "
              f"{run['similar']} similar; {run['feasible_postures']} of {run['postures']} postures feasible)")
        if not recs:
            print("  no posture: the first pose has no IK solution")
        for r in recs:
            verdict = "FEASIBLE  " if r["feasible"] else "infeasible"
            part = (f"{100 * r['feasible_fraction']:5.1f} % of samples, longest s = {r['interval_s_m'][0]:.3f}-"
                    f"{r['interval_s_m'][1]:.3f} m" if r["interval_s_m"] else "  0.0 % of samples")
            line = f"  {r['posture']}  {verdict}  {part}"
            f = r["first_failure"]
            if f:
                reason = _DYNAMIC_TORQUE if f["rule"] == "torque" and args.torque_model == "dynamic" else _REASONS[f["rule"]]
                line += f"; first failure: {f['rule']} ({f['what']}) at s = {f['s_m']:.3f} m: {reason}"
            print(line)
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from . import export, study
    from .evaluation import evaluate

    try:
        case = study._load(str(study.resolve_case(args.case)))
        if args.robot not in robots.names():
            raise study.StudyError(f"unknown robot {args.robot!r}; bundled robots: {', '.join(robots.names())}")
        for what, name, known in (("base", args.base, case.bases), ("seam", args.seam, case.seams)):
            if name not in known:
                raise study.StudyError(f"case {case.id}: unknown {what} {name!r}; {what}s: {', '.join(known)}")
        if args.camera not in study.CAMERAS:
            raise study.StudyError(f"unknown camera {args.camera!r}; cameras: {', '.join(study.CAMERAS)}")
        if Path(args.out).suffix.lower() not in (".csv", ".json"):
            raise study.StudyError(f"--out {args.out}: expected a .csv or .json file")
        if Path(args.out).is_dir():
            raise study.StudyError(f"--out {args.out}: is a folder, expected a .csv or .json file")
        res = evaluate(case, args.robot, args.base, args.seam, args.camera)
        chosen = res.best if args.posture is None else next((p for p in res.postures if p.label == args.posture), None)
        if chosen is None:
            labels = ", ".join(p.label for p in res.postures) or "none (the first pose has no IK solution)"
            raise study.StudyError(f"no posture {args.posture!r} in this run; postures: {labels}")
    except ValueError as e:
        print(f"weldcpp export: {e}", file=sys.stderr)
        return 2
    try:
        written = [export.write_trajectory(args.out, res, chosen)]
        if args.controller_files:
            written += export.write_controller_files(args.controller_files, case, res)
    except OSError as e:
        print(f"weldcpp export: cannot write {e.filename}: {e.strerror}", file=sys.stderr)
        return 2
    print(f"{case.id} {args.robot} base {args.base} seam {args.seam} camera {args.camera}: posture {chosen.label} "
          f"({'FEASIBLE' if chosen.feasible else 'infeasible'}, {100 * chosen.feasible_fraction:.1f} % of "
          f"{len(res.path)} samples); wrote {', '.join(str(p) for p in written)}")
    return 0


def cmd_place(args: argparse.Namespace) -> int:
    import numpy as np

    from . import placement, study

    try:
        case = study._load(str(study.resolve_case(args.case)))
        if args.seam not in case.seams:
            raise ValueError(f"case {case.id}: unknown seam {args.seam!r}; seams: {', '.join(case.seams)}")
        if args.robot not in robots.names():
            raise ValueError(f"unknown robot {args.robot!r}; bundled robots: {', '.join(robots.names())}")
        if not (args.span_m >= 0 and args.step_m > 0):
            raise ValueError("--span-m must be >= 0 and --step-m > 0")
        n = round(args.span_m / args.step_m)
        grid = np.round(np.arange(-n, n + 1) * args.step_m, 12)
        s = placement.sweep(case, args.robot, args.base, args.seam, args.camera, dx=grid, dy=grid,
                            dyaw_deg=args.yaw_deg)
    except ValueError as e:
        print(f"weldcpp place: {e}", file=sys.stderr)
        return 2
    dx, dy, dyaw = s.best_offset
    print(f"{s.case} {s.robot} seam {s.seam} camera {s.camera}: {s.criterion} from base {s.base} = "
          f"{s.nominal_value:.4g} {s.unit}; best over {s.values.size} placements = {s.best_value:.4g} at "
          f"dx = {dx:+.3f} m, dy = {dy:+.3f} m, dyaw = {dyaw:+.1f} deg (in the base frame, along its mount); "
          f"a one-step move costs at most {s.sensitivity:.4g}")
    print(s.table())
    return 0


def _one_run_arguments(p: argparse.ArgumentParser, seam_required: bool) -> None:
    """CASE, --robot, --base, --seam, --camera: one (case, robot, base, seam, camera)."""
    p.add_argument("case", metavar="CASE", help="a bundled case id (case1 ... case5) or a case file")
    p.add_argument("--robot", required=True, metavar="ROBOT", help=", ".join(robots.names()))
    p.add_argument("--base", required=True, metavar="BASE")
    p.add_argument("--seam", required=seam_required, metavar="SEAM",
                   help=None if seam_required else "default: every seam of the case")
    p.add_argument("--camera", default="front", metavar="CAMERA", help="front (default), behind or free")


def _torque_model_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--torque-model", default="static", choices=("static", "dynamic"),
                   help="the torques the torque rule checks: static holding torques (the paper's, default) or "
                        "dynamic ones along the path (inverse dynamics); both are reported")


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

    p = sub.add_parser("study", help="the study: every case, robot, base, seam and camera; tables and plots")
    p.add_argument("cases", nargs="*", metavar="CASE", help="bundled case ids or case files (default: all five)")
    p.add_argument("--robots", nargs="+", metavar="ROBOT", help=f"default: {' '.join(robots.names())}")
    p.add_argument("--bases", nargs="+", metavar="BASE", help="only these bases (default: every base)")
    p.add_argument("--seams", nargs="+", metavar="SEAM", help="only these seams (default: every seam)")
    p.add_argument("--cameras", nargs="+", metavar="CAMERA", help="default: front behind free")
    p.add_argument("--out", default="results", metavar="DIR", help="output directory (default: results)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (default: 1)")
    p.add_argument("--spin-step-deg", type=float, default=10.0, metavar="DEG",
                   help="free spin resolution (default: 10)")
    p.add_argument("--no-relaxed", action="store_true",
                   help="skip the closest feasible parameters and the relaxed counts of criteria 4 and 5")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--export-3d", action="store_true",
                   help="also write one self-contained 3D page per run (3d/*.html), linked from study.html")
    _torque_model_argument(p)
    p.set_defaults(func=cmd_study)

    p = sub.add_parser("check", help="one case, robot and base: the verdict per posture and the first failure")
    _one_run_arguments(p, seam_required=False)
    p.add_argument("--json", action="store_true", help="the runs and posture records as JSON")
    _torque_model_argument(p)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("export", help="a posture's joint trajectory (CSV or JSON), and the controller's files")
    _one_run_arguments(p, seam_required=True)
    p.add_argument("--posture", metavar="LABEL", help="the posture to export, e.g. S+E-W+ (default: the best)")
    p.add_argument("--out", required=True, metavar="FILE", help="the trajectory, .csv or .json")
    p.add_argument("--controller-files", metavar="DIR",
                   help="also write robot.urdf, scene.json and path.csv of the run (check_seam replays them)")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("place", help="sweep base placements around a base along its mount: best and sensitivity")
    _one_run_arguments(p, seam_required=True)
    p.add_argument("--span-m", type=float, default=0.2, metavar="M", help="offsets up to +-M in x and y (0.2)")
    p.add_argument("--step-m", type=float, default=0.05, metavar="M", help="grid step (0.05)")
    p.add_argument("--yaw-deg", type=float, nargs="+", default=[0.0], metavar="DEG", help="turns about base z (0)")
    p.set_defaults(func=cmd_place)

    from .viewer.command import add_parser as add_view_parser  # issue 13: weldcpp view

    add_view_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
