"""Parallel runs started from a plain script, without ``if __name__ == "__main__":`` (issue 28).

Dask's workers are spawned: each one imports the script again as ``__mp_main__``, which
ran the study again in every worker (three times on two workers) or ended in about 100
lines of "Nanny failed to start". Now a call that would start such workers from the
script's top level fails before any process starts, in one line naming the guard; the
study's own pool forks (no import of the script), so it runs once.

The oracle is the script itself: it prints START at its top, once per process that
executes it, so the number of STARTs counts the processes that ran it."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

GUARD = 'if __name__ == "__main__":'


def _run(tmp_path, body: str, timeout: float = 120) -> subprocess.CompletedProcess:
    script = tmp_path / "plain_script.py"
    script.write_text("print('START', flush=True)\n" + textwrap.dedent(body))
    return subprocess.run([sys.executable, str(script)], check=False, cwd=tmp_path, capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, "WELDCPP_CACHE": str(tmp_path / "cache")})


def _fails_at_once_naming_the_guard(out: subprocess.CompletedProcess) -> None:
    assert out.returncode == 1, out.stderr[-3000:]
    assert out.stdout.count("START") == 1, out.stdout  # no worker ran the script again
    lines = out.stderr.strip().splitlines()
    assert len(lines) <= 2, out.stderr[-3000:]
    assert GUARD in out.stderr and "plain_script.py" in out.stderr, out.stderr


def test_a_sweep_on_two_workers_from_a_plain_script_fails_at_once(tmp_path):
    out = _run(tmp_path, """
        import weldcpp.cases
        from weldcpp.placement.sweep import sweep
        case1 = [c for c in weldcpp.cases.bundled() if "case1" in str(c)][0]
        sweep(case1, "A", ["puma_like", "ur_like"], cameras=("front",), span_m=0.05, jobs=2)
        print("DONE")
    """)
    _fails_at_once_naming_the_guard(out)
    assert "DONE" not in out.stdout


def test_a_sensitivity_run_on_two_workers_from_a_plain_script_fails_at_once(tmp_path):
    out = _run(tmp_path, """
        import weldcpp.sensitivity as sensitivity
        p = sensitivity.plan(["case1"], ["puma_like", "ur_like"], method="oat")
        sensitivity.run(p, jobs=2)
        print("DONE")
    """)
    _fails_at_once_naming_the_guard(out)


def test_a_call_inside_a_function_called_from_the_top_level_is_caught_too(tmp_path):
    out = _run(tmp_path, """
        def main():
            from weldcpp.execution import client_for
            client_for(2)
        main()
    """)
    _fails_at_once_naming_the_guard(out)


def test_the_same_sweep_under_the_guard_runs_once(tmp_path):
    out = _run(tmp_path, """
        def main():
            import weldcpp.cases
            from weldcpp.placement.sweep import sweep
            case1 = [c for c in weldcpp.cases.bundled() if "case1" in str(c)][0]
            s = sweep(case1, "A", ["ur_like"], cameras=("front",), span_m=0.05, jobs=2)
            print("DONE", s.robots["ur_like"].values.size)
        if __name__ == "__main__":
            main()
    """, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    # Each spawned worker imports the script (its top-level print says so), but the
    # guarded sweep runs once.
    assert out.stdout.count("DONE 9") == 1, out.stdout


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the study's pool forks on Linux only")
def test_the_study_on_two_workers_from_a_plain_script_runs_once(tmp_path):
    out = _run(tmp_path, """
        import weldcpp.study
        s = weldcpp.study.run_study(["case1"], robots=["ur_like"], bases=["A"], cameras=["front"], jobs=2,
                                    relaxed=False)
        print("DONE", len(s.records))
    """)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.count("START") == 1 and "DONE" in out.stdout, out.stdout
