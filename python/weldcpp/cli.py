"""The weldcpp command line.

Every user error is one line on stderr and exit code 2 (issue 16): argparse's own errors
too (:class:`_Parser`), bad numbers (:func:`_finite`, :func:`_positive_int`), empty lists
and an unusable ``--out``. A failure to write (a full disk) is one line and exit code 1;
SIGINT and SIGTERM stop the workers, leave ``--out`` as it was, and exit 130 or 143.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
from pathlib import Path

import numpy as np

from . import cases, interrupts, robot_options, robots, scheduler
from .case_input import ALLOW_OUTSIDE_MESHES
from .messages import one_line, print_warnings, write_failure


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors on one line (it prints the usage block first)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _finite(text: str) -> float:
    """A finite number (argparse type): "inf", "nan" and "1e999" are errors."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return x


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, got {n}")
    return n


def _limits_line(robot) -> str:
    lo, hi = robot.position_lower, robot.position_upper
    if np.all(np.isinf(lo)) and np.all(np.isinf(hi)):
        return "none (continuous joints)"
    return "  ".join("free" if np.isinf(a) and np.isinf(b) else f"{np.degrees(a):+.0f}..{np.degrees(b):+.0f}"
                     for a, b in zip(lo, hi)) + " deg"


def _load_listed(r: robots.RobotInfo):
    """(robot, tool frame) for `weldcpp robots`: at its weld tip, or, for a URDF with no torch
    yet (a maker's URDF before --tool, issue 28), at its flange."""
    # By the URDF's links, not by the words of the engine's error (a path or a link named
    # "...flange..." read as a flange link). Neither link: the error names the missing weld_tip.
    links = robots.link_names(r)
    if "weld_tip" not in links and "flange" in links:
        return robots.load(r, tool="flange"), "flange"
    return robots.load(r), "weld_tip"


def _listing(r: robots.RobotInfo) -> str:
    """One robot of `weldcpp robots`: what it is, its IK and limits, where its numbers come from."""
    robot, frame = _load_listed(r)
    torch = "" if frame == "weld_tip" else "\n  no torch (no 'weld_tip' link): give one with --tool (docs/robots.md)"
    speeds = " ".join(f"{v:.3g}" for v in robot.speed_limits)
    torques = " ".join(f"{t:.3g}" for t in robot.torque_limits)
    return "\n".join([
        f"{r.name}  {r.title}  [{r.group}]",
        (f"  morphology {r.morphology or 'unknown (no <weldcpp> element)'}; IK {robot.ik_method} "
         f"(up to {robot.ik_max_solutions} solutions); L_arm {robot.l_arm:.4g} m"),
        f"  position limits {_limits_line(robot)}",
        f"  speed limits {speeds} rad/s; torque limits {torques} N·m",
        f"  source: {r.source or 'not stated'}  (URDF {r.path})"]) + torch


def _summary(r: robots.RobotInfo) -> str:
    robot, frame = _load_listed(r)
    lines = [_listing(r), f"  IK method: {robot.ik_method_reason}", "  standard DH, read from the URDF:",
             "   i     d [m]     a [m]  alpha [rad]  offset [rad]"]
    # Rounded before printing, so that a URDF's 1e-11 m residue does not print as -0.0000.
    for i, (d, a, alpha, offset) in enumerate(np.round(robot.dh(), 9) + 0.0, start=1):
        lines.append(f"  {i:>2} {d:9.4f} {a:9.4f} {alpha:12.4f} {offset:13.4f}")
    lines.append("  joint   speed limit         torque limit")
    for j, (v, t) in enumerate(zip(robot.speed_limits, robot.torque_limits), start=1):
        lines.append(f"  {j}       {v:.4f} rad/s ({v * 60 / (2 * np.pi):.0f} rpm)  {t:.0f} N·m")
    q = np.array([0.0, -np.pi / 4, np.pi / 2, 0.0, np.pi / 4, 0.0])
    T = robot.fk(q)
    tau = robot.gravity_torques(q)
    lines.append(f"  at q = {np.array2string(q, precision=3)} rad, floor-mounted:")
    lines.append(f"    weld tip at {np.array2string(T[:3, 3], precision=4)} m, wire along {np.array2string(T[:3, 2], precision=3)}"
                 if frame == "weld_tip" else
                 f"    flange at {np.array2string(T[:3, 3], precision=4)} m, its z along {np.array2string(T[:3, 2], precision=3)}")
    lines.append(f"    holding torques {np.array2string(tau, precision=2)} N·m")
    return "\n".join(lines)


def cmd_robots(args: argparse.Namespace) -> int:
    """Without names: one entry per bundled robot; with names, 'all', 'paper' or URDF paths:
    each one's entry with its DH table and a sample posture."""
    try:
        chosen = robots.select(args.robots or [robots.ALL])
        text = "\n\n".join((_summary if args.robots else _listing)(r) for r in chosen)
    except ValueError as e:  # RobotError, or a URDF the core refuses
        print(f"weldcpp robots: {one_line(e)}", file=sys.stderr)
        return 2
    print(text)
    return 0


def _find_case(name: str):
    """A bundled case by id (case1 ... case5), or a case file by path."""
    for path in cases.bundled():
        if path.name.split("_")[0] == name:
            return cases.load_case(path)
    return cases.load_case(name)


def cmd_show(args: argparse.Namespace) -> int:
    from .atomic import atomic_path
    from .plot import draw_case  # matplotlib only when drawing

    try:
        case = _find_case(args.case)
    except ValueError as e:
        ids = ", ".join(p.name.split("_")[0] for p in cases.bundled())
        print(f"weldcpp show: {one_line(e)} (bundled cases: {ids})", file=sys.stderr)
        return 2
    try:
        out = _picture_path(args.out, case.id)
        with atomic_path(out) as tmp:  # never a half-written picture
            draw_case(case, tmp)
    except ValueError as e:  # a bad --out, or a mesh the picture cannot read
        print(f"weldcpp show: {one_line(e)}", file=sys.stderr)
        return 2
    except OSError as e:  # issue 16: "show --out /proc/x.png" is the user's error, exit 2
        return write_failure("show", "--out", args.out or out, e)
    print(out)
    return 0


def _picture_path(out: str | None, case_id: str) -> Path:
    """``show --out``: a file whose suffix matplotlib writes (FILE.png, .svg, ...), or a
    folder (an existing one, a name ending in "/", or a name without a suffix) that gets
    CASE_ID.png; default CASE_ID.png here (issue 16: "--out sub" wrote sub.png)."""
    from matplotlib.figure import Figure

    from .file_names import safe_name

    case_id = safe_name(case_id)  # issue 30: names are not paths
    if out is None:
        return Path(f"{case_id}.png")
    if not out.strip():
        raise ValueError("--out: expected a file or folder name, got an empty string")
    path = Path(out)
    if path.is_dir() or out.endswith(("/", "\\")) or not path.suffix:
        if path.exists() and not path.is_dir():
            raise ValueError(f"--out {out}: exists and is not a folder")
        return path / f"{case_id}.png"
    formats = Figure().canvas.get_supported_filetypes()
    if path.suffix.lower().lstrip(".") not in formats:
        raise ValueError(f"--out {out}: unknown picture format {path.suffix!r}; expected one of "
                         f"{', '.join('.' + f for f in sorted(formats))}, or a folder")
    return path


def _split(values, flag: str = "a list"):
    """Names given as separate words or comma-separated (--robots ur_like,puma_like); None
    when the option is not given; an option given with no name is an error (issue 16:
    "--robots ," ran both robots)."""
    if values is None:
        return None
    names = [x.strip() for v in values for x in v.split(",") if x.strip()]
    if not names:
        raise ValueError(f"{flag}: expected at least one name, got {' '.join(values)!r}")
    return names


class _Exit(Exception):
    """Leave a command with ``code``, its message printed, through its with-blocks as an
    exception: a staged results folder (weldcpp.results_dir) is then discarded. A plain
    ``return 2`` inside the block would leave it normally, and swap the half-made folder in
    place of --out (a damaged store after a study's evaluation replaced --out with it)."""

    def __init__(self, code: int):
        super().__init__(code)
        self.code = code


def _exit_codes(command):
    """A command that may raise _Exit(code) from inside its with-blocks."""
    import functools

    @functools.wraps(command)
    def run(args: argparse.Namespace) -> int:
        try:
            return command(args)
        except _Exit as e:
            return e.code
    return run


@_exit_codes
def cmd_study(args: argparse.Namespace) -> int:
    import contextlib
    import time

    from tqdm import tqdm

    from . import report, results_dir, study, workers
    from .result_store import FILENAME, STORE_FILES, ResultStore
    from .sensitivity import report as sensitivity_report

    t0 = time.perf_counter()
    stores = STORE_FILES + sensitivity_report.STORE_FILES
    with contextlib.ExitStack() as stack:
        try:
            names = [_split(v, f"--{k}") for k, v in (("robots", args.robots), ("bases", args.bases),
                                                      ("seams", args.seams), ("cameras", args.cameras))]
            specs = study.plan(args.cases or None, *names, args.spin_step_deg, args.torque_model)
            study.choose_reference(sorted({s.robot for s in specs}), args.reference)  # --reference among them
            jobs, note = workers.cap_jobs(args.jobs, args.force_jobs)
            # Everything is written into a fresh folder beside --out, swapped in whole at the
            # end (weldcpp.results_dir): an interrupt or a failure leaves --out as it was.
            # The placement sweep's resume store lives in --out across runs (kept by the swap).
            out_dir = stack.enter_context(results_dir.staged_results(
                args.out, own=results_dir.STUDY_OUTPUTS + stores, keep=stores))
            # A --scheduler is reached before any work: unreachable, it is one line now, not
            # after minutes of evaluation below a progress bar. A LocalCluster is started
            # later, for the placement section only.
            timeout = scheduler.timeout_of(args)
            if args.scheduler is not None and not (args.placement or args.sensitivity):
                # Was ignored without a word: the study's own runs use local worker processes.
                raise ValueError("--scheduler: only the --placement and --sensitivity tasks run on a scheduler; "
                                 "add one of them, or leave --scheduler out")
            remote = (args.placement or args.sensitivity) and args.scheduler is not None
            client = _placement_client(stack, jobs, args.scheduler, timeout) if remote else None
        except ValueError as e:  # StudyError, a case file that does not validate, a bad --out
            print(f"weldcpp study: {one_line(e)}", file=sys.stderr)
            raise _Exit(2) from None
        for file in sorted({s.case_file for s in specs}):
            print_warnings("study", study.load_case_cached(file))
        if note:
            print(f"weldcpp study: {note}", file=sys.stderr)
        # One pool of workers for the evaluations, the plots and the closest-parameter
        # search: they keep the cases and scenes they have loaded; they stop with this
        # process (weldcpp.workers).
        drawn = not args.no_plots  # the plots' files once drawn in the pool, else whether to draw them
        with contextlib.ExitStack() as pools:  # closed before the placement sweep starts its own
            pool = pools.enter_context(workers.worker_pool(jobs)) if jobs > 1 else None
            with tqdm(total=len(specs), desc="evaluating", unit="run", file=sys.stderr,
                      disable=args.quiet) as bar:
                result = study.run_study(args.cases or None, *names, jobs=jobs, spin_step_deg=args.spin_step_deg,
                                         relaxed=False, progress=bar.update, torque_model=args.torque_model,
                                         pool=pool, reference=args.reference)
            with contextlib.ExitStack() as bars:
                plotting = None
                if pool is not None and drawn:
                    # The plots need the evaluations only: queued first, the closest-parameter
                    # search behind them, both cores stay busy to the end (issue 11).
                    tasks = report.plot_tasks(result, out_dir)
                    plot_bar = bars.enter_context(tqdm(total=sum(len(t.outs) for t in tasks), desc="plotting",
                                                       unit="plot", file=sys.stderr, disable=args.quiet))
                    plotting = report.Plotting(tasks, pool, progress=plot_bar.update)
                if not args.no_relaxed:
                    from .study import relaxed

                    with tqdm(total=len(relaxed.targets(result)), desc="closest parameters", unit="seam",
                              file=sys.stderr, disable=args.quiet) as bar:
                        relaxed.add_relaxed(result, jobs=jobs, progress=bar.update, pool=pool)
                    result.comparison = study.compare(result.summary, result.settings["reference"])
                if plotting is not None:
                    drawn = plotting.files()
        if args.placement:
            from .placement.study_section import add_placement

            try:
                # The store stays in --out itself, not the staging folder, so that an
                # interrupted sweep resumes (weldcpp.results_dir keeps it across the swap).
                store = stack.enter_context(ResultStore(Path(args.out) / FILENAME, fresh=args.fresh))
                client = client or _placement_client(stack, jobs, None)
            except ValueError as e:  # StoreError: a damaged store, named
                print(f"weldcpp study: {one_line(e)}", file=sys.stderr)
                raise _Exit(2) from None
            with tqdm(desc="placements", unit="task", file=sys.stderr, disable=args.quiet) as bar:
                add_placement(result, jobs=jobs, scheduler=args.scheduler, store=store, progress=bar.update,
                              out_dir=None if args.no_plots else out_dir, client=client)
            _store_notes("study", store)
        sensitivity_plots = []
        if args.sensitivity:
            from .sensitivity import run as run_sensitivity
            from .sensitivity.study_section import add_sensitivity, study_plan

            try:  # like the placement store: in --out itself, kept across the swap
                store = stack.enter_context(ResultStore(Path(args.out) / sensitivity_report.STORE, fresh=args.fresh))
                client = client or _placement_client(stack, jobs, None)
            except ValueError as e:  # StoreError: a damaged store, named
                print(f"weldcpp study: {one_line(e)}", file=sys.stderr)
                raise _Exit(2) from None
            try:
                sp = study_plan(result, args.sensitivity, args.samples)
            except ValueError as e:  # SensitivityError: a bad --samples
                print(f"weldcpp study: {one_line(e)}", file=sys.stderr)
                raise _Exit(2) from None
            with tqdm(total=len(sp.tasks), desc=f"sensitivity {args.sensitivity}", unit="run", file=sys.stderr,
                      disable=args.quiet) as bar:
                s = run_sensitivity(sp, client=client, store=store, progress=bar.update)
            _store_notes("study", store)
            sensitivity_plots = add_sensitivity(result, s, out_dir=None if args.no_plots else out_dir)
        links_3d = None
        if args.export_3d:  # issue 13: one 3D page per run, linked from study.html
            from .viewer.export_html import export_study

            with tqdm(total=len(result.runs), desc="3D pages", unit="page", file=sys.stderr,
                      disable=args.quiet) as bar:
                links_3d = export_study(result, out_dir, progress=bar.update)
        n_plots = sum(len(t.outs) for t in report.plot_tasks(result, out_dir)) if drawn is True else 0
        with tqdm(total=n_plots, desc="plotting", unit="plot", file=sys.stderr,
                  disable=args.quiet or not n_plots) as bar:
            written = report.write_report(result, out_dir, jobs=jobs, plots=drawn, progress=bar.update,
                                          links_3d=links_3d, extra_plots=sensitivity_plots)
    if len(result.settings["robots"]) > 1:
        print(report.relative_text(result))
    else:  # one robot against itself is +0.0 % everywhere
        print(f"one robot ({result.settings['robots'][0]}): no relative performance to show (compare two or more "
              f"with --robots); its criterion values are in {args.out}/study.md")
    print(f"{len(specs)} runs, {len(result.records)} posture records; {len(written)} files in {args.out}/ "
          f"(study.json, study.md, study.html, tables/, plots/{', 3d/' if args.export_3d else ''})")
    print(f"total time {time.perf_counter() - t0:.1f} s (--jobs {jobs})")
    return 0


_REASONS = {"joint limit": "a tracked joint angle outside the joint's position limits (the URDF's revolute <limit>)",
            "reach": "the pose is out of reach or the tracked solution jumped",
            "collision": "bodies closer than the 0.01 m margin",
            "singularity": "within 6 deg of a singularity",
            "speed": "a joint speed over its limit",
            "torque": "a static torque over its limit"}
_DYNAMIC_TORQUE = "a dynamic torque (inverse dynamics along the path) over its limit"


def _check_run_arguments(args: argparse.Namespace, case) -> None:
    """--robot, --base, --seam (optional) and --camera of a case: StudyError naming the bad one."""
    from . import study

    robots.info(args.robot)  # a bundled name or a URDF path; RobotError names the choices
    if args.base not in case.bases:
        raise study.StudyError(f"case {case.id}: unknown base {args.base!r}; bases: {', '.join(case.bases)}")
    if args.seam is not None and args.seam not in case.seams:
        raise study.StudyError(f"case {case.id}: unknown seam {args.seam!r}; seams: {', '.join(case.seams)}")
    if args.camera not in study.CAMERAS:
        raise study.StudyError(f"unknown camera {args.camera!r}; cameras: {', '.join(study.CAMERAS)}")


def cmd_check(args: argparse.Namespace) -> int:
    import json

    from . import study
    from .evaluation import evaluate

    try:
        path = study.resolve_case(args.case)
        case = study.load_case_cached(str(path))
        _check_run_arguments(args, case)
    except ValueError as e:
        print(f"weldcpp check: {one_line(e)}", file=sys.stderr)
        return 2
    print_warnings("check", case)
    out = []
    for seam in [args.seam] if args.seam else case.seams:
        robot = robots.info(args.robot)  # results name it; the engine loads it by its ref
        spec = study.RunSpec(str(path), case.id, robot.name, args.base, seam, args.camera,
                             torque_model=args.torque_model)
        res = evaluate(case, robot.ref, args.base, seam, args.camera, torque_model=args.torque_model)
        out.append((res, study.run_record(spec, res), [study.posture_record(spec, res, p) for p in res.postures]))
    # As check_seam: exit 1 when a seam checked has no feasible posture.
    code = 0 if all(any(p.feasible for p in res.postures) for res, _, _ in out) else 1
    if args.json:
        print(json.dumps([{"run": run, "postures": recs} for _, run, recs in out], indent=1, sort_keys=True))
        return code
    for res, run, recs in out:
        print(f"{case.id} {run['robot']} base {args.base} seam {run['seam']} camera {args.camera}: "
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
    return code


def cmd_export(args: argparse.Namespace) -> int:
    from . import export, study
    from .evaluation import evaluate

    try:
        case = study.load_case_cached(str(study.resolve_case(args.case)))
        robots.info(args.robot)  # a bundled name or a URDF path; RobotError names the choices
        for what, name, known in (("base", args.base, case.bases), ("seam", args.seam, case.seams)):
            if name not in known:
                raise study.StudyError(f"case {case.id}: unknown {what} {name!r}; {what}s: {', '.join(known)}")
        if args.camera not in study.CAMERAS:
            raise study.StudyError(f"unknown camera {args.camera!r}; cameras: {', '.join(study.CAMERAS)}")
        fmt = export.output_format(args.out, args.format)  # issue 28: robot programs too
        if Path(args.out).is_dir():
            raise study.StudyError(f"--out {args.out}: is a folder, expected a file")
        if args.period is not None and fmt != "urscript":
            raise study.StudyError("--period: only for --format urscript (servoj's period)")
        if args.controller_files:
            export.check_apart(args.out, args.controller_files, fmt)
        print_warnings("export", case)
        res = evaluate(case, args.robot, args.base, args.seam, args.camera)
        chosen = res.best if args.posture is None else next((p for p in res.postures if p.label == args.posture), None)
        if chosen is None:
            labels = ", ".join(p.label for p in res.postures) or "none (the first pose has no IK solution)"
            raise study.StudyError(f"no posture {args.posture!r} in this run; postures: {labels}")
    except ValueError as e:
        print(f"weldcpp export: {one_line(e)}", file=sys.stderr)
        return 2
    try:
        if fmt in ("urscript", "rapid"):
            written = export.write_program(args.out, fmt, res, chosen, args.period)
        else:
            written = [export.write_trajectory(args.out, res, chosen)]
    except ValueError as e:  # no program of this posture (untracked samples, a bad --period)
        print(f"weldcpp export: {one_line(e)}", file=sys.stderr)
        return 2
    except OSError as e:
        return write_failure("export", "--out", args.out, e)
    if args.controller_files:
        try:
            written += export.write_controller_files(args.controller_files, case, res)
        except OSError as e:
            return write_failure("export", "--controller-files", args.controller_files, e)
    print(f"{case.id} {robots.info(args.robot).name} base {args.base} seam {args.seam} camera {args.camera}: "
          f"posture {chosen.label} "
          f"({'FEASIBLE' if chosen.feasible else 'infeasible'}, {100 * chosen.feasible_fraction:.1f} % of "
          f"{len(res.path)} samples); wrote {', '.join(str(p) for p in written)}")
    return 0


@_exit_codes
def cmd_place(args: argparse.Namespace) -> int:
    import contextlib

    from tqdm import tqdm

    from . import results_dir, study, workers
    from .placement import report
    from .placement.neighbourhood import axes
    from .placement.sweep import sweep
    from .result_store import FILENAME, STORE_FILES, ResultStore

    with contextlib.ExitStack() as stack:
        try:
            path = str(study.resolve_case(args.case))
            _check_run_arguments(args, study.load_case_cached(path))
            print_warnings("place", study.load_case_cached(path))
            swept = _place_robots(args)
            if args.jobs < 0:
                raise study.StudyError(f"--jobs: expected 0 (in this process) or more workers, got {args.jobs}")
            # issue 16: capped at the cores like study's (--jobs 1000 started 1000 Dask workers).
            jobs, note = workers.cap_jobs(args.jobs, args.force_jobs)
            axes("plane", args.span_m, args.grid_step)  # a bad grid is named before anything is written
            # issue 16, like study: the outputs are written into a fresh folder beside --out and
            # swapped in whole at the end, under a lock, so that an interrupt or a second place
            # on the same --out never leaves this run's .md beside an earlier run's .png. The
            # outputs of other cases and bases, and the resume store (in --out itself, written
            # as tasks finish), are kept across the swap.
            out_dir = stack.enter_context(results_dir.staged_results(
                args.out, own=report.OUTPUTS + STORE_FILES, keep=report.OUTPUTS + STORE_FILES))
            if note:
                print(f"weldcpp place: {note}", file=sys.stderr)
            # Before the progress bar and the store: an unreachable --scheduler is one line,
            # and leaves no store behind.
            client = _placement_client(stack, jobs, args.scheduler, scheduler.timeout_of(args))
            store = stack.enter_context(ResultStore(Path(args.out) / FILENAME, fresh=args.fresh))
        except ValueError as e:  # StudyError, CaseError, ResultsDirError, StoreError, a bad grid, ExecutionError
            print(f"weldcpp place: {one_line(e)}", file=sys.stderr)
            raise _Exit(2) from None
        try:
            with tqdm(desc="placements", unit="task", file=sys.stderr, disable=args.quiet) as bar:
                s = sweep(path, args.base, swept, reference=args.compare, seams=[args.seam] if args.seam else None,
                          cameras=[args.camera], span_m=args.span_m, step_m=args.grid_step,
                          optimise=swept if args.optimise else [], store=store, jobs=jobs,
                          client=client, progress=bar.update)
        except ValueError as e:  # a case error only the sweep finds, a store that cannot be written
            print(f"weldcpp place: {one_line(e)}", file=sys.stderr)
            raise _Exit(2) from None
        _store_notes("place", store)
        try:
            written = [Path(args.out) / p.name for p in report.write_outputs(s, out_dir)]
        except OSError as e:  # a full disk: nothing of this run reaches --out
            raise _Exit(write_failure("place", "--out", args.out, e)) from None
    print("\n".join(report.summary_lines(s)))
    if s.verdicts:
        print(report.verdict_table(s) + "\n")  # a blank line before --robot's grid
    print(report.table(s, robots.info(args.robot).name))
    print(f"{s.evaluated} tasks evaluated, {s.from_store} from the store ({store.path}); wrote "
          f"{', '.join(str(p) for p in written)}")
    return 0


def _store_notes(command: str, store) -> None:
    """The store's rows that failed their checksum and were evaluated again (issue 30), on stderr."""
    for line in store.notes():
        print(f"weldcpp {command}: {line}", file=sys.stderr)


def _place_robots(args: argparse.Namespace) -> list[str]:
    """The robots `weldcpp place` sweeps: --robot, and --compare only when asked for (was:
    both of the paper's arms whatever --robot, the other one's tasks for nothing)."""
    if args.compare is None:
        return [args.robot]
    if robots.info(args.compare).name == robots.info(args.robot).name:
        raise ValueError(f"--compare {args.compare}: is --robot itself; name another robot to compare with")
    return [args.robot, args.compare]


def _placement_client(stack, jobs: int, address: str | None, timeout: float = scheduler.DEFAULT_TIMEOUT_S):
    """The Dask client of the placement tasks (None: --jobs 0, in this process), closed
    with ``stack``; SchedulerError or ExecutionError (one line) for a --scheduler that is
    unreachable, silent past ``timeout`` or not a Dask scheduler (issue 30)."""
    from .execution import client_for, close_client

    if not (jobs > 0 or address is not None):
        return None
    client = client_for(jobs, address, timeout)
    stack.callback(close_client, client)
    return client


def _one_run_arguments(p: argparse.ArgumentParser, seam_required: bool) -> None:
    """CASE, --robot, --base, --seam, --camera: one (case, robot, base, seam, camera)."""
    p.add_argument("case", metavar="CASE", help="a bundled case id (case1 ... case5) or a case file")
    p.add_argument("--robot", metavar="ROBOT",
                   help=f"a bundled robot ({', '.join(robots.names())}), a URDF or xacro file (default: the case "
                        "file's robot:)")
    robot_options.add_arguments(p)
    p.add_argument("--base", required=True, metavar="BASE")
    p.add_argument("--seam", required=seam_required, metavar="SEAM",
                   help=None if seam_required else "default: every seam of the case")
    p.add_argument("--camera", default="front", metavar="CAMERA", help="front (default), behind or free")


def _torque_model_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--torque-model", default="static", choices=("static", "dynamic"),
                   help="the torques the torque rule checks: static holding torques (the paper's, default) or "
                        "dynamic ones along the path (inverse dynamics); both are reported")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="weldcpp", description="Welding-robot morphology and base placement.")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("robots", help="the robots: morphology, IK method, limits and source")
    p.add_argument("robots", nargs="*", metavar="ROBOT",
                   help=f"names ({', '.join(robots.names())}), 'all', 'paper' or URDF paths; with names, each one's "
                        "DH table and a sample posture (default: a list of every bundled robot)")
    robot_options.add_arguments(p)  # a maker's URDF with your torch: --tool, as in every command
    p.set_defaults(func=cmd_robots)
    p = sub.add_parser("show", help="draw a case: workpiece, seams, bases (PNG)")
    p.add_argument("case", metavar="CASE", help="a bundled case id (case1 ... case5) or a case file")
    p.add_argument("--out", metavar="FILE.png|DIR",
                   help="output file, or a folder for CASE_ID.png (default: CASE_ID.png here)")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("study", help="the study: every case, robot, base, seam and camera; tables and plots")
    p.add_argument("cases", nargs="*", metavar="CASE", help="bundled case ids or case files (default: all five)")
    p.add_argument("--robots", nargs="+", metavar="ROBOT",
                   help=f"robot names ({', '.join(robots.names())}), 'all' (every bundled robot), 'paper' (the "
                        "paper's three morphologies, the default) or URDF or xacro files")
    robot_options.add_arguments(p, default_robots=[robots.PAPER])
    p.add_argument("--reference", metavar="ROBOT",
                   help="the robot the others are compared with (default: puma_like, as in the paper, when it is "
                        "in the study, else the first by name)")
    p.add_argument("--bases", nargs="+", metavar="BASE", help="only these bases (default: every base)")
    p.add_argument("--seams", nargs="+", metavar="SEAM", help="only these seams (default: every seam)")
    p.add_argument("--cameras", nargs="+", metavar="CAMERA", help="default: front behind free")
    p.add_argument("--out", default="results", metavar="DIR",
                   help="output directory (default: results), replaced whole when the study is done")
    p.add_argument("--jobs", type=_positive_int, default=1, metavar="N",
                   help="worker processes (default: 1; at most the cores available)")
    p.add_argument("--force-jobs", action="store_true", help="allow --jobs above the cores available")
    p.add_argument("--spin-step-deg", type=_finite, default=10.0, metavar="DEG",
                   help="free spin resolution, 0.5 to 180 (default: 10)")
    p.add_argument("--no-relaxed", action="store_true",
                   help="skip the closest feasible parameters and the relaxed counts of criteria 4 and 5")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--placement", action="store_true",
                   help="add the robustness and best placement section (docs/placement.md; on Dask, resumable)")
    p.add_argument("--sensitivity", choices=("oat", "morris", "sobol"),
                   help="also what each verdict depends on: the criteria over the uncertain parameters "
                        "(docs/sensitivity.md; weldcpp sensitivity runs it alone)")
    p.add_argument("--samples", type=int, metavar="N", help="with --sensitivity morris or sobol: the sample count")
    p.add_argument("--fresh", action="store_true",
                   help="with --placement or --sensitivity: discard the stored results")
    scheduler.add_arguments(p, help_scheduler="with --placement or --sensitivity: run their tasks on this Dask "
                                              "scheduler (default: --jobs workers)")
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
    p.add_argument("--out", required=True, metavar="FILE",
                   help="the trajectory (.csv, .json) or a robot program (.script URScript, .mod RAPID, with the "
                        "trajectory's .csv beside it)")
    p.add_argument("--format", choices=("csv", "json", "urscript", "rapid"),
                   help="what --out holds (default: by its suffix); urscript: servoj at the sample period, "
                        "rapid: timed MoveAbsJ")
    p.add_argument("--period", type=_finite, metavar="S",
                   help="with --format urscript: resample at this period at most (default: the sample period)")
    p.add_argument("--controller-files", metavar="DIR",
                   help="also write robot.urdf, scene.json and path.csv of the run (check_seam replays them)")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("place", help="base placements along a base's mount: neighbourhood, optimum, heat map")
    _one_run_arguments(p, seam_required=False)
    p.add_argument("--span-m", type=_finite, default=0.2, metavar="M",
                   help="the neighbourhood: +-M around the case's base (0.2; on a tube along it, +-30 deg around)")
    p.add_argument("--grid-step", type=_finite, default=0.05, metavar="M", help="grid step (0.05)")
    p.add_argument("--optimise", action="store_true",
                   help="also the optimum on the whole mount face (CMA-ES; with --compare, of both robots)")
    p.add_argument("--compare", metavar="ROBOT",
                   help="also sweep this robot (a bundled name or a URDF file) and compare --robot with it: win, "
                        "tie or loss at the case's base, over the neighbourhood and at the optima")
    p.add_argument("--out", default="placement", metavar="DIR",
                   help="table, heat map, JSON and the resumable result store (default: placement)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=1, metavar="N",
                       help="Dask LocalCluster of N worker processes (default 1; 0: in this process; at most the "
                            "cores available)")
    scheduler.add_arguments(p, where)
    p.add_argument("--force-jobs", action="store_true", help="allow --jobs above the cores available")
    p.add_argument("--fresh", action="store_true", help="discard the stored results and start over")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_place)

    from .cad.command import add_parser as add_seams_parser  # issue 29: weldcpp seams
    from .sensitivity.command import add_parser as add_sensitivity_parser  # issue 27
    from .viewer.command import add_parser as add_view_parser  # issue 13: weldcpp view

    add_view_parser(sub)
    add_sensitivity_parser(sub)
    add_seams_parser(sub)
    for name in CASE_COMMANDS:  # issue 30: the commands that read case files
        sub.choices[name].add_argument(
            "--allow-outside-meshes", action="store_true",
            help="let the case files' meshes lie outside their folder (refused by default: docs/file_formats.md)")
    return parser


# The commands that load case files: each takes --allow-outside-meshes.
CASE_COMMANDS = ("show", "study", "check", "export", "place", "view", "sensitivity")


def _terminate(signum, frame):
    interrupts.request(signum)  # kept, should this raise land where Python ignores it
    if interrupts.deferring():  # raised at the end of the block (a Dask cluster starting or closing)
        return
    raise KeyboardInterrupt(signum)  # unwinds like Ctrl-C: workers stopped, staging removed


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    previous = {sig: signal.signal(sig, _terminate) for sig in (signal.SIGTERM, signal.SIGINT)}
    interrupts.clear()
    # issue 30: the switch is an environment variable, so that the worker processes (forked,
    # spawned by Dask) that load the case files see it too; set for this command only.
    allow_before = os.environ.get(ALLOW_OUTSIDE_MESHES)
    if getattr(args, "allow_outside_meshes", False):
        os.environ[ALLOW_OUTSIDE_MESHES] = "1"
    try:
        with interrupts.quiet_lost_raises():
            robot_options.apply(args)  # --tool, --l-arm, --package-path: the robots rewritten to their copies
            return args.func(args)
    except KeyboardInterrupt as e:
        signum = e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
        print(f"weldcpp {args.command}: stopped by {signal.Signals(signum).name}; nothing was left half-written",
              file=sys.stderr)
        return 128 + signum
    except ValueError as e:  # a user error that a command did not word itself
        print(f"weldcpp {args.command}: {one_line(e)}", file=sys.stderr)
        return 2
    except OSError as e:  # a full disk, a folder that went away: one line, not a traceback
        what = f"{e.filename}: " if e.filename else ""
        print(f"weldcpp {args.command}: {what}{e.strerror or e}", file=sys.stderr)
        return 1
    finally:
        if allow_before is None:
            os.environ.pop(ALLOW_OUTSIDE_MESHES, None)
        else:
            os.environ[ALLOW_OUTSIDE_MESHES] = allow_before
        interrupts.clear()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


if __name__ == "__main__":
    sys.exit(main())
