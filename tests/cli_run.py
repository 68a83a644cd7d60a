"""Run weldcpp's command line inside the test's process: ``weldcpp.cli.main(argv)``, with
argparse's own exits (SystemExit: --help, a bad option) turned into their exit codes. The
one copy of what test_case_limits, test_names_paths, test_cli_hostile and
test_results_faults each wrote for themselves."""

from __future__ import annotations

import contextlib
import io

from weldcpp import cli


def _main(argv) -> int:
    try:
        return cli.main(argv)
    except SystemExit as e:
        return e.code


def run_cli(argv, capsys=None) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of ``weldcpp.cli.main(argv)``: read from pytest's
    ``capsys`` when given, else from the streams swapped in around the call (in a forked
    child, which has no capsys)."""
    if capsys is not None:
        code = _main(argv)
        out, err = capsys.readouterr()
        return code, out, err
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = _main(argv)
    return code, out.getvalue(), err.getvalue()
