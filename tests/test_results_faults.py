"""Issue 16, faults: SIGINT and SIGTERM during `study` (and `place`) stop every worker and
leave --out as it was; a killed study's workers die with it; a full disk gives one clear
line and no corrupt or partial file; two studies on one --out never mix. The "earlier
run" in --out is a marker folder written here, so "as it was" is checked byte for byte.
Limits on waiting guard against hangs; no test asserts on speed."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cli_run import run_cli
from forked import run_forked
from weldcpp import atomic, results_dir
from weldcpp.result_store import FILENAME, ResultStore

CHEAP = ["case1", "--robots", "ur_like", "--cameras", "front", "--no-relaxed", "--no-plots", "--quiet",
         "--spin-step-deg", "30"]
SLOW = ["case3", "--quiet"]  # the full case 3: minutes, long enough to be interrupted


def study(out, *args, **kw):
    return subprocess.Popen([sys.executable, "-m", "weldcpp.cli", "study", *args, "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def earlier_run(out: Path) -> dict:
    """A previous run's folder: study.json, a table and a stale plot."""
    (out / "plots").mkdir(parents=True)
    (out / "tables").mkdir()
    files = {out / "study.json": '{"earlier": true}\n', out / "tables" / "relative.csv": "case,x\n",
             out / "plots" / "case9_stale.png": "not a png"}
    for f, text in files.items():
        f.write_text(text)
    return {f: text for f, text in files.items()}


def snapshot(out: Path) -> dict:
    return {p: p.read_text() for p in out.rglob("*") if p.is_file()}


def litter(parent: Path, name: str) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith(f".{name}."))


def children(pid: int) -> set[int]:
    """The direct children of ``pid`` (Linux /proc)."""
    kids = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        text = (task / "children").read_text().split()
        kids |= {int(x) for x in text}
    return kids


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"


def wait_for(predicate, limit_s=300.0, what="a condition"):
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError(f"waited {limit_s} s for {what}")


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_every_worker_and_leaves_out_as_it_was(tmp_path, sig):
    out = tmp_path / "out"
    before = earlier_run(out)
    p = study(out, *SLOW, "--jobs", "2", "--force-jobs")  # two workers even on one core
    wait_for(lambda: len(children(p.pid)) >= 2, what="two workers")
    workers = children(p.pid)
    time.sleep(1.0)  # let the workers get into their runs
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 128 + sig, err
    assert err.strip().splitlines() == [(f"weldcpp study: stopped by {signal.Signals(sig).name}; "
                                         "nothing was left half-written")]
    wait_for(lambda: not any(alive(w) for w in workers), limit_s=30, what="the workers to end")
    assert snapshot(out) == before  # no new plot beside the old study.json, nothing removed
    assert litter(tmp_path, "out") == []  # no staging folder, no lock


def test_a_killed_study_takes_its_workers_and_the_next_run_cleans_up(tmp_path):
    out = tmp_path / "out"
    before = earlier_run(out)
    p = study(out, *SLOW, "--jobs", "2", "--force-jobs")  # two workers even on one core
    wait_for(lambda: len(children(p.pid)) >= 2, what="two workers")
    workers = children(p.pid)
    p.kill()  # SIGKILL: no handler runs; the workers must die with the parent (PDEATHSIG)
    p.communicate(timeout=60)
    wait_for(lambda: not any(alive(w) for w in workers), limit_s=30, what="orphaned workers to end")
    assert snapshot(out) == before
    assert any(n.startswith(".out.staging-") for n in litter(tmp_path, "out"))  # the killed run's
    # The next complete run replaces the folder whole: the stale plot and the staging go.
    q = study(out, *CHEAP)
    _, err = q.communicate(timeout=600)
    assert q.returncode == 0, err
    assert not (out / "plots").exists() and '"earlier"' not in (out / "study.json").read_text()
    assert litter(tmp_path, "out") == []


def test_sigterm_during_place_is_one_line(tmp_path):
    p = subprocess.Popen([sys.executable, "-m", "weldcpp.cli", "place", "case3", "--robot", "ur_like", "--base", "C",
                          "--seam", "1", "--span-m", "0.4", "--grid-step", "0.01", "--out", str(tmp_path / "out"), "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)  # inside the sweep (its 81 x 81 placements take minutes)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 128 + signal.SIGTERM, err
    assert err.strip().splitlines() == ["weldcpp place: stopped by SIGTERM; nothing was left half-written"]


# --- place: staged like study, one lock (audit gap 4) -------------------------------------

CHEAP_PLACE = ["place", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1", "--span-m", "0", "--jobs", "0",
               "--quiet"]


def earlier_place(out: Path) -> dict:
    """An earlier place's folder: case1 A's three outputs (markers) and another base's."""
    out.mkdir(parents=True)
    files = {out / "placement_case1_A.md": b"earlier md\n", out / "placement_case1_A.json": b'{"earlier": true}\n',
             out / "placement_case1_A.png": b"not a png", out / "placement_case2_A.md": b"case 2, another run\n"}
    for f, data in files.items():
        f.write_bytes(data)
    return files


def outputs(out: Path) -> dict:
    """Every file of ``out`` but the resume store (which grows as tasks finish, by design)."""
    return {p: p.read_bytes() for p in out.rglob("*") if p.is_file() and not p.name.startswith(FILENAME)}


def test_place_replaces_its_own_outputs_whole_and_keeps_other_bases(tmp_path, capsys):
    out = tmp_path / "out"
    earlier = earlier_place(out)
    code, _, err = run_cli([*CHEAP_PLACE, "--out", str(out)], capsys)
    assert code == 0, err
    now = outputs(out)
    assert sorted(p.name for p in now) == ["placement_case1_A.json", "placement_case1_A.md", "placement_case1_A.png",
                                           "placement_case2_A.md"]
    assert now[out / "placement_case2_A.md"] == earlier[out / "placement_case2_A.md"]  # kept, byte for byte
    assert now[out / "placement_case1_A.png"][:8] == b"\x89PNG\r\n\x1a\n" and b"earlier" not in now[out / "placement_case1_A.json"]
    assert (out / FILENAME).is_file() and litter(tmp_path, "out") == []


def test_an_interrupted_place_leaves_out_as_it_was_and_its_store_resumable(tmp_path, capsys, monkeypatch):
    # Was: the heat map, the table and the JSON written into --out one after another: an
    # interrupt between them left this run's .png and .md beside an earlier run's .json.
    import importlib

    report = importlib.import_module("weldcpp.placement.report")
    out = tmp_path / "out"
    before = earlier_place(out)
    real, calls = report.write_text, []

    def interrupted(path, text, *root):
        calls.append(path)
        if len(calls) == 2:  # the .png and the .md are written, then Ctrl-C
            raise KeyboardInterrupt
        return real(path, text, *root)
    monkeypatch.setattr(report, "write_text", interrupted)
    code, _, err = run_cli([*CHEAP_PLACE, "--out", str(out)], capsys)
    assert code == 130 and err == "weldcpp place: stopped by SIGINT; nothing was left half-written\n", err
    assert outputs(out) == before and litter(tmp_path, "out") == []
    with ResultStore(out / FILENAME) as store:
        assert len(store) == 1  # --robot's task (no --compare): the next run takes it from the store
    monkeypatch.setattr(report, "write_text", real)
    code, stdout, _ = run_cli([*CHEAP_PLACE, "--out", str(out)], capsys)
    assert code == 0 and "0 tasks evaluated, 1 from the store" in stdout


def test_a_second_place_on_the_same_out_stops_at_once(tmp_path, capsys):
    out = tmp_path / "out"
    before = earlier_place(out)
    held = ("placement_*", FILENAME)  # another run holds --out (and, kept, leaves it as it was)
    with results_dir.staged_results(out, own=held, keep=held):
        code, _, err = run_cli([*CHEAP_PLACE, "--out", str(out)], capsys)
    assert code == 2
    assert err == (f"weldcpp place: --out {out}: another weldcpp run is writing it (lock {tmp_path / '.out.lock'}); "
                   f"wait for it or name another folder\n")
    assert outputs(out) == before


def test_an_error_after_the_staging_leaves_out_as_it_was(tmp_path, capsys):
    # A damaged store is found once the staging folder exists. The command's "return 2"
    # left its with-blocks normally and swapped the empty staging folder in place of --out
    # (on main for study --placement; in place since it is staged): now it is discarded.
    from weldcpp import cli

    out = tmp_path / "out"
    before = earlier_place(out)
    (out / FILENAME).write_bytes(b"not an SQLite file" * 100)
    before[out / FILENAME] = (out / FILENAME).read_bytes()
    code, _, err = run_cli([*CHEAP_PLACE, "--out", str(out)], capsys)
    assert code == 2 and "damaged result store" in err, err
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before and litter(tmp_path, "out") == []
    study_out = tmp_path / "study"
    study_before = earlier_run(study_out)
    (study_out / FILENAME).write_bytes(b"not an SQLite file" * 100)
    code = cli.main(["study", *CHEAP, "--placement", "--jobs", "1", "--out", str(study_out)])
    err = capsys.readouterr().err
    assert code == 2 and "damaged result store" in err, err
    assert {p: t for p, t in snapshot_bytes(study_out).items() if p.name != FILENAME} == \
        {p: t.encode() for p, t in study_before.items()}
    assert litter(tmp_path, "study") == []


def snapshot_bytes(out: Path) -> dict:
    return {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}


def place_with_workers(out, *extra):
    return subprocess.Popen([sys.executable, "-m", "weldcpp.cli", "place", "case3", "--robot", "ur_like", "--base",
                             "C", "--seam", "1", "--span-m", "0.4", "--grid-step", "0.01", "--out", str(out),
                             "--quiet", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_to_place_with_two_workers_stops_them_and_leaves_out_as_it_was(tmp_path, sig):
    out = tmp_path / "out"
    before = earlier_place(out)
    p = place_with_workers(out, "--jobs", "2", "--force-jobs")  # two Dask workers even on one core
    wait_for(lambda: len(children(p.pid)) >= 3, what="two workers and the resource tracker")
    kids = children(p.pid)
    time.sleep(3.0)  # let the workers get into their tasks
    p.send_signal(sig)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 128 + sig, err  # exited on its own, not killed by a signal (was: SIGILL, SIGSEGV)
    assert err.strip().splitlines() == [(f"weldcpp place: stopped by {signal.Signals(sig).name}; nothing was "
                                         "left half-written")]
    wait_for(lambda: not any(alive(k) for k in kids), limit_s=30, what="the workers to end")
    assert outputs(out) == before and litter(tmp_path, "out") == []


def test_a_second_study_on_the_same_out_stops_at_once(tmp_path):
    out = tmp_path / "out"
    before = earlier_run(out)
    first = study(out, *SLOW, "--jobs", "1")
    wait_for(lambda: (tmp_path / ".out.lock").exists(), what="the first study's lock")
    second = study(out, *CHEAP)
    _, err = second.communicate(timeout=120)
    assert second.returncode == 2
    assert err.strip().splitlines() == [(f"weldcpp study: --out {out}: another weldcpp run is writing it (lock "
                                         f"{tmp_path / '.out.lock'}); wait for it or name another folder")]
    assert first.poll() is None  # untouched by the second
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=120)
    assert snapshot(out) == before and litter(tmp_path, "out") == []


def test_the_lock_is_held_across_processes(tmp_path):
    out = tmp_path / "out"
    with results_dir.staged_results(out) as tmp:
        def second():
            with results_dir.staged_results(out):
                return "entered"
        got = run_forked(second, limit_s=60)
        assert got.kind == "raised" and got.error_type == "ResultsDirError", got
        assert "another weldcpp run is writing it" in got.message
        atomic.write_text(tmp / "study.json", "{}\n")
    assert (out / "study.json").read_text() == "{}\n" and litter(tmp_path, "out") == []


def _mount_tmpfs(where: Path, size: str) -> bool:
    where.mkdir()
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(where)], capture_output=True, check=False)
    return p.returncode == 0


@pytest.fixture
def small_disk(tmp_path):
    """A 1 MiB tmpfs, all but 16 kB of it taken by a filler file (root and mount needed)."""
    disk = tmp_path / "disk"
    if os.geteuid() != 0 or not _mount_tmpfs(disk, "1m"):
        pytest.skip("cannot mount a tmpfs here (the RLIMIT_FSIZE test covers the write failure)")
    try:
        yield disk
    finally:
        subprocess.run(["umount", str(disk)], check=False)


def test_a_full_disk_gives_one_line_and_no_partial_file(small_disk):
    out = small_disk / "out"
    before = earlier_run(out)
    st = os.statvfs(small_disk)
    with open(small_disk / "filler", "wb") as f:
        f.write(b"\0" * (st.f_bavail * st.f_frsize - 16 * 1024))
    p = study(out, *CHEAP)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("weldcpp study: ") and "No space left on device" in lines[0], err
    assert snapshot(out) == before and litter(small_disk, "out") == []


def test_a_write_failure_from_the_kernel_gives_one_line(tmp_path):
    """RLIMIT_FSIZE makes the kernel refuse any write past 8 kB (EFBIG); Python ignores
    SIGXFSZ, so the write fails like a full disk does, on any machine."""
    import resource

    out = tmp_path / "out"
    before = earlier_run(out)
    p = study(out, *CHEAP, preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (8192, 8192)))
    _, err = p.communicate(timeout=600)
    assert p.returncode == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("weldcpp study: ") and "File too large" in lines[0], err
    assert snapshot(out) == before and litter(tmp_path, "out") == []


def test_an_injected_enospc_leaves_out_as_it_was(tmp_path, monkeypatch):
    out = tmp_path / "out"
    before = earlier_run(out)

    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    with pytest.raises(OSError, match="No space left on device"), results_dir.staged_results(out) as tmp:
        atomic.write_text(tmp / "tables" / "relative.csv", "new\n")
        monkeypatch.setattr(atomic.os, "fsync", full)
        atomic.write_text(tmp / "study.json", "{}\n")
    assert snapshot(out) == before and litter(tmp_path, "out") == []


def test_a_finished_run_replaces_the_folder_whole(tmp_path):
    out = tmp_path / "out"
    earlier_run(out)
    with results_dir.staged_results(out) as tmp:
        atomic.write_text(tmp / "study.json", "{}\n")
    assert snapshot(out) == {out / "study.json": "{}\n"}  # the stale plot and table are gone
    assert litter(tmp_path, "out") == []
