"""``weldcpp sensitivity`` (spec/uncertainty.md "The analysis"): argument checks (one line
on stderr and exit 2 for a bad one), the tasks on Dask with the resumable store in --out,
a progress bar with an ETA, then sensitivity.json, sensitivity.md and the plots, swapped
into --out whole (weldcpp.results_dir)."""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from .. import robot_options, scheduler
from ..messages import one_line, write_failure


def _names(values) -> list[str] | None:
    if values is None:
        return None
    return [x.strip() for v in values for x in v.split(",") if x.strip()]


class _Failed(Exception):
    """Leave the command with ``code`` through its with-blocks, so that the staged folder is
    discarded (a plain return would swap it in place of --out)."""

    def __init__(self, code: int):
        super().__init__(code)
        self.code = code


def cmd_sensitivity(args: argparse.Namespace) -> int:
    try:
        return _sensitivity(args)
    except _Failed as e:
        return e.code


def _sensitivity(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from .. import results_dir, workers
    from ..execution import client_for, close_client
    from ..result_store import ResultStore
    from . import plan, report, run

    with contextlib.ExitStack() as stack:
        try:
            if args.jobs < 0:
                raise ValueError(f"--jobs: expected 0 (in this process) or more workers, got {args.jobs}")
            p = plan(_names(args.cases), _names(args.robots), _names(args.parameters), args.method, args.samples,
                     args.seed, args.reference)
            jobs, note = workers.cap_jobs(args.jobs, args.force_jobs)
            out_dir = stack.enter_context(results_dir.staged_results(
                args.out, own=report.OUTPUTS + report.STORE_FILES, keep=report.STORE_FILES))
            if note:
                print(f"weldcpp sensitivity: {note}", file=sys.stderr)
            client = None
            timeout = scheduler.timeout_of(args)
            if jobs > 0 or args.scheduler is not None:
                client = client_for(jobs, args.scheduler, timeout)
                stack.callback(close_client, client)
            # In --out itself, written as tasks finish: a killed run resumes (the swap keeps it).
            store = stack.enter_context(ResultStore(Path(args.out) / report.STORE, fresh=args.fresh))
        except ValueError as e:  # SensitivityError, StudyError, CaseError, ResultsDirError, StoreError, ExecutionError
            print(f"weldcpp sensitivity: {one_line(e)}", file=sys.stderr)
            raise _Failed(2) from None
        cases = ", ".join(c.case for c in p.cases)
        with tqdm(total=len(p.tasks), desc=f"sensitivity {p.settings['method']} ({cases})", unit="run",
                  file=sys.stderr, disable=args.quiet) as bar:
            s = run(p, client=client, store=store, progress=bar.update)
        for line in store.notes():  # rows that failed their checksum, evaluated again (issue 30)
            print(f"weldcpp sensitivity: {line}", file=sys.stderr)
        try:
            written = report.write_outputs(s.to_json(), out_dir, plots=not args.no_plots)
        except OSError as e:
            raise _Failed(write_failure("sensitivity", "--out", args.out, e)) from None
    for e in s.cases:
        print(f"{e['case']} ({e['criterion']}): {report.verdict(e)}")
    print(f"{s.stats.evaluated} runs evaluated, {s.stats.from_store} from the store ({store.path}) in "
          f"{s.stats.wall_s:.1f} s on {s.stats.workers} worker(s); wrote "
          f"{', '.join(str(Path(args.out) / w.relative_to(out_dir)) for w in written)}")
    return 0


def add_parser(sub) -> None:
    from .design import METHODS

    p = sub.add_parser("sensitivity", help="what each verdict depends on: the criteria over the uncertain "
                                           "parameters (one-at-a-time, Morris, Sobol)")
    p.add_argument("cases", nargs="*", metavar="CASE", help="bundled case ids or case files (default: all five)")
    p.add_argument("--robots", nargs="+", metavar="ROBOT",
                   help="names, 'all', 'paper' or URDF files (default: puma_like ur_like, the paper's comparison)")
    robot_options.add_arguments(p, default_robots=["puma_like", "ur_like"])
    p.add_argument("--reference", metavar="ROBOT", help="the robot the others are compared with (default puma_like)")
    p.add_argument("--parameters", nargs="+", metavar="P", help="the parameters to vary (default: all of each case)")
    p.add_argument("--method", choices=METHODS, default="oat", help="oat (default), morris or sobol")
    p.add_argument("--samples", type=int, metavar="N",
                   help="Morris trajectories (default 10) or Sobol base points, a power of 2 (default 32)")
    p.add_argument("--seed", type=int, default=0, help="the sampling and bootstrap seed (default 0)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=1, metavar="N",
                       help="Dask LocalCluster of N worker processes (default 1; 0: in this process)")
    scheduler.add_arguments(p, where)
    p.add_argument("--force-jobs", action="store_true", help="allow --jobs above the cores available")
    p.add_argument("--out", default="sensitivity", metavar="DIR",
                   help="sensitivity.json, .md, plots and the resumable store (default: sensitivity)")
    p.add_argument("--fresh", action="store_true", help="discard the stored results and start over")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sensitivity)


__all__ = ["add_parser", "cmd_sensitivity"]
