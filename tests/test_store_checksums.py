"""The placement result store trusts nothing it reads (issue 30): each row's checksum (a
SHA-256 of its key and result text) is checked, a row that fails it, or has none (a store
before issue 30), is evaluated again and counted on one stderr line; a malformed row, and a
store that cannot be written, is one line and exit code 2 (1 for a fault of the disk), never
a traceback; the results are those of a run on a fresh store. Runs are `weldcpp place` on a
3 x 3 grid of one short seam, in this process (--jobs 0), each a subprocess with a limit."""

import hashlib
import json
import os
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest
from placement_cases import floor_seam
from weldcpp.result_store import FILENAME

BIN = Path(sys.executable).parent
TASKS = 9  # 3 x 3 placements, one seam, one camera
STORE_LINE = "weldcpp place: {n} {rows} of {store} failed {their} checksum and {were} re-evaluated"


def _place(case_file, out, *extra, **kw):
    return subprocess.run([BIN / "weldcpp", "place", case_file, "--robot", "ur_like", "--base", "A", "--span-m",
                           "0.05", "--grid-step", "0.05", "--jobs", "0", "--quiet", "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=300, check=False, **kw)


def _values(out: Path) -> dict:
    return json.loads((out / "placement_floorseam_A.json").read_text())["robots"]["ur_like"]["values"]


def _rows(store: Path) -> dict:
    with sqlite3.connect(store) as db:
        return dict(db.execute("SELECT key, result FROM results"))


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    return floor_seam(tmp_path_factory.mktemp("checksums"))


@pytest.fixture(scope="module")
def reference(case_file, tmp_path_factory):
    """A finished run on a fresh store: its folder, and its values (the oracle of every rerun)."""
    out = tmp_path_factory.mktemp("reference") / "out"
    run = _place(case_file, out)
    assert run.returncode == 0 and f"{TASKS} tasks evaluated, 0 from the store" in run.stdout, run.stderr
    return out, _values(out)


@pytest.fixture
def out(reference, tmp_path):
    dst = tmp_path / "out"
    shutil.copytree(reference[0], dst)
    return dst


def _edit(store: Path, sql: str) -> None:
    with sqlite3.connect(store) as db:
        db.execute(sql)


FIRST = "(SELECT key FROM results ORDER BY key LIMIT {n})"


def test_the_checksum_is_sha256_of_key_and_result():
    from weldcpp.result_store import checksum

    # Hand-derived: the documented recipe (docs/file_formats.md), not the module's own call.
    assert checksum("ab", '{"x": 1}') == hashlib.sha256(b'ab\n{"x": 1}').hexdigest()


def test_rows_are_written_with_their_checksum(reference):
    with sqlite3.connect(reference[0] / FILENAME) as db:
        rows = db.execute("SELECT key, result, checksum FROM results").fetchall()
    assert len(rows) == TASKS
    assert all(c == hashlib.sha256(f"{k}\n{r}".encode()).hexdigest() for k, r, c in rows)


@pytest.mark.parametrize("n", [1, 3])
def test_edited_values_are_evaluated_again_and_counted(case_file, reference, out, n):
    # issue 30: a value changed by hand was reused silently and appeared in the report.
    store = out / FILENAME
    _edit(store, f"UPDATE results SET result = json_set(result, '$.value', 0.123) WHERE key IN {FIRST.format(n=n)}")
    run = _place(case_file, out)
    plural = n > 1
    line = STORE_LINE.format(n=n, rows="rows" if plural else "row", store=store, their="their" if plural else "its",
                             were="were" if plural else "was")
    assert run.returncode == 0 and run.stderr.strip().splitlines() == [line], run.stderr
    assert f"{n} tasks evaluated, {TASKS - n} from the store" in run.stdout
    assert _values(out) == reference[1] and 0.123 not in [v for row in _values(out) for v in row]
    again = _place(case_file, out)  # the rows were replaced: nothing more to report
    assert again.stderr == "" and f"0 tasks evaluated, {TASKS} from the store" in again.stdout


@pytest.mark.parametrize("edit", [
    "replace(result, substr(result, instr(result, '\"value\": ') + 9), 'NaN}')",  # a NaN
    "'[1]'",  # a list: was a 31-line TypeError traceback
    "5",  # a number (SQLite keeps it as text '5'): was a traceback too
    "'not json'",  # was "damaged result store", exit 2, for one bad row
])
def test_a_changed_result_is_not_reused(case_file, reference, out, edit):
    store = out / FILENAME
    _edit(store, f"UPDATE results SET result = {edit} WHERE key IN {FIRST.format(n=1)}")
    run = _place(case_file, out)
    line = STORE_LINE.format(n=1, rows="row", store=store, their="its", were="was")
    assert run.returncode == 0 and run.stderr.strip().splitlines() == [line], run.stderr
    assert _values(out) == reference[1]


def test_a_store_without_checksums_is_evaluated_again_once(case_file, reference, out):
    # The layout before issue 30: (key, result). Its rows are not trusted, nor lost: evaluated
    # again, then kept with their checksums.
    store = out / FILENAME
    with sqlite3.connect(store) as db:
        db.executescript("CREATE TABLE old (key TEXT PRIMARY KEY, result TEXT NOT NULL);"
                         "INSERT INTO old SELECT key, result FROM results; DROP TABLE results;"
                         "ALTER TABLE old RENAME TO results; PRAGMA user_version = 0;")
    run = _place(case_file, out)
    assert run.returncode == 0, run.stderr
    line = f"weldcpp place: {TASKS} rows of {store} had no checksum (a store of an older weldcpp) and were re-evaluated"
    assert run.stderr.strip().splitlines() == [line]
    assert _values(out) == reference[1]
    again = _place(case_file, out)
    assert again.stderr == "" and f"0 tasks evaluated, {TASKS} from the store" in again.stdout


@pytest.mark.parametrize("sql, part", [
    ("UPDATE results SET key = NULL WHERE key IN {first}", "malformed key (NULL, expected text)"),
    ("UPDATE results SET result = x'00ff' WHERE key IN {first}", "malformed result (a blob, expected text)"),
    ("UPDATE results SET checksum = x'01' WHERE key IN {first}", "malformed checksum (a blob, expected text)"),
])
def test_a_malformed_row_is_one_line(case_file, out, sql, part):
    store = out / FILENAME
    _edit(store, sql.format(first=FIRST.format(n=1)))
    before = store.read_bytes()
    run = _place(case_file, out)
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 2 and len(lines) == 1, run.stderr
    assert lines[0].startswith(f"weldcpp place: {store}: row ") and part in lines[0] and "--fresh" in lines[0]
    assert store.read_bytes() == before


def test_a_folder_in_place_of_the_store_is_one_line(case_file, out):
    store = out / FILENAME
    store.unlink()
    store.mkdir()
    for extra in ([], ["--fresh"]):  # --fresh does not delete a folder
        run = _place(case_file, out, *extra)
        assert run.returncode == 2 and run.stderr.strip().splitlines() == [
            f"weldcpp place: {store}: is a folder, not a result store; remove it or choose another --out"], run.stderr
        assert store.is_dir()


def test_a_file_that_is_not_sqlite_is_one_line(case_file, out):
    store = out / FILENAME
    store.write_text("not a database\n" * 100)
    run = _place(case_file, out)
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 2 and len(lines) == 1 and "damaged result store (file is not a database)" in lines[0]


def _read_only(path: Path):
    """Make ``path`` unwritable: root ignores the mode bits, not the immutable attribute."""
    if os.geteuid() != 0:
        os.chmod(path, 0o555 if path.is_dir() else 0o444)
        return lambda: os.chmod(path, 0o755 if path.is_dir() else 0o644)
    if subprocess.run(["chattr", "+i", str(path)], capture_output=True, check=False).returncode != 0:
        pytest.skip("no chattr +i on this file system (root writes read-only files)")
    return lambda: subprocess.run(["chattr", "-i", str(path)], check=True)


@pytest.mark.parametrize("what, extra", [("file", []), ("folder", []), ("folder", ["--fresh"])])
def test_an_unwritable_store_is_one_line_before_any_work(case_file, out, what, extra):
    # issue 30: was a 28-line sqlite3.OperationalError traceback at the first finished task.
    store = out / FILENAME
    _edit(store, f"DELETE FROM results WHERE key IN {FIRST.format(n=1)}")  # one task to evaluate
    undo = _read_only(store if what == "file" else out)
    try:
        run = _place(case_file, out, *extra)
    finally:
        undo()
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 2 and len(lines) == 1, run.stderr
    assert lines[0].startswith(f"weldcpp place: {store}: cannot write the result store ("), lines
    assert "tasks evaluated" not in run.stdout


def test_a_full_disk_while_storing_is_one_line_exit_1(case_file, tmp_path):
    """RLIMIT_FSIZE makes the kernel refuse writes past 16 kB (a store of about 15 rows and
    its journal): a fault of the disk, as a full one (tests/test_results_faults.py does the same)."""
    import resource

    out = tmp_path / "out"
    run = _place(case_file, out, "--span-m", "0.1",  # 5 x 5 tasks: more rows than one page holds
                 preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (16384, 16384)))
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 1 and len(lines) == 1, run.stderr
    # SQLite says "disk I/O error" for the kernel's EFBIG, "database or disk is full" for a short write.
    assert lines[0] in [f"weldcpp place: {out / FILENAME}: cannot write the result store ({why})"
                        for why in ("database or disk is full", "disk I/O error")], lines
    kept = _rows(out / FILENAME)  # what was stored before the failure is whole, and is reused
    assert kept and all(json.loads(r)["unit"] for r in kept.values())


def test_the_store_api_refuses_a_checksum_failure_in_process(tmp_path):
    from weldcpp.result_store import ResultStore, StoreError

    path = tmp_path / FILENAME
    with ResultStore(path) as store:
        store.put_many([("k1", {"value": 1.0}), ("k2", {"value": 2.0})])
    _edit(path, "UPDATE results SET result = '{\"value\": 9.0}' WHERE key = 'k2'")
    with ResultStore(path) as store:
        assert store.get("k1") == {"value": 1.0} and store.get("k2") is None and len(store) == 1
        assert store.notes() == []  # nothing evaluated again yet
        store.put_many([("k2", {"value": 2.0})])
        assert store.notes() == [f"1 row of {path} failed its checksum and was re-evaluated"]
    _edit(path, "UPDATE results SET key = NULL WHERE key = 'k1'")
    with pytest.raises(StoreError, match=r"row \d+: malformed key"):
        ResultStore(path)
