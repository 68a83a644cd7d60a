"""Errors as the command line prints them (issue 16): every user error is one line on
stderr and exit code 2; a failed write names the option (``--out FILE``), never the
hidden temporary file that failed, and is exit code 1 only for a fault of the disk."""

from __future__ import annotations

import errno
import sys

# A write that fails for want of space, or of the device, is a fault (exit 1, like a study
# on a full disk); any other OSError (a file in the way, no permission, a folder in /proc)
# is the user's error (exit 2).
WRITE_FAULTS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EIO})


def one_line(e: BaseException) -> str:
    """A message on one line: a multi-line CaseError's lines joined by "; ", a heading
    ("x.yaml: invalid case file:") by a space."""
    out = ""
    for part in (p.strip() for p in str(e).splitlines()):
        if part:
            out += ("" if not out else " " if out.endswith(":") else "; ") + part
    return out


def print_warnings(command: str, case) -> None:
    """The case's warnings (Case.warnings: a floating base, a scene in mm), one line each on
    stderr: the run goes on, but its answer is likely not the one meant."""
    for line in case.warnings:
        print(f"weldcpp {command}: warning: {line}", file=sys.stderr)


def write_failure(command: str, option: str, target, e: OSError) -> int:
    """Print "weldcpp COMMAND: OPTION TARGET: cannot write (REASON)"; return the exit code."""
    print(f"weldcpp {command}: {option} {target}: cannot write ({e.strerror or e})", file=sys.stderr)
    return 1 if e.errno in WRITE_FAULTS else 2


__all__ = ["WRITE_FAULTS", "one_line", "print_warnings", "write_failure"]
