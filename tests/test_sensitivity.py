"""weldcpp sensitivity end to end (issue 27, spec/uncertainty.md "The analysis") on a
synthetic case whose criterion is known in closed form (tests/data/sensitivity_synthetic.yaml:
an upward seam from z = a to z = b that the UR-like arm welds whole, so h = (b - a) / L_arm):
the study's own pipeline evaluates every point, and the answers are checked against the
formula; a run killed with SIGKILL and resumed gives the same sensitivity.json."""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from weldcpp import sensitivity

CASE = Path(__file__).parent / "data" / "sensitivity_synthetic.yaml"
L_ARM = 0.735  # the UR-like arm's (urdf/ur_like.urdf <weldcpp l_arm>)
PARAMS = ["seam_start_m", "seam_end_m"]


def height(p: dict) -> float:
    return (p["seam_end_m"] - p["seam_start_m"]) / L_ARM


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("WELDCPP_CACHE", str(tmp_path / "cache"))


def test_one_at_a_time_gives_the_closed_form_criterion_at_every_value():
    s = sensitivity.run(sensitivity.plan([str(CASE)], ["ur_like"], PARAMS, "oat"), jobs=0)
    (e,) = s.cases
    assert e["nominal"]["values"]["ur_like"] == pytest.approx(height({"seam_start_m": 0.3, "seam_end_m": 0.7}),
                                                               abs=2e-6)
    for row in e["oat"]:
        for x, value in zip(row["values"], row["criterion"]["ur_like"]):
            point = {"seam_start_m": 0.3, "seam_end_m": 0.7, row["parameter"]: x}
            assert value == pytest.approx(height(point), abs=2e-6), (row["parameter"], x)
    assert e["share"]["ur_like"] == 1.0 and e["flip"] is None  # alone, it always wins


def test_sobol_first_order_indices_match_the_analytic_ones():
    """h = (b - a) / L with a uniform on a 0.1 m range and b on a 0.2 m range:
    S_a = 0.1^2 / (0.1^2 + 0.2^2) = 0.2, S_b = 0.8 (an additive function: the total orders
    equal them)."""
    s = sensitivity.run(sensitivity.plan([str(CASE)], ["ur_like"], PARAMS, "sobol", samples=64), jobs=0)
    idx = s.cases[0]["sobol"]["criterion:ur_like"]
    assert idx["seam_start_m"]["S1"] == pytest.approx(0.2, abs=0.05)
    assert idx["seam_end_m"]["S1"] == pytest.approx(0.8, abs=0.05)
    assert idx["seam_end_m"]["ST"] == pytest.approx(0.8, abs=0.05)


def _cli(out: Path, *extra) -> list[str]:
    return [sys.executable, "-m", "weldcpp.cli", "sensitivity", str(CASE), "--robots", "ur_like", "--parameters",
            *PARAMS, "link_radius_scale", "--jobs", "0", "--quiet", "--no-plots", "--out", str(out), *extra]


def _rows(store: Path) -> int:
    try:
        with sqlite3.connect(store) as db:
            return db.execute("SELECT COUNT(*) FROM results").fetchone()[0]
    except sqlite3.Error:
        return 0


def test_a_run_killed_and_resumed_gives_the_same_sensitivity_json(tmp_path):
    env = {**os.environ, "WELDCPP_CACHE": str(tmp_path / "cache")}
    whole = tmp_path / "whole"
    subprocess.run(_cli(whole), check=True, env=env, capture_output=True, timeout=600)
    killed = tmp_path / "killed"
    proc = subprocess.Popen(_cli(killed), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    store = killed / "sensitivity_results.sqlite"
    deadline = time.monotonic() + 300
    while _rows(store) < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done_before = _rows(store)
    # The nominal and 3 parameters x 5 values, less the values that are the nominal's.
    total = len(sensitivity.plan([str(CASE)], ["ur_like"], [*PARAMS, "link_radius_scale"], "oat").tasks)
    assert 3 <= done_before < total
    assert not (killed / "sensitivity.json").exists()
    res = subprocess.run(_cli(killed), check=True, env=env, capture_output=True, text=True, timeout=600)
    assert f"{done_before} from the store" in res.stdout
    assert (killed / "sensitivity.json").read_bytes() == (whole / "sensitivity.json").read_bytes()
    data = json.loads((whole / "sensitivity.json").read_text())
    assert data["settings"]["parameters"] == sorted([*PARAMS, "link_radius_scale"])


@pytest.mark.parametrize(("args", "message"), [
    (["--parameters", "rib_width"], "unknown parameter 'rib_width'; parameters of the selected cases:"),
    (["--method", "sobol", "--samples", "10"], "power of 2"),
    (["--robots", "nobody"], "unknown robot 'nobody'"),
])
def test_bad_arguments_are_one_line_and_exit_2(tmp_path, args, message):
    cmd = [sys.executable, "-m", "weldcpp.cli", "sensitivity", str(CASE), "--jobs", "0", "--out",
           str(tmp_path / "out"), *args]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    assert res.returncode == 2
    assert message in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_study_sensitivity_section_agrees_with_the_study(tmp_path):
    """`weldcpp study --sensitivity oat`: the analysis's nominal value is the study's own
    compared criterion (the same pipeline, run again per point), the comparison gains the
    winners at nominal, their share and the first flip, and study.md and study.html the
    section."""
    out = tmp_path / "study"
    env = {**os.environ, "WELDCPP_CACHE": str(tmp_path / "cache")}
    subprocess.run([sys.executable, "-m", "weldcpp.cli", "study", str(CASE), "--robots", "ur_like", "--jobs", "1",
                    "--sensitivity", "oat", "--no-plots", "--quiet", "--out", str(out)],
                   check=True, env=env, capture_output=True, timeout=600)
    data = json.loads((out / "study.json").read_text())
    (row,) = data["summary"]
    (entry,) = data["sensitivity"]["cases"]
    assert entry["nominal"]["values"]["ur_like"] == row["criterion_value"]
    assert row["criterion_value"] == pytest.approx((0.7 - 0.3) / L_ARM, abs=2e-6)
    (comparison,) = data["comparison"]
    assert comparison["winner_at_nominal"] == ["ur_like"] and comparison["winner_share"] == 1.0
    assert {p["name"] for p in entry["parameters"]} == {*PARAMS, "link_radius_scale", "torch_radius_scale",
                                                        "camera_offset_m", "payload_mass_scale"}
    assert "## What each verdict depends on" in (out / "study.md").read_text()
    assert '<section id="sensitivity">' in (out / "study.html").read_text()
    assert (out / "sensitivity_results.sqlite").is_file()
