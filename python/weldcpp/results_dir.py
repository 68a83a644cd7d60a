"""A results folder written whole or not at all (issue 16).

A run writes into a fresh hidden folder beside ``--out`` and, when everything is written,
swaps it in place of ``--out`` in one step (Linux ``renameat2(RENAME_EXCHANGE)``; two
renames elsewhere). So an interrupt, a crash or a full disk leaves ``--out`` as it was,
never a mix of two runs, and files of an earlier, larger run do not survive the next one.
Two runs on one ``--out`` at once: the second stops at once with a clear error (a lock).

>>> with staged_results("results") as tmp:
...     write_everything_into(tmp)   # on success tmp becomes "results"

Only a folder that holds nothing but a run's own outputs (``own``) is ever replaced, so
``--out ~`` cannot delete anything of the user's.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import fcntl
import fnmatch
import os
import shutil
import tempfile
from pathlib import Path

from .atomic import current_umask

# What `weldcpp study` writes (weldcpp.report); other commands pass their own names.
STUDY_OUTPUTS = ("study.json", "study.md", "study.html", "tables", "plots", "3d")
_STAGING = ".{}.staging-"  # + a random suffix; beside --out, so that a rename moves it
_LOCK = ".{}.lock"


class ResultsDirError(ValueError):
    """An --out that cannot be used; the message names it and says why (one line)."""


def _matches(name: str, patterns) -> bool:
    """``name`` is one of ``patterns`` (fnmatch: "placement_*.md"; a plain name is itself)."""
    return any(fnmatch.fnmatchcase(name, p) for p in patterns)


def _target(out, what: str) -> Path:
    if not str(out).strip():
        raise ResultsDirError(f"{what}: expected a folder name, got an empty string")
    try:
        path = Path(out).expanduser().resolve()
    except (OSError, RuntimeError, ValueError) as e:
        raise ResultsDirError(f"{what} {out}: not a usable folder name ({e})") from None
    if path == Path(path.anchor) or Path.cwd().resolve().is_relative_to(path):
        raise ResultsDirError(f"{what} {out}: is the current folder or holds it; name a folder for the results")
    return path


def check_replaceable(path: Path, what: str, own=STUDY_OUTPUTS) -> None:
    """``path`` may be replaced: absent, an empty folder, or a folder of ``own`` outputs."""
    if not path.exists() and not path.is_symlink():
        return
    if not path.is_dir():
        raise ResultsDirError(f"{what} {path}: exists and is not a folder; name a folder for the results")
    try:
        foreign = sorted(p.name for p in path.iterdir() if not _matches(p.name, own))
    except OSError as e:
        raise ResultsDirError(f"{what} {path}: cannot list the folder ({e.strerror})") from None
    if foreign:
        shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise ResultsDirError(f"{what} {path}: holds files that are not weldcpp results ({shown}); it would be "
                              f"replaced whole: name a new or empty folder")


@contextlib.contextmanager
def _lock(path: Path, what: str):
    """An exclusive, non-blocking lock on a file beside ``path``, removed on release. After
    locking, the file must still be the one at that name: a run that removed it while we
    waited to lock would otherwise let two runs hold two locks."""
    lock_file = path.parent / _LOCK.format(path.name)
    while True:
        try:
            fd = os.open(lock_file, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o644)
        except OSError as e:
            raise ResultsDirError(f"{what} {path}: cannot write in {path.parent} ({e.strerror})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise ResultsDirError(f"{what} {path}: another weldcpp run is writing it (lock {lock_file}); "
                                  f"wait for it or name another folder") from None
        try:
            same = os.fstat(fd).st_ino == os.stat(lock_file).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        yield
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(lock_file)
        os.close(fd)


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2 RENAME_EXCHANGE); False if unsupported."""
    libc = ctypes.CDLL(None, use_errno=True)
    fn = getattr(libc, "renameat2", None)
    if fn is None:
        return False
    at_fdcwd, rename_exchange = -100, 2
    if fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP):  # a filesystem without it
        return False
    raise OSError(err, os.strerror(err), str(b))


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _swap_in(new: Path, path: Path) -> None:
    """Make ``new`` the folder at ``path``; the earlier folder there, if any, is removed."""
    if not os.path.lexists(path):
        os.rename(new, path)
    elif _exchange(new, path):
        shutil.rmtree(new)  # it now holds the earlier run
    else:
        old = Path(tempfile.mkdtemp(dir=path.parent, prefix=_STAGING.format(path.name)))
        os.rename(path, old / "old")
        os.rename(new, path)
        shutil.rmtree(old)
    _fsync_dir(path.parent)


@contextlib.contextmanager
def staged_results(out, what: str = "--out", own=STUDY_OUTPUTS, keep=()):
    """Yield a fresh empty folder beside ``out``; on success it replaces ``out`` whole, on
    any error or interrupt (KeyboardInterrupt, SystemExit included) it is removed and
    ``out`` is left as it was. Raises ResultsDirError before yielding for an ``out`` that is
    empty, a file, a foreign folder, unwritable, or being written by another run. ``own``
    names the entries a run of the caller writes (what an earlier run may have left).
    ``keep`` names files that live in ``out`` itself across runs (the placement sweep's
    resume store, written as tasks finish so that a killed run loses nothing; `place`'s
    outputs of other cases and bases): those the new folder does not have are hard-linked
    into it before the swap, so they survive it. Both take fnmatch patterns."""
    path = _target(out, what)
    check_replaceable(path, what, own)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ResultsDirError(f"{what} {out}: cannot create {path.parent} ({e.strerror})") from None
    with _lock(path, what):
        check_replaceable(path, what, own)  # again, now that no other run can change it
        prefix = _STAGING.format(path.name)
        for stale in [p for p in path.parent.iterdir() if p.name.startswith(prefix)]:  # a killed run's
            shutil.rmtree(stale, ignore_errors=True)
        try:
            tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=_STAGING.format(path.name)))
        except OSError as e:
            raise ResultsDirError(f"{what} {out}: cannot write in {path.parent} ({e.strerror})") from None
        try:
            os.chmod(tmp, 0o777 & ~current_umask())  # mkdtemp makes it 0700 whatever the umask
            yield tmp
            kept = [p for p in path.iterdir() if _matches(p.name, keep)] if keep and path.is_dir() else []
            for p in kept:
                if p.is_file() and not (tmp / p.name).exists():
                    os.link(p, tmp / p.name)
            _swap_in(tmp, path)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
