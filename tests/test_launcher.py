"""scripts/weldcpp, the README's command in a fresh shell (issue 28): `weldcpp` is on PATH
only once .venv/bin/activate is sourced, so every example said "command not found"."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAUNCHER = ROOT / "scripts" / "weldcpp"


def _fresh_shell_env(tmp_path) -> dict:
    """A new login's environment: no virtual environment active, no .venv/bin on PATH."""
    return {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": str(tmp_path), "LANG": "C.UTF-8"}


@pytest.mark.skipif(not (ROOT / ".venv" / "bin" / "weldcpp").exists(),
                    reason="no .venv in this clone (scripts/setup.sh makes it)")
def test_the_launcher_runs_weldcpp_from_a_fresh_shell(tmp_path):
    env = _fresh_shell_env(tmp_path)
    assert shutil.which("weldcpp", path=env["PATH"]) is None  # the README's bare command would fail
    out = subprocess.run([str(LAUNCHER), "robots"], check=False, cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    # The bundled robots, named as urdf/ holds them.
    for name in ("puma_like", "ur_like", "wrist_offset"):
        assert (ROOT / "urdf" / f"{name}.urdf").exists() and name in out.stdout


def test_without_a_venv_the_launcher_says_to_run_setup_in_one_line(tmp_path):
    clone = tmp_path / "clone"
    (clone / "scripts").mkdir(parents=True)
    shutil.copy2(LAUNCHER, clone / "scripts" / "weldcpp")
    out = subprocess.run([str(clone / "scripts" / "weldcpp"), "robots"], check=False, cwd=tmp_path,
                         env=_fresh_shell_env(tmp_path), capture_output=True, text=True, timeout=30)
    assert out.returncode == 127 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and "scripts/setup.sh" in out.stderr, out.stderr
