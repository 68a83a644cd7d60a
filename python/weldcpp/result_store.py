"""The SQLite store of finished tasks (spec/placement.md "Scale"): one row per task, keyed
by a hash of the task's inputs, written as each task completes, so that an interrupted
sweep resumes where it stopped and loses nothing.

Each put is its own transaction (SQLite's journal makes it all or nothing, also when the
process is killed mid-write). A file that is not an SQLite database of this layout is an
error naming it; ``fresh`` deletes it and starts over."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

SCHEMA = "CREATE TABLE IF NOT EXISTS results (key TEXT PRIMARY KEY, result TEXT NOT NULL)"
FILENAME = "placement_results.sqlite"
# The store and SQLite's rollback journal beside it (a killed run's hot journal is what
# recovers the store): the files a results folder keeps across runs (weldcpp.results_dir).
STORE_FILES = (FILENAME, FILENAME + "-journal")


class StoreError(ValueError):
    """A result store that cannot be read: the message names the file."""


class ResultStore:
    """Results by key, in the SQLite file ``path`` (created if missing)."""

    def __init__(self, path, fresh: bool = False):
        self.path = Path(path)
        if fresh:
            for p in (self.path, self.path.with_name(self.path.name + "-journal")):
                p.unlink(missing_ok=True)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path)
            self._db.execute(SCHEMA)
            # Reading every row proves the file whole (a damaged page raises here, not mid-sweep).
            cols = [r[1] for r in self._db.execute("PRAGMA table_info(results)")]
            if cols != ["key", "result"]:
                raise sqlite3.DatabaseError(f"table 'results' has columns {cols}, expected ['key', 'result']")
            self._cache = {k: json.loads(v) for k, v in self._db.execute("SELECT key, result FROM results")}
        except (sqlite3.DatabaseError, json.JSONDecodeError) as e:
            raise StoreError(f"{self.path}: damaged result store ({e}); delete it or rerun with --fresh to start "
                             "over") from None

    def __len__(self) -> int:
        return len(self._cache)

    def __contains__(self, key: str) -> bool:
        return key in self._cache

    def get(self, key: str):
        return self._cache.get(key)

    def put_many(self, items) -> None:
        """Store (key, result) pairs in one transaction."""
        items = [(k, json.dumps(r, sort_keys=True)) for k, r in items]
        with self._db:
            self._db.executemany("INSERT OR REPLACE INTO results (key, result) VALUES (?, ?)", items)
        for k, r in items:
            self._cache[k] = json.loads(r)

    def close(self) -> None:
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


__all__ = ["FILENAME", "STORE_FILES", "ResultStore", "StoreError"]
