"""Issue 16, the command line: every user error is one line on stderr and exit code 2,
`show --out DIR` writes into DIR, empty --out and empty lists are errors, result files
respect the umask, --jobs is capped at the cores. Oracles: the argument given (named in
the message), 0666 / 0777 less the umask, os.sched_getaffinity for the cores."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys

import pytest
from cli_run import run_cli
from weldcpp import atomic, results_dir, workers


def one_line_error(argv, capsys, *expected):
    code, _, err = run_cli(argv, capsys)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("weldcpp"), err
    assert "Traceback" not in err
    for text in expected:
        assert text in err, err
    return err


CHEAP = ["case1", "--robots", "ur_like", "--cameras", "front", "--no-relaxed", "--no-plots", "--quiet",
         "--spin-step-deg", "30"]


@pytest.mark.parametrize("value, expected", [
    ("0", "spin_step_deg: expected a step in [0.5, 180] degrees, got 0.0"),
    ("inf", "argument --spin-step-deg: expected a finite number, got 'inf'"),
    ("nan", "argument --spin-step-deg: expected a finite number, got 'nan'"),
    ("1e999", "argument --spin-step-deg: expected a finite number, got '1e999'"),
    ("ten", "argument --spin-step-deg: expected a number, got 'ten'"),
    ("1e-9", "spin_step_deg: expected a step in [0.5, 180] degrees, got 1e-09"),
    ("720", "spin_step_deg: expected a step in [0.5, 180] degrees, got 720.0"),
])
def test_bad_spin_steps(tmp_path, capsys, value, expected):
    one_line_error(["study", *CHEAP, "--out", str(tmp_path / "out"), "--spin-step-deg", value], capsys, expected)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("value, expected", [("0", "expected at least 1, got 0"), ("-3", "expected at least 1"),
                                             ("two", "expected a whole number, got 'two'"), ("2.5", "'2.5'")])
def test_bad_jobs(tmp_path, capsys, value, expected):
    one_line_error(["study", *CHEAP, "--out", str(tmp_path / "out"), "--jobs", value], capsys, "--jobs", expected)


@pytest.mark.parametrize("flag", ["--robots", "--bases", "--seams", "--cameras"])
def test_an_empty_list_is_an_error(tmp_path, capsys, flag):
    argv = ["study", "case1", "--out", str(tmp_path / "out"), flag, ","]
    one_line_error(argv, capsys, f"{flag}: expected at least one name, got ','")
    one_line_error(["study", "case1", "--out", str(tmp_path / "out"), flag, " , ,"], capsys, flag)


def test_out_empty_a_file_a_foreign_folder_or_unwritable(tmp_path, capsys):
    one_line_error(["study", *CHEAP, "--out", ""], capsys, "--out: expected a folder name, got an empty string")
    a_file = tmp_path / "results.txt"
    a_file.write_text("mine")
    one_line_error(["study", *CHEAP, "--out", str(a_file)], capsys, f"--out {a_file}: exists and is not a folder")
    assert a_file.read_text() == "mine"
    mine = tmp_path / "notes"
    mine.mkdir()
    (mine / "thesis.tex").write_text("mine")
    one_line_error(["study", *CHEAP, "--out", str(mine)], capsys, "holds files that are not weldcpp results (thesis.tex)")
    assert (mine / "thesis.tex").read_text() == "mine"
    one_line_error(["study", *CHEAP, "--out", str(a_file / "sub")], capsys, f"--out {a_file / 'sub'}")
    # A folder that cannot be written: /proc refuses even root (chmod does not).
    one_line_error(["study", *CHEAP, "--out", "/proc/weldcpp-results"], capsys, "--out /proc/weldcpp-results")
    if os.geteuid() != 0:
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        one_line_error(["study", *CHEAP, "--out", str(locked / "out")], capsys, "Permission denied")
    one_line_error(["study", *CHEAP, "--out", "."], capsys, "is the current folder or holds it")


def test_other_commands_bad_numbers_are_one_line(capsys):
    one_line_error(["place", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1", "--span-m", "inf"], capsys,
                   "argument --span-m: expected a finite number, got 'inf'")
    one_line_error(["place", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1", "--grid-step", "nan"], capsys,
                   "argument --grid-step")
    one_line_error(["study", "--no-such-flag"], capsys, "unrecognized arguments: --no-such-flag")
    one_line_error(["show"], capsys, "the following arguments are required: CASE")


def test_a_bad_case_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("id: x\ntitle: t\nscene: {}\nbases: {}\nseams: {}\ncriterion: {number: 1, name: nope}\n")
    err = one_line_error(["study", str(bad), "--out", str(tmp_path / "out")], capsys, str(bad), "scene", "criterion.name")
    assert "; " in err  # the CaseError's lines, joined
    one_line_error(["show", str(bad)], capsys, str(bad), "(bundled cases: case1")


# --- show --out ----------------------------------------------------------------------------

def is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_show_out_a_folder_writes_into_it(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pics").mkdir()
    code, out, _ = run_cli(["show", "case1", "--out", "pics"], capsys)
    assert code == 0 and is_png(tmp_path / "pics" / "case1.png") and out.strip() == os.path.join("pics", "case1.png")
    code, _, _ = run_cli(["show", "case1", "--out", "sub"], capsys)  # issue 16: wrote sub.png
    assert code == 0 and is_png(tmp_path / "sub" / "case1.png") and not (tmp_path / "sub.png").exists()
    code, _, _ = run_cli(["show", "case1", "--out", "new/"], capsys)
    assert code == 0 and is_png(tmp_path / "new" / "case1.png")
    code, _, _ = run_cli(["show", "case1", "--out", "picture.svg"], capsys)
    assert code == 0 and (tmp_path / "picture.svg").read_text().lstrip().startswith("<?xml")
    one_line_error(["show", "case1", "--out", "picture.nope"], capsys, "unknown picture format '.nope'")
    one_line_error(["show", "case1", "--out", ""], capsys, "--out: expected a file or folder name")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new", "pics", "picture.svg", "sub"]  # nothing else


# --- file modes ----------------------------------------------------------------------------

@pytest.mark.parametrize("mask", [0o022, 0o027, 0o077])
def test_atomic_files_and_the_staged_folder_respect_the_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        assert atomic.current_umask() == mask
        f = atomic.write_text(tmp_path / "f.txt", "x")
        with results_dir.staged_results(tmp_path / "out") as tmp:
            atomic.write_text(tmp / "study.json", "{}")
    finally:
        os.umask(old)
    assert stat.S_IMODE(f.stat().st_mode) == 0o666 & ~mask
    assert stat.S_IMODE((tmp_path / "out").stat().st_mode) == 0o777 & ~mask
    assert stat.S_IMODE((tmp_path / "out" / "study.json").stat().st_mode) == 0o666 & ~mask


def test_a_study_respects_the_umask_and_caps_its_jobs(tmp_path):
    """One cheap study end to end, umask 027 and --jobs 1000: modes 0640 / 0750, and the
    workers capped at the cores this process may use, with a note."""
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "weldcpp.cli", "study", *CHEAP, "--out", str(out), "--jobs", "1000"],
                       capture_output=True, text=True, timeout=600, check=False,
                       preexec_fn=lambda: os.umask(0o027))
    assert p.returncode == 0, p.stderr
    n = len(os.sched_getaffinity(0))
    assert f"weldcpp study: --jobs 1000 capped at {n}, the cores available (--force-jobs to start 1000 workers)" \
        in p.stderr
    assert f"(--jobs {n})" in p.stdout
    files = [x for x in out.rglob("*")]
    assert any(x.name == "study.json" for x in files) and json.loads((out / "study.json").read_text())["records"]
    for x in [out, *files]:
        assert stat.S_IMODE(x.stat().st_mode) == (0o750 if x.is_dir() else 0o640), x


def test_cap_jobs():
    n = len(os.sched_getaffinity(0))
    assert workers.cores() == n
    assert workers.cap_jobs(n) == (n, None)
    assert workers.cap_jobs(n + 1)[0] == n and "capped" in workers.cap_jobs(n + 1)[1]
    assert workers.cap_jobs(1000, force=True) == (1000, None)


# --- place: the grid and the workers ---------------------------------------------------------

PLACE = ["place", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1", "--quiet"]


@pytest.mark.parametrize("span, step, side", [("0.2", "1e-9", "400,000,001"), ("0.2", "1e-6", "400,001"),
                                              ("100", "0.001", "200,001"), ("1e300", "1e-300", "more than 1e15")])
def test_place_grid_too_fine_is_one_line_before_any_allocation(tmp_path, span, step, side):
    # Was: --grid-step 1e-9 killed for want of memory; 1e-6 and --span-m 100 --grid-step
    # 0.001 a MemoryError traceback. The child's memory is capped (1 GiB), so an allocation
    # of the grid fails there instead of taking the machine.
    from forked import run_forked

    out = tmp_path / "out"
    got = run_forked(run_cli, [*PLACE, "--out", str(out), "--span-m", span, "--grid-step", step],
                     limit_s=120, memory_bytes=1 << 30)
    assert got.kind == "returned", got
    code, _, err = got.value
    assert code == 2, err
    assert err == (f"weldcpp place: --span-m {float(span):g} and --grid-step {float(step):g} give {side} x "
                   f"{side.removeprefix('more than ')} placements, above the limit of 100,000; use a larger "
                   f"--grid-step or a smaller --span-m\n")
    assert not out.exists()


def test_place_grid_at_the_limit_is_allowed():
    from weldcpp.placement.neighbourhood import MAX_GRID_CELLS, axes

    assert MAX_GRID_CELLS == 100_000
    u, v = axes("plane", 1.57, 0.01)  # 315 x 315 = 99,225 placements
    assert len(u) == len(v) == 315
    with pytest.raises(ValueError, match=r"^--span-m 1.58 and --grid-step 0.01 give 317 x 317 placements"):
        axes("tube", 1.58, 0.01)  # 100,489


@pytest.mark.parametrize("force", [False, True])
def test_place_jobs_are_capped_at_the_cores(tmp_path, capsys, monkeypatch, force):
    # Was: place --jobs N went uncapped to a Dask LocalCluster of N processes. The cluster
    # is not started here: the client is replaced by one that records the worker count.
    from weldcpp import execution

    started = []

    def record(jobs, scheduler, timeout=None):  # execution.client_for's signature (issue 30: the timeout)
        started.append(jobs)
        raise execution.ExecutionError("no cluster in this test")
    monkeypatch.setattr(execution, "client_for", record)
    n = len(os.sched_getaffinity(0))
    argv = [*PLACE, "--out", str(tmp_path / "out"), "--span-m", "0", "--jobs", "1000"]
    code, _, err = run_cli(argv + ["--force-jobs"] * force, capsys)
    assert code == 2 and started == [1000 if force else n], err
    note = f"weldcpp place: --jobs 1000 capped at {n}, the cores available (--force-jobs to start 1000 workers)"
    assert (note in err) is not force, err


# --- place and show: --out -------------------------------------------------------------------

def test_place_out_empty_a_file_or_unwritable_is_one_line(tmp_path, capsys, monkeypatch):
    # Was: --out "" wrote into the current folder; --out FILE, FILE/sub and /proc/x were
    # one line but exit 1 ("afile: File exists"), not naming --out.
    monkeypatch.chdir(tmp_path)
    argv = [*PLACE, "--span-m", "0", "--jobs", "0", "--out"]
    one_line_error([*argv, ""], capsys, "weldcpp place: --out: expected a folder name, got an empty string")
    (tmp_path / "afile").write_text("mine")
    one_line_error([*argv, "afile"], capsys, f"--out {tmp_path / 'afile'}: exists and is not a folder")
    one_line_error([*argv, "afile/sub"], capsys, "weldcpp place: --out afile/sub: cannot create")
    one_line_error([*argv, "/proc/weldcpp-placement"], capsys, "weldcpp place: --out /proc/weldcpp-placement: cannot "
                                                               "write in /proc")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"] and (tmp_path / "afile").read_text() == "mine"


def test_show_out_unwritable_is_exit_2_and_a_write_fault_exit_1(tmp_path, capsys):
    # Was: show --out /proc/x.png exit 1, as if the disk had failed.
    one_line_error(["show", "case1", "--out", "/proc/x.png"], capsys,
                   "weldcpp show: --out /proc/x.png: cannot write (No such file or directory)")
    # A write the kernel refuses (RLIMIT_FSIZE: EFBIG, like a full disk) stays a fault, exit 1.
    import resource

    out = tmp_path / "case1.png"
    p = subprocess.run([sys.executable, "-m", "weldcpp.cli", "show", "case1", "--out", str(out)], capture_output=True,
                       text=True, timeout=300, check=False,
                       preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096)))
    assert p.returncode == 1, p.stderr
    assert p.stderr == f"weldcpp show: --out {out}: cannot write (File too large)\n"
    assert list(tmp_path.iterdir()) == []  # no half-written picture


# --- every command: a bad case file and an unwritable output, on one line ------------------------

def bad_case(tmp_path):
    """A case file with two errors: the CaseError has one line per error."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("id: x\ntitle: t\nscene: {}\nbases: {}\nseams: {}\ncriterion: {number: 1, name: nope}\n")
    return bad


RUN = ["--robot", "ur_like", "--base", "A"]


@pytest.mark.parametrize("command, extra", [
    ("study", ["--out", "{tmp}/out"]), ("check", RUN), ("export", [*RUN, "--seam", "1", "--out", "{tmp}/t.csv"]),
    ("place", [*RUN, "--out", "{tmp}/p"]), ("view", ["--export", "{tmp}/v.html"]), ("show", ["--out", "{tmp}/s.png"]),
])
def test_a_multi_line_case_error_is_one_line_in_every_command(tmp_path, capsys, command, extra):
    # Was: check, export and place printed the CaseError's 5 lines; view only its first
    # ("invalid case file:"), without the fields.
    bad = bad_case(tmp_path)
    err = one_line_error([command, str(bad), *(x.format(tmp=tmp_path) for x in extra)], capsys,
                         f"weldcpp {command}: ", str(bad), "scene", "criterion.name")
    assert "; " in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]  # nothing written


@pytest.mark.parametrize("argv, option", [
    (["export", "case1", *RUN, "--seam", "1", "--out", "/proc/weldcpp.csv"], "--out /proc/weldcpp.csv"),
    (["export", "case1", *RUN, "--seam", "1", "--out", "{tmp}/t.csv", "--controller-files", "/proc/weldcpp"],
     "--controller-files /proc/weldcpp"),
    (["view", "case1", "--export", "/proc/weldcpp.html"], "--export /proc/weldcpp.html"),
])
def test_an_unwritable_output_names_the_option_not_the_temporary_file(tmp_path, capsys, argv, option):
    # Was: "cannot write /proc/.weldcpp.csv.k2j3.tmp.csv: ..." (the hidden temporary file).
    err = one_line_error([x.format(tmp=tmp_path) for x in argv], capsys, f": {option}: cannot write (")
    assert ".tmp" not in err
