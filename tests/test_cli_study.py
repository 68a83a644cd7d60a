"""`weldcpp study` and `weldcpp check` end to end on the bundled cases, reduced to cases 1
and 4 (a single-seam criterion and the quarters): files written and complete, tables equal
to study.json, two runs identical, --jobs 2 equal to --jobs 1, interruptions leave no
partial file, bad arguments give one line and exit code 2."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
import weldcpp
from weldcpp import cli

CASES = ["case1", "case4"]
PAPER = ("puma_like", "ur_like", "wrist_offset")  # the default robots: the paper's three morphologies
RECORD_FIELDS = {"case", "robot", "base", "seam", "camera", "posture", "feasible", "criterion", "criterion_value",
                 "qd_mean_pct", "tau_mean_pct", "qd_max_pct", "qd_max_joint", "tau_max_pct", "tau_max_joint",
                 "first_failure"}
SUMMARY_FIELDS = {"case", "robot", "best_base", "best_posture", "criterion_value", "similar", "relative_pct"}


def weldcpp_cmd(*args):
    return [sys.executable, "-m", "weldcpp.cli", *args]


def run_study(out, *args):
    # A coarse free spin (30 deg candidates) keeps the runs short; the rules are the same.
    p = subprocess.run(weldcpp_cmd("study", *CASES, "--out", str(out), "--quiet", "--spin-step-deg", "30", *args),
                       check=False,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return p


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("study")
    out1, out2, out3 = base / "jobs1", base / "jobs2", base / "again"
    p1 = run_study(out1, "--jobs", "1")
    run_study(out2, "--jobs", "2", "--force-jobs")  # two workers even where --jobs is capped at 1
    run_study(out3, "--jobs", "1", "--no-plots")
    return {"jobs1": out1, "jobs2": out2, "again": out3, "stdout": p1.stdout}


def load(out):
    return json.loads((out / "study.json").read_text())


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_files_are_written_and_hold_the_fields(runs):
    out = runs["jobs1"]
    data = load(out)
    assert set(data) >= {"settings", "records", "runs", "summary"}
    assert data["records"] and all(RECORD_FIELDS <= set(r) for r in data["records"])
    for r in data["records"]:
        f = r["first_failure"]
        assert (f is None) == r["feasible"]
        if f is not None:
            assert set(f) == {"rule", "what", "joint", "pair", "s_m"} and f["rule"] in weldcpp.evaluation.RULES
            assert (f["joint"] is not None) == (f["rule"] in ("speed", "torque"))
            assert f["joint"] is None or 1 <= f["joint"] <= 6
            assert f["pair"] is None or (f["rule"] == "collision" and len(f["pair"]) == 2)
        for j in ("qd_max_joint", "tau_max_joint"):
            assert r[j] is None or 1 <= r[j] <= 6
    assert {(s["case"], s["robot"]) for s in data["summary"]} == {(c, r) for c in CASES for r in PAPER}
    assert all(SUMMARY_FIELDS <= set(s) for s in data["summary"])
    md = (out / "study.md").read_text()
    for heading in ("## case1", "## case4", "Relative performance", "quarters feasible from one base"):
        assert heading in md
    # One joint-profile plot per (case, robot, base, seam) that has a posture, one case
    # picture per (case, robot) and the comparison of the robots; each a complete PNG.
    with_posture = {(r["case"], r["robot"], r["base"], r["seam"]) for r in data["records"]}
    pngs = sorted((out / "plots").glob("*.png"))
    assert {p.name for p in pngs} == ({f"{c}_{r}_{b}_seam{s}.png" for c, r, b, s in with_posture}
                                      | {f"{c}_{r}_bases.png" for c in CASES for r in PAPER} | {"comparison.png"})
    for p in pngs[:3] + pngs[-3:]:
        assert matplotlib.image.imread(p).shape[2] in (3, 4)
    assert "relative_pct" in runs["stdout"] and "total time" in runs["stdout"]


def test_tables_agree_with_study_json(runs):
    out = runs["jobs1"]
    data = load(out)
    best = {(r["case"], r["robot"], r["base"], r["seam"], r["camera"]): r for r in data["records"] if r["best"]}
    run_of = {(r["case"], r["robot"], r["base"], r["seam"], r["camera"]): r for r in data["runs"]}
    n = 0
    for csv_file in (out / "tables").glob("case*_*_*.csv"):
        case, rest = csv_file.stem.split("_", 1)
        if rest in ("quarters", "postures"):
            continue
        robot, base = rest.rsplit("_", 1)
        for row in read_csv(csv_file):
            key = (case, robot, base, row["seam"], row["camera"])
            assert float(row["criterion_value"]) == run_of[key]["value"]
            assert int(row["similar"]) == run_of[key]["similar"]
            b = best.get(key)
            assert row["best_posture"] == (b["posture"] if b else "")
            if b:
                assert float(row["tau_mean_pct"]) == b["tau_mean_pct"]
                assert int(row["qd_max_joint"]) == b["qd_max_joint"]
                assert (row["first_failure"] != "") == (b["first_failure"] is not None)
            n += 1
    assert n == len(data["runs"])
    # Case 4's quarters, counted here from the records (camera kept: front or behind).
    for row in read_csv(out / "tables" / "case4_quarters.csv"):
        recs = [r for r in data["records"] if r["case"] == "case4" and r["robot"] == row["robot"]
                and r["base"] == row["base"] and r["feasible"]]
        assert float(row["quarters_camera_kept"]) == len({r["seam"] for r in recs if r["camera"] != "free"})
        assert float(row["quarters_free"]) == len({r["seam"] for r in recs})
    # The relative-performance table, recomputed from the summary's values: each robot
    # against the reference (the PUMA-like arm).
    summary = {(s["case"], s["robot"]): s for s in data["summary"]}
    rows = read_csv(out / "tables" / "relative.csv")
    assert sorted((r["case"], r["robot"]) for r in rows) == sorted(summary)
    md = (out / "study.md").read_text()
    for r in rows:
        p, u = summary[r["case"], "puma_like"]["criterion_value"], summary[r["case"], r["robot"]]["criterion_value"]
        assert float(r["value"]) == u
        if p == 0:
            assert r["relative_pct"] == ""
        else:
            assert float(r["relative_pct"]) == pytest.approx(100 * (u / p - 1), abs=1e-5)
            # The Markdown shows the same number.
            assert f"| {r['case']} |" in md and f"{float(r['relative_pct']):+.1f}" in md
    # The ranking table: one row per case, the winner the robot of the largest value.
    for r in read_csv(out / "tables" / "ranking.csv"):
        values = {rb: summary[r["case"], rb]["criterion_value"] for rb in PAPER}
        top = max(values.values())
        assert r["winner"].split(", ") == sorted(rb for rb, v in values.items() if v == top) or top == 0


def test_two_runs_and_jobs_2_give_identical_results(runs):
    one = (runs["jobs1"] / "study.json").read_bytes()
    assert (runs["jobs2"] / "study.json").read_bytes() == one
    assert (runs["again"] / "study.json").read_bytes() == one
    for f in (runs["jobs1"] / "tables").glob("*.csv"):
        assert (runs["jobs2"] / "tables" / f.name).read_text() == f.read_text()
    assert (runs["jobs2"] / "study.md").read_text() == (runs["jobs1"] / "study.md").read_text()
    assert sorted(p.name for p in (runs["jobs2"] / "plots").iterdir()) == \
        sorted(p.name for p in (runs["jobs1"] / "plots").iterdir())
    # --jobs 2 draws the plots in the evaluations' workers while the closest-parameter
    # search runs (weldcpp.report.Plotting), on shared figures: the same pictures.
    for png in (runs["jobs1"] / "plots").iterdir():
        assert np.array_equal(matplotlib.image.imread(png), matplotlib.image.imread(runs["jobs2"] / "plots" / png.name))


def leftovers(out: Path):
    return [p for p in out.rglob("*") if p.name.startswith(".") or ".tmp" in p.name]


def test_a_failed_write_leaves_the_previous_file(tmp_path, monkeypatch):
    from weldcpp import atomic, report, study

    s = study.run_study(["case1"], robots=["ur_like"], cameras=["front"])
    report.write_report(s, tmp_path, plots=False)
    before = (tmp_path / "study.json").read_bytes()
    s.settings["spin_step_deg"] = 5.0  # a different content, whose write fails halfway

    def broken_fsync(fd):
        raise OSError("disk full")
    monkeypatch.setattr(atomic.os, "fsync", broken_fsync)
    with pytest.raises(OSError):
        report.write_report(s, tmp_path, plots=False)
    assert (tmp_path / "study.json").read_bytes() == before
    assert leftovers(tmp_path) == []
    # Without a previous file, none is left at all.
    fresh = tmp_path / "fresh"
    with pytest.raises(OSError):
        report.write_report(s, fresh, plots=False)
    assert not (fresh / "study.json").exists() and leftovers(fresh) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL])
def test_an_interrupted_run_leaves_no_partial_file(tmp_path, sig):
    # The study writes into a staging folder beside --out (weldcpp.results_dir) and swaps it
    # in at the end: interrupted while plotting, --out does not appear at all.
    out = tmp_path / "out"
    p = subprocess.Popen(weldcpp_cmd("study", "case3", "--out", str(out), "--quiet"), stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and len(list(tmp_path.glob(".out.staging-*/plots/*.png"))) < 3:
        time.sleep(0.05)
    staged = list(tmp_path.glob(".out.staging-*/plots/[!.]*.png"))
    assert staged
    p.send_signal(sig)
    p.communicate(timeout=60)
    assert p.returncode != 0
    assert not out.exists()  # nothing of the unfinished study under --out
    if sig == signal.SIGINT:  # a clean interruption also removes its staging folder and lock
        assert list(tmp_path.iterdir()) == []
    else:
        for png in tmp_path.glob(".out.staging-*/plots/[!.]*.png"):  # each file with its final name whole
            assert matplotlib.image.imread(png).ndim == 3


@pytest.mark.parametrize("argv, name", [
    (["study", "case9"], "case9"),
    (["study", "case1", "--robots", "scara"], "scara"),
    (["study", "case1", "--bases", "Z"], "'Z'"),
    (["study", "case1", "--seams", "9"], "'9'"),
    (["study", "case1", "--cameras", "above"], "above"),
    (["check", "case9", "--robot", "ur_like", "--base", "A"], "case9"),
    (["check", "case1", "--robot", "scara", "--base", "A"], "scara"),
    (["check", "case1", "--robot", "ur_like", "--base", "Z"], "'Z'"),
    (["check", "case1", "--robot", "ur_like", "--base", "A", "--seam", "9"], "'9'"),
])
def test_bad_arguments_give_one_line_and_exit_2(argv, name, capsys, tmp_path):
    assert cli.main([*argv, "--out", str(tmp_path)] if argv[0] == "study" else argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and name in err and "unknown" in err
    assert not (tmp_path / "study.json").exists()


def test_check_prints_the_verdict_and_the_first_failure(capsys):
    assert cli.main(["check", "case3", "--robot", "ur_like", "--base", "C", "--seam", "1.2"]) == 0
    text = capsys.readouterr().out.splitlines()
    res = weldcpp.evaluate("case3", "ur_like", "C", "1.2", "front")
    assert len(text) == 1 + len(res.postures)
    for p, line in zip(res.postures, text[1:]):
        assert line.split()[0] == p.label
        assert ("FEASIBLE" in line) == p.feasible
        if not p.feasible:  # the reason: rule, what, and where (arc length of the sample)
            f = p.first_failure
            assert f"{f.rule} ({f.what}) at s = {res.path.s[f.sample]:.3f} m" in line


def test_check_json_holds_the_records(capsys):
    # Exit 1: no posture of this run is feasible (as check_seam; test_case_checks).
    assert cli.main(["check", "case1", "--robot", "puma_like", "--base", "A", "--camera", "behind", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert len(data) == 1 and data[0]["run"]["seam"] == "1"
    res = weldcpp.evaluate("case1", "puma_like", "A", "1", "behind")
    assert [r["posture"] for r in data[0]["postures"]] == [p.label for p in res.postures]
    assert all(RECORD_FIELDS <= set(r) for r in data[0]["postures"])
    assert data[0]["run"]["value"] == pytest.approx(res.criterion.value, abs=1e-6)


def test_main_sh_runs_the_study():
    script = (Path(__file__).resolve().parents[1] / "scripts" / "main.sh").read_text()
    assert "weldcpp study" in script
    assert os.access(Path(__file__).resolve().parents[1] / "scripts" / "main.sh", os.R_OK)


def test_one_robot_says_there_is_nothing_to_compare(tmp_path, capsys):
    # Issue 28: `study --robots ur_like` printed a relative table of ur_like against itself
    # (+0.0 %) and said nothing.
    assert cli.main(["study", "case1", "--robots", "ur_like", "--cameras", "front", "--no-plots", "--no-relaxed",
                     "--quiet", "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "Relative performance" not in out
    assert (f"one robot (ur_like): no relative performance to show (compare two or more with --robots); its "
            f"criterion values are in {tmp_path / 'out'}/study.md") in out.splitlines()
