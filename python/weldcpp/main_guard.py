"""Worker processes started from a script's top level, without ``if __name__ == "__main__":``
(issue 28).

A worker process that is spawned (Dask's, always; multiprocessing's on macOS and, from
Python 3.14, by default on Linux) imports the main script again, as ``__mp_main__``, before
it does any work. A script that starts workers from its top level then starts them again
in every worker: the study ran three times on two workers, or Dask printed about 100 lines
of "Nanny failed to start". :func:`check` finds that case before any process starts, from
the script's own source, and stops with one line saying what to do.
"""

from __future__ import annotations

import ast
import sys


class MainGuardError(SystemExit):
    """A script would start worker processes from its top level.

    A SystemExit, so that the interpreter prints the one-line message and exits 1 without a
    traceback: the script cannot go on (every worker would run it again) and the fix is in
    the script, not in weldcpp."""


def _is_main_test(test: ast.expr) -> bool:
    """``__name__ == "__main__"``, either way round."""
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1 and isinstance(test.ops[0], ast.Eq)):
        return False
    sides = [test.left, test.comparators[0]]
    return (any(isinstance(s, ast.Name) and s.id == "__name__" for s in sides)
            and any(isinstance(s, ast.Constant) and s.value == "__main__" for s in sides))


def _guarded(source: str, line: int) -> bool:
    """Whether ``line`` of a module's source is in the body of an ``if __name__ == "__main__":``."""
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError):
        return True  # cannot tell: say nothing rather than stop a script that may be right
    for node in ast.walk(tree):
        if (isinstance(node, ast.If) and _is_main_test(node.test) and node.body
                and node.body[0].lineno <= line <= (node.body[-1].end_lineno or node.body[-1].lineno)):
            return True
    return False


def unguarded_call() -> tuple[str, int] | None:
    """(file, line) of the main script's top-level statement running now, when a spawned
    worker would run it again (it is not under ``if __name__ == "__main__":``); else None
    (an interactive session, ``python -c``, a notebook, ``python -m pkg``, a guarded call)."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    spec = getattr(getattr(main, "__spec__", None), "name", None) or ""
    # multiprocessing imports neither a main without a file nor a package's __main__.
    if main is None or not path or spec == "__main__" or spec.endswith(".__main__"):
        return None
    frame = sys._getframe(1)
    line = None
    while frame is not None:  # the outermost frame of the main module's own top level
        if frame.f_globals is main.__dict__ and frame.f_code.co_name == "<module>":
            line = frame.f_lineno
        frame = frame.f_back
    if line is None:
        return None
    try:
        with open(path, encoding="utf-8") as f:
            source = f.read()
    except (OSError, UnicodeDecodeError):
        return None
    return None if _guarded(source, line) else (path, line)


def check(what: str, serial: str) -> None:
    """Stop (:class:`MainGuardError`) when ``what`` (e.g. "jobs=2 starts 2 Dask workers") is
    called from a script's top level without the guard: its workers would run it again.
    ``serial`` names the setting that runs in this process instead (e.g. "jobs=0")."""
    where = unguarded_call()
    if where is not None:
        raise MainGuardError(f"weldcpp: {where[0]}, line {where[1]}: {what}, and each one runs this script "
                             f'again; put the call under if __name__ == "__main__": (or use {serial})')


__all__ = ["MainGuardError", "check", "unguarded_call"]
