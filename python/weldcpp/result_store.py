"""The SQLite store of finished tasks (spec/placement.md "Scale"): one row per task, keyed
by a hash of the task's inputs, written as each task completes, so that an interrupted
sweep resumes where it stopped and loses nothing.

Each put is its own transaction (SQLite's journal makes it all or nothing, also when the
process is killed mid-write). A file that is not an SQLite database of this layout is an
error naming it; ``fresh`` deletes it and starts over.

Each row carries a checksum, a SHA-256 of its key (the hash of the task's inputs) and its
result text (issue 30: rows edited by hand, a value changed or a NaN, were reused
silently). A row that fails it, or has none (a store of an older weldcpp), is not reused:
its task is evaluated again and its row replaced, and :meth:`ResultStore.notes` says how
many. The checksum finds edits and damage; it is no signature (whoever can write the file
can also recompute it). A row of the wrong SQL types (a NULL key, a number for the result)
is malformed: an error naming the row, as a damaged file is."""

from __future__ import annotations

import errno
import hashlib
import json
import sqlite3
from pathlib import Path

from .messages import WRITE_FAULTS

SCHEMA = "CREATE TABLE IF NOT EXISTS results (key TEXT PRIMARY KEY, result TEXT NOT NULL, checksum TEXT)"
# (name, primary key) of each column; the first two alone are the layout before issue 30.
COLUMNS = [("key", 1), ("result", 0), ("checksum", 0)]
LAYOUT_VERSION = 2  # PRAGMA user_version of a store with checksums
FILENAME = "placement_results.sqlite"
# The store and SQLite's rollback journal beside it (a killed run's hot journal is what
# recovers the store): the files a results folder keeps across runs (weldcpp.results_dir).
STORE_FILES = (FILENAME, FILENAME + "-journal")
_START_OVER = "delete it or rerun with --fresh to start over"
# SQLite's primary result codes for a fault of the disk, not of the user's files: exit 1, as
# weldcpp.messages.WRITE_FAULTS (SQLITE_IOERR, SQLITE_FULL).
_SQLITE_FAULTS = {10: errno.EIO, 13: errno.ENOSPC}
_SQL_TYPES = {type(None): "NULL", int: "an integer", float: "a real", bytes: "a blob", str: "text"}


class StoreError(ValueError):
    """A result store that cannot be read or written: the message names the file."""


def checksum(key: str, result: str) -> str:
    """A row's checksum: SHA-256 of the key and the stored result text."""
    return hashlib.sha256(f"{key}\n{result}".encode()).hexdigest()


def _failure(path: Path, doing: str, e: sqlite3.Error) -> Exception:
    """StoreError (exit 2: read-only, a folder in the way, not a database), or OSError for a
    fault of the disk (exit 1, weldcpp.cli.main names the file)."""
    code = getattr(e, "sqlite_errorcode", None)
    if code is not None and code & 0xFF in _SQLITE_FAULTS:
        return OSError(_SQLITE_FAULTS[code & 0xFF], f"cannot {doing} the result store ({e})", str(path))
    return StoreError(f"{path}: cannot {doing} the result store ({e}); make it and its folder writable, or "
                      "choose another --out")


class ResultStore:
    """Results by key, in the SQLite file ``path`` (created if missing)."""

    def __init__(self, path, fresh: bool = False):
        self.path = Path(path)
        if self.path.is_dir():  # was "damaged result store (unable to open database file)"
            raise StoreError(f"{self.path}: is a folder, not a result store; remove it or choose another --out")
        try:
            if fresh:
                for p in (self.path, self.path.with_name(self.path.name + "-journal")):
                    p.unlink(missing_ok=True)
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as e:  # a read-only folder: the user's to fix (exit 2); a fault of the disk: exit 1
            if e.errno in WRITE_FAULTS:
                raise
            raise StoreError(f"{self.path}: cannot write the result store ({e.strerror or e}); make it and its "
                             "folder writable, or choose another --out") from None
        self.failed = 0  # rows of this run's tasks that failed their checksum, evaluated again
        self.unchecked = 0  # ... that had none (an older store), evaluated again
        self._rejected: dict[str, str] = {}  # key -> "failed" or "unchecked", not reused
        try:
            self._db = sqlite3.connect(self.path)
        except sqlite3.Error as e:
            raise _failure(self.path, "open", e) from None
        try:
            self._open()
        except BaseException:
            self._db.close()
            raise

    def _open(self) -> None:
        try:
            self._db.execute(SCHEMA)
            cols = [(r[1], r[5]) for r in self._db.execute("PRAGMA table_info(results)")]
            old = cols == COLUMNS[:2]  # before issue 30: its rows have no checksum, so are not reused
            if not old and cols != COLUMNS:
                raise sqlite3.DatabaseError(f"table 'results' has columns {[c for c, _ in cols]}, expected "
                                            f"{[c for c, _ in COLUMNS]} with key the primary key")
            # Reading every row proves the file whole (a damaged page raises here, not mid-sweep).
            rows = self._db.execute(f"SELECT rowid, key, result, {'NULL' if old else 'checksum'} "
                                    "FROM results").fetchall()
        except sqlite3.DatabaseError as e:
            if isinstance(e, sqlite3.OperationalError) and "readonly" in str(e):
                raise _failure(self.path, "write", e) from None
            raise StoreError(f"{self.path}: damaged result store ({e}); {_START_OVER}") from None
        for rowid, *fields in rows:  # before any write: a malformed store is left as it was
            for name, value, kinds in zip(("key", "result", "checksum"), fields, ((str,), (str,), (str, type(None)))):
                if not isinstance(value, kinds):
                    raise StoreError(f"{self.path}: row {rowid}: malformed {name} ({_SQL_TYPES[type(value)]}, "
                                     f"expected text); {_START_OVER}")
        try:
            # Now, not at the first finished task: a store that cannot be written (a read-only
            # file or folder) is one line before any work (issue 30, was a traceback at the
            # end of the first batch). Setting the version writes the header, through the journal.
            with self._db:
                if old:
                    self._db.execute("ALTER TABLE results ADD COLUMN checksum TEXT")
                self._db.execute(f"PRAGMA user_version = {LAYOUT_VERSION}")
        except sqlite3.Error as e:
            raise _failure(self.path, "write", e) from None
        self._cache = {}
        for _, key, result, check in rows:
            if check is None:
                self._rejected[key] = "unchecked"
            elif check != checksum(key, result):
                self._rejected[key] = "failed"
            else:
                try:
                    self._cache[key] = json.loads(result)
                except (ValueError, RecursionError):  # the checksum holds, yet it is no result: not reused
                    self._rejected[key] = "failed"

    def __len__(self) -> int:
        return len(self._cache)

    def __contains__(self, key: str) -> bool:
        return key in self._cache

    def get(self, key: str):
        return self._cache.get(key)

    def put_many(self, items) -> None:
        """Store (key, result) pairs in one transaction."""
        items = [(k, json.dumps(r, sort_keys=True)) for k, r in items]
        try:
            with self._db:
                self._db.executemany("INSERT OR REPLACE INTO results (key, result, checksum) VALUES (?, ?, ?)",
                                     [(k, r, checksum(k, r)) for k, r in items])
        except sqlite3.Error as e:  # a full disk, a store made read-only meanwhile: one line
            raise _failure(self.path, "write", e) from None
        for k, r in items:
            self._cache[k] = json.loads(r)
            why = self._rejected.pop(k, None)
            if why == "failed":
                self.failed += 1
            elif why == "unchecked":
                self.unchecked += 1

    def notes(self) -> list[str]:
        """What the run found in the store and did about it, one line each (none: nothing)."""
        out = []
        if self.failed:
            out.append(f"{self.failed} row{'s' if self.failed > 1 else ''} of {self.path} failed "
                       f"{'their' if self.failed > 1 else 'its'} checksum and "
                       f"{'were' if self.failed > 1 else 'was'} re-evaluated")
        if self.unchecked:
            out.append(f"{self.unchecked} row{'s' if self.unchecked > 1 else ''} of {self.path} had no checksum "
                       f"(a store of an older weldcpp) and {'were' if self.unchecked > 1 else 'was'} re-evaluated")
        return out

    def close(self) -> None:
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


__all__ = ["COLUMNS", "FILENAME", "LAYOUT_VERSION", "STORE_FILES", "ResultStore", "StoreError", "checksum"]
