"""Atomic file writes: a file is written under a hidden temporary name in its own directory,
then renamed over the target (os.replace is atomic on POSIX), so an interrupted study
leaves either the previous complete file or the new one, never half of one.

Issue 30: a writer that builds a file name from names the user gave (weldcpp.file_names)
passes its output folder as ``root``; a file that would not land under it (resolved:
``..``, symlinks) is refused before anything, a folder included, is created."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path


def current_umask() -> int:
    """The process's umask. Linux shows it in /proc (no change needed to read it); elsewhere
    os.umask must set it to read it, and sets it back at once."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def created_mode() -> int:
    """The mode of a file that ``open(path, "w")`` creates: 0666 less the umask. mkstemp
    makes its files 0600 whatever the umask (issue 16), so the result files get this."""
    return 0o666 & ~current_umask()


class OutsideRoot(ValueError):
    """A file a writer was to write outside its output folder (issue 30); one line."""


def check_inside(path: str | Path, root: str | Path) -> Path:
    """``path`` resolved, if it lies strictly under ``root`` resolved; OutsideRoot otherwise."""
    resolved, top = Path(path).resolve(), Path(root).resolve()
    if resolved == top or not resolved.is_relative_to(top):
        raise OutsideRoot(f"{path}: would be written outside the output folder {root} ({resolved}); "
                          f"refused (a name that is a path?)")
    return resolved


@contextlib.contextmanager
def atomic_path(path: str | Path, root: str | Path | None = None):
    """Yield a temporary path beside ``path`` (same suffix, so that writers that infer the
    format from it work, e.g. matplotlib); on success it replaces ``path``, on any error
    (KeyboardInterrupt included) it is removed. ``root``: the folder ``path`` must lie
    under (:func:`check_inside`)."""
    path = Path(path)
    if root is not None:
        check_inside(path, root)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    try:
        try:
            os.fchmod(fd, created_mode())
        finally:
            os.close(fd)
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text(path: str | Path, text: str, root: str | Path | None = None) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically (under ``root``, if given)."""
    with atomic_path(path, root) as tmp, open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    return Path(path)
