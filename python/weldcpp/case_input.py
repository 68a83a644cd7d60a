"""Reading a case file and the files it names, defensively (issue 16): a case file is
input from anywhere, so every way it can be wrong ends in a :class:`CaseError` naming the
file (and the field), with a message of bounded size, before anything large is
allocated or anything can block.

- The case file must be a regular UTF-8 text file of at most ``MAX_CASE_FILE_BYTES``
  (a FIFO or a device would block or never end; UTF-16 and binary files are named as such).
- YAML nesting deeper than ``MAX_NESTING`` is refused while parsing (no RecursionError), and
  so is a key given twice in one mapping (YAML would silently keep the last).
- Values are shown through :func:`short_repr`, which never walks more than a few items of
  a few levels: a YAML alias bomb (a billion laughs) stays a few shared objects in memory,
  and its error message must not expand it.
- A mesh path must name a regular file (not a FIFO, a device, a folder, or a file of
  /proc, /sys or /dev) of at most ``MAX_MESH_BYTES``.
- A mesh path is resolved against the case file's folder and must stay in it or below
  (issue 30: a shared case file could otherwise read any file the user can, and copy it
  into the controller files or a 3D page), unless the user allows it: the commands'
  ``--allow-outside-meshes``, which sets ``WELDCPP_ALLOW_OUTSIDE_MESHES=1`` (the variable
  is the switch, so that worker processes see it too).
"""

from __future__ import annotations

import os
import reprlib
import stat
from pathlib import Path

import yaml

MAX_CASE_FILE_BYTES = 4 * 1024 * 1024  # the bundled cases are a few kB
MAX_NESTING = 32  # the schema itself is 7 levels deep
MAX_MESH_BYTES = 256 * 1024 * 1024  # a detailed workpiece mesh is a few MB
MAX_MESSAGE_CHARS = 4000  # a whole error message (at most MAX_ERROR_LINES lines of a few fields)
MAX_ERROR_LINES = 20
MAX_VALUE_CHARS = 80  # one value quoted in a message
_SPECIAL_TREES = ("/proc", "/sys", "/dev")
ALLOW_OUTSIDE_MESHES = "WELDCPP_ALLOW_OUTSIDE_MESHES"  # "1": a case's meshes may lie anywhere  # pseudo-files: sizes that lie, reads that block

_BOMS = {b"\xff\xfe\x00\x00": "UTF-32", b"\x00\x00\xfe\xff": "UTF-32", b"\xff\xfe": "UTF-16",
         b"\xfe\xff": "UTF-16"}


class CaseError(ValueError):
    """A case file that cannot be read or is invalid; the message names the file and field."""


_repr = reprlib.Repr()
_repr.maxlevel, _repr.maxlist, _repr.maxtuple, _repr.maxdict = 2, 4, 4, 4
_repr.maxstring, _repr.maxother, _repr.maxlong = MAX_VALUE_CHARS, MAX_VALUE_CHARS, 40


def short_repr(value) -> str:
    """A repr of at most ``MAX_VALUE_CHARS`` characters that looks at no more than a few
    items of two levels, whatever the size, depth or sharing of ``value``."""
    text = _repr.repr(value)
    return text if len(text) <= MAX_VALUE_CHARS else text[:MAX_VALUE_CHARS - 3] + "..."


def bounded(message: str, limit: int = MAX_MESSAGE_CHARS) -> str:
    """``message`` cut to ``limit`` characters (messages quoting a library's text)."""
    return message if len(message) <= limit else message[:limit - 3] + "..."


class _UniqueKeys:
    """A constructor mixin: a key given twice in one mapping is an error (YAML would
    silently keep its last value)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if isinstance(key_node, yaml.ScalarNode) and key_node.tag != "tag:yaml.org,2002:merge":
                    key = (key_node.tag, key_node.value)
                    if key in seen:
                        mark = key_node.start_mark
                        raise yaml.YAMLError(f"key {short_repr(key_node.value)} given twice in one mapping "
                                             f"(line {mark.line + 1})")
                    seen.add(key)
        return super().construct_mapping(node, deep)


# libyaml's loader when PyYAML has it (ten times faster), else PyYAML's own; both safe.
class _Loader(_UniqueKeys, getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    pass


def _check_nesting(text: str) -> None:
    """Refuse nesting deeper than MAX_NESTING from the parser's events, before composing:
    the composers recurse once per level (RecursionError in PyYAML's, no check at all in
    libyaml's Cython one). The event parsers themselves keep an explicit stack."""
    depth = 0
    for event in yaml.parse(text, Loader=_Loader):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_NESTING:
                mark = event.start_mark
                raise yaml.YAMLError(f"nesting deeper than {MAX_NESTING} levels at line {mark.line + 1}, "
                                     f"column {mark.column + 1}")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def _read_bytes(file: Path, limit: int, what: str) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes. Opened non-blocking and
    checked on the open descriptor, so a FIFO or a device can neither block nor stream."""
    try:
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY | getattr(os, "O_CLOEXEC", 0))
    except (OSError, ValueError) as e:  # ValueError: a NUL byte in the path
        raise CaseError(f"{file}: cannot read the {what} ({getattr(e, 'strerror', None) or e})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise CaseError(f"{file}: cannot read the {what}: {_kind(st.st_mode)}, expected a regular file")
        if st.st_size > limit:
            raise CaseError(f"{file}: the {what} is too large ({st.st_size} bytes; at most {limit})")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(limit + 1)
    except OSError as e:
        raise CaseError(f"{file}: cannot read the {what} ({e.strerror})") from None
    finally:
        os.close(fd)
    if len(data) > limit:  # it grew after fstat
        raise CaseError(f"{file}: the {what} is too large (more than {limit} bytes)")
    return data


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return f"it is {name}"
    return "it is not a regular file"


def _decode(file: Path, data: bytes) -> str:
    for bom, name in _BOMS.items():
        if data.startswith(bom):
            raise CaseError(f"{file}: the case file is {name} encoded; save it as UTF-8")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CaseError(f"{file}: not a UTF-8 text file (byte 0x{data[e.start]:02x} at offset {e.start}; "
                        f"a binary file?)") from None


def read_case_data(file: Path):
    """The parsed YAML of a case file (any type: the caller checks it is a mapping)."""
    text = _decode(file, _read_bytes(file, MAX_CASE_FILE_BYTES, "case file"))
    try:
        _check_nesting(text)
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as e:
        raise CaseError(bounded(f"{file}: not valid YAML: {e}")) from None
    except (ValueError, TypeError, OverflowError, RecursionError) as e:
        # PyYAML's constructors raise these for values that parse but do not convert:
        # a date such as 2001-02-30, an integer of more than 4300 digits.
        raise CaseError(bounded(f"{file}: not valid YAML: {type(e).__name__}: {e}")) from None


def outside_meshes_allowed() -> bool:
    """Whether the user allowed case files' meshes outside their folder (module docstring)."""
    return os.environ.get(ALLOW_OUTSIDE_MESHES, "") == "1"


def check_mesh_file(case_file: Path, field: str, raw: str) -> Path:
    """The resolved mesh path of ``raw`` (relative to the case file), checked to lie in the
    case file's folder (unless allowed) and to be a regular file of a sane size; the error
    names the case file and ``field``."""
    where = f"{case_file}: {field}"
    if "\0" in raw or not raw.strip():
        raise CaseError(f"{where}: expected a mesh file path, got {short_repr(raw)}")
    try:
        path = (case_file.parent / raw).resolve()
        folder = case_file.parent.resolve()
        # Before stat: a refused path tells nothing of the files outside the folder.
        if not path.is_relative_to(folder) and not outside_meshes_allowed():
            raise CaseError(f"{where}: mesh file {short_repr(raw)} ({short_repr(str(path))}) is outside the case "
                            f"file's folder {short_repr(str(folder))}; put it there or below, or allow it with "
                            f"--allow-outside-meshes ({ALLOW_OUTSIDE_MESHES}=1)")
        st = path.stat()
    except FileNotFoundError:
        raise CaseError(f"{where}: mesh file {short_repr(raw)} does not exist ({short_repr(str(path))})") from None
    except (OSError, RuntimeError) as e:  # RuntimeError: a symlink loop on older Pythons
        raise CaseError(f"{where}: cannot read mesh file {short_repr(raw)} "
                        f"({getattr(e, 'strerror', None) or e})") from None
    if any(str(path) == t or str(path).startswith(t + "/") for t in _SPECIAL_TREES):
        raise CaseError(f"{where}: mesh file {short_repr(raw)} is a system pseudo-file ({path}); "
                        f"expected a mesh file")
    if not stat.S_ISREG(st.st_mode):
        raise CaseError(f"{where}: mesh file {short_repr(raw)}: {_kind(st.st_mode)}, expected a regular file")
    if st.st_size == 0:
        raise CaseError(f"{where}: mesh file {short_repr(raw)} is empty")
    if st.st_size > MAX_MESH_BYTES:
        raise CaseError(f"{where}: mesh file {short_repr(raw)} is too large ({st.st_size} bytes; "
                        f"at most {MAX_MESH_BYTES})")
    return path
