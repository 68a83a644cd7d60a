"""Names are identifiers, not paths (issue 30).

A name the user gives (a case id, a robot's name, a base or a seam of a case file) goes
into file names of the outputs: ``plots/case1_ur_like_A_seam1.png``. A case file shared by
someone else could name a base ``../../x`` or ``a/b`` and so write outside ``--out`` or
make nested folders. Every writer therefore builds its file names with :func:`safe_name`
(and the stems below, which readers of the outputs use too), and the one atomic writer
(weldcpp.atomic) refuses a file that would not land under the output folder.

:func:`safe_name` keeps letters, digits and ``. _ - +`` and replaces every other character
(``/``, ``\\``, spaces, control characters) by ``_``; a leading ``.`` becomes ``_`` (no
hidden files, no ``..``), an empty name is ``_``, and a name longer than ``MAX_NAME_CHARS``
is cut, with a digest of the whole name appended so that two long names stay apart. Two
names that become the same file name are refused (:func:`check_distinct`), naming both.
"""

from __future__ import annotations

import hashlib
import unicodedata

MAX_NAME_CHARS = 48  # four names and a suffix stay well under a file name's 255 bytes
_KEPT = frozenset("._-+")


class NameClash(ValueError):
    """Two names that give one file name; the message names both (one line)."""


def safe_name(name: str) -> str:
    """``name`` as one component of a file name: never a separator, ``..``, a hidden file
    or an empty string (module docstring)."""
    name = str(name)
    out = "".join(c if (c.isalnum() and unicodedata.category(c) != "Co") or c in _KEPT else "_" for c in name)
    if out.startswith("."):
        out = "_" + out[1:]
    if len(out) > MAX_NAME_CHARS:
        digest = hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:8]
        out = f"{out[:MAX_NAME_CHARS - 9]}-{digest}"
    return out or "_"


def joined(*names: str) -> str:
    """Names joined by ``_``, each made safe: ``case1_ur_like_A``."""
    return "_".join(safe_name(n) for n in names)


def run_stem(case: str, robot: str, base: str, seam: str) -> str:
    """The stem of a (case, robot, base, seam)'s files: ``case1_ur_like_A_seam1``."""
    return f"{joined(case, robot, base)}_seam{safe_name(seam)}"


def check_distinct(names, what: str, where: str = "") -> None:
    """Refuse two different names of ``names`` that give one file name (:func:`safe_name`);
    the message names both."""
    check_stems({n: safe_name(n) for n in names}, what, where)


def check_stems(stems: dict, what: str = "", where: str = "") -> None:
    """Refuse two keys of ``stems`` (key -> file stem) that share a stem; the message names
    both. A key is a name (``what`` says of what: "bases") or a tuple of labels and names,
    ("case", "c1", "robot", "ur_like", "base", "A")."""
    seen: dict[str, object] = {}
    for name, stem in stems.items():
        if stem in seen:
            raise NameClash(f"{where}{what + ' ' if what else ''}{_shown(seen[stem])} and {_shown(name)} give "
                            f"the same file name {stem!r} (in file names, letters, digits and . _ - + are kept "
                            f"and any other character becomes _); rename one")
        seen[stem] = name


def _shown(n) -> str:
    """A name, or a key of labels and names ("case", "c1", "base", "A") as "case 'c1', base 'A'"."""
    from .case_input import short_repr

    if isinstance(n, tuple):
        return ", ".join(f"{label} {short_repr(value)}" for label, value in zip(n[::2], n[1::2]))
    return short_repr(n)


__all__ = ["MAX_NAME_CHARS", "NameClash", "check_distinct", "check_stems", "joined", "run_stem", "safe_name"]
