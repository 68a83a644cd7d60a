"""scripts/setup.sh installs what the CLI needs, and the test oracles only with --test
(issue 28: set-up installed every test dependency, a 1.1 GB .venv, and showed nothing
during a 4.5-minute build).

setup.sh runs here in a copy of the clone whose .venv/bin/python records the pip calls
(and runs the real interpreter for the rest) and whose dpkg-query says every Debian package
is installed: nothing is installed or built. The oracles are pyproject.toml's own lists
and, for the runtime list, the package's imports read from its source."""

from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]

FAKE_PYTHON = """#!/bin/bash
if [ "$1" = "-m" ] && [ "$2" = "pip" ]; then
  echo "${*:3}" >> "$PIP_CALLS"
  case " $* " in
    *" -v "*) printf 'pip noise\\n  *** Building project with Ninja...\\n  [1/2] Building CXX object a.o\\n'
              printf '  [2/2] Linking CXX shared module\\nmore noise\\n';;
  esac
  exit 0
fi
exec "$REAL_PYTHON" "$@"
"""


def _name(req: str) -> str:
    return re.split(r"[<>=\[; ]", req, maxsplit=1)[0].lower().replace("_", "-")


def _setup(tmp_path, *args) -> tuple[subprocess.CompletedProcess, list[str]]:
    clone = tmp_path / "clone"
    (clone / "scripts").mkdir(parents=True)
    shutil.copy2(ROOT / "scripts" / "setup.sh", clone / "scripts")
    shutil.copy2(ROOT / "pyproject.toml", clone)
    (clone / "CMakeLists.txt").write_text("")
    (clone / ".venv" / "bin").mkdir(parents=True)
    (clone / ".venv" / "bin" / "python").write_text(FAKE_PYTHON)
    (clone / ".venv" / "bin" / "python").chmod(0o755)
    stub = tmp_path / "stub"
    stub.mkdir()
    (stub / "dpkg-query").write_text("#!/bin/sh\nprintf 'install ok installed'\n")
    (stub / "dpkg-query").chmod(0o755)
    calls = tmp_path / "pip_calls"
    env = {**os.environ, "PATH": f"{stub}:{os.environ['PATH']}", "PIP_CALLS": str(calls),
           "REAL_PYTHON": sys.executable}
    out = subprocess.run(["bash", str(clone / "scripts" / "setup.sh"), *args], check=False, cwd=tmp_path,
                         env=env, capture_output=True, text=True, timeout=60)
    return out, (calls.read_text().splitlines() if calls.exists() else [])


def _installed(calls: list[str]) -> set[str]:
    """The requirements named by the pip install calls (not pip itself, not the package)."""
    words = [w for c in calls if " install " in f" {c} " and "--no-deps" not in c for w in c.split()]
    return {_name(w) for w in words if not w.startswith("-") and w not in ("install", "pip")}


def test_a_plain_setup_installs_the_runtime_dependencies_only(tmp_path):
    out, calls = _setup(tmp_path)
    assert out.returncode == 0, out.stderr
    runtime = {_name(r) for r in PROJECT["dependencies"]}
    test_only = {_name(r) for r in PROJECT["optional-dependencies"]["test"]} - runtime
    got = _installed(calls)
    assert runtime <= got and not (got & test_only), (got, test_only)
    # The package itself, built without the extras.
    assert any(" --no-deps ." in c and "[test]" not in c for c in calls)


def test_setup_with_test_adds_the_test_extra(tmp_path):
    out, calls = _setup(tmp_path, "--test")
    assert out.returncode == 0, out.stderr
    assert {_name(r) for r in PROJECT["optional-dependencies"]["test"]} <= _installed(calls)


def test_the_build_shows_its_progress_lines_and_no_noise(tmp_path):
    out, _ = _setup(tmp_path)
    lines = out.stdout.splitlines()
    assert "  *** Building project with Ninja..." in lines and "  [2/2] Linking CXX shared module" in lines
    assert "noise" not in out.stdout


def test_the_runtime_dependencies_cover_every_import_of_the_package():
    # Every third-party module the package imports, by the distribution that provides it.
    from importlib.metadata import packages_distributions

    dists = packages_distributions()
    runtime = {_name(r) for r in PROJECT["dependencies"]}
    # A user's optional extra (e.g. "frames": pandas) covers its module, which says to
    # install the extra when it is missing; the test extra covers nothing the package imports.
    runtime |= {_name(r) for extra, reqs in PROJECT["optional-dependencies"].items() if extra != "test"
                for r in reqs}
    missing = set()
    for f in (ROOT / "python" / "weldcpp").rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                     else [])
            for n in names:
                top = n.split(".")[0]
                if top in sys.stdlib_module_names or top == "weldcpp":
                    continue
                provided = {_name(d) for d in dists.get(top, [top])}
                if not provided & runtime:
                    missing.add(f"{f.relative_to(ROOT)}: {top} ({', '.join(sorted(provided))})")
    assert not missing, sorted(missing)
