"""Robot descriptions as ROS writes them, made into plain URDF files the engine (urdfdom)
reads: xacro files expanded with the ``xacro`` package, ``package://`` mesh URIs resolved
against ``ROS_PACKAGE_PATH`` or a package path given (``--package-path``), and every mesh
path made absolute, so that the copy works from the cache folder it is written to
(``weldcpp.cache``). The C++ side only reads plain paths, relative to the URDF's folder.

>>> path = weldcpp.urdf_sources.resolved(Path("arm.urdf.xacro"), package_path=["~/ws/src"])
"""

from __future__ import annotations

import hashlib
import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

from .atomic import write_text
from .cache import cache_root
from .file_names import safe_name

XACRO_SUFFIXES = (".xacro",)  # arm.xacro and arm.urdf.xacro
PACKAGE = "package://"
_PACKAGE_XML_DEPTH = 4  # how deep below a package path entry a package.xml is looked for


class SourceError(ValueError):
    """A xacro file that does not expand, or a mesh URI that does not resolve; one line."""


def is_xacro(path: Path) -> bool:
    return path.name.endswith(XACRO_SUFFIXES)


def package_dirs(package_path=None) -> list[Path]:
    """The folders packages are looked for in: ``package_path`` (a list, or one string of
    folders joined by ':'), then ``ROS_PACKAGE_PATH``'s."""
    out = []
    for entry in ([package_path] if isinstance(package_path, str) else list(package_path or [])) + \
            [os.environ.get("ROS_PACKAGE_PATH", "")]:
        out += [Path(p).expanduser() for p in str(entry).split(os.pathsep) if p.strip()]
    return out


def _package_name(xml: Path) -> str | None:
    try:
        return (ET.parse(xml).getroot().findtext("name") or "").strip() or None
    except (OSError, ET.ParseError):
        return None


def find_package(name: str, dirs: list[Path]) -> Path | None:
    """A package's folder as ROS finds it: a folder holding a package.xml that names it (or
    a folder of that name), in or below one of ``dirs``, the first entry first."""
    for d in dirs:
        if (d / name).is_dir():
            return d / name
        if d.name == name and d.is_dir():
            return d
        for depth in range(1, _PACKAGE_XML_DEPTH + 1):
            for xml in sorted(d.glob("/".join(["*"] * depth) + "/package.xml")):
                if _package_name(xml) == name:
                    return xml.parent
    return None


def resolve_uri(uri: str, base_dir: Path, dirs: list[Path]) -> Path:
    """The file of a mesh ``filename``: package://PKG/REL, file://ABS or a path relative to
    ``base_dir``; SourceError naming the URI when the package or the file is missing."""
    if uri.startswith(PACKAGE):
        name, _, rel = uri[len(PACKAGE):].partition("/")
        pkg = find_package(name, dirs)
        if pkg is None:
            where = ", ".join(map(str, dirs)) or "nothing: ROS_PACKAGE_PATH is unset and no --package-path given"
            raise SourceError(f"mesh {uri!r}: no package {name!r} in ROS_PACKAGE_PATH or --package-path (searched "
                              f"{where})")
        path = pkg / rel
    elif uri.startswith("file://"):
        path = Path(uri[len("file://"):])
    else:
        path = base_dir / uri
    if not path.is_file():
        raise SourceError(f"mesh {uri!r}: no such file {path}")
    return path.resolve()


def expand_xacro(path: Path) -> str:
    """The URDF text of a xacro file (its $(find PKG) through ROS_PACKAGE_PATH)."""
    try:
        import xacro
    except ImportError:
        raise SourceError(f"{path}: a xacro file needs the 'xacro' package (pip install xacro)") from None
    try:
        return xacro.process_file(str(path)).toxml()
    except Exception as e:  # noqa: BLE001 - xacro raises XacroException, NameError, OSError, ExpatError...
        raise SourceError(f"{path}: xacro cannot expand it ({type(e).__name__}: {e})") from None


def absolute_meshes(root: ET.Element, base_dir: Path, dirs: list[Path], where: str) -> None:
    """Every mesh filename of ``root`` made an absolute path. A visual mesh that does not
    resolve is left as written: the engine reads collision shapes only."""
    for link in root.iterfind("link"):
        for kind in ("collision", "visual"):
            for mesh in link.iterfind(f"{kind}/geometry/mesh"):
                uri = mesh.get("filename", "")
                try:
                    mesh.set("filename", str(resolve_uri(uri, base_dir, dirs)))
                except SourceError as e:
                    if kind == "collision":
                        raise SourceError(f"{where}: link '{link.get('name')}': {e}") from None


def needs_resolving(path: Path) -> bool:
    """A xacro file, or a URDF with a package:// URI (urdfdom cannot read those)."""
    if is_xacro(path):
        return True
    try:
        return PACKAGE in path.read_text(errors="replace")
    except OSError:
        return False


def read_root(path: Path, package_path=None) -> ET.Element:
    """The URDF of ``path`` (xacro expanded) with absolute mesh paths."""
    text = expand_xacro(path) if is_xacro(path) else None
    try:
        root = ET.fromstring(text) if text is not None else ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise SourceError(f"{path}: cannot read the URDF ({e})") from None
    absolute_meshes(root, path.parent, package_dirs(package_path), str(path))
    return root


def write_copy(root: ET.Element, what: str, name: str, key) -> Path:
    """``root`` written once into the cache (sub-folder ``what``, named by a digest of its
    text and ``key``) as NAME.urdf; its path."""
    text = ET.tostring(root, encoding="unicode")
    digest = hashlib.sha256(json.dumps([text, key], default=str).encode()).hexdigest()[:20]
    path = cache_root() / what / digest / f"{safe_name(name)}.urdf"  # issue 30: a robot's name is not a path
    if not path.is_file():  # atomically: workers of one run may race here
        write_text(path, text, cache_root())
    return path


def resolved(path: Path, package_path=None) -> Path:
    """A plain URDF for ``path``: itself when it needs nothing, else a resolved copy in the
    cache (xacro expanded, package:// URIs resolved, every mesh path absolute)."""
    if not needs_resolving(path):
        return path
    root = read_root(path, package_path)
    return write_copy(root, "resolved_urdf", path.name.split(".")[0] or "robot", str(path))


__all__ = ["SourceError", "absolute_meshes", "expand_xacro", "find_package", "is_xacro", "needs_resolving",
           "package_dirs", "read_root", "resolve_uri", "resolved", "write_copy"]
