"""STEP files in and out (ISO 10303-21, through OpenCASCADE's XCAF reader and writer).

A STEP assembly becomes one ``Part`` per solid, named from the file's product names
(docs/cad.md): a part's name is its product's, else its instance's, else ``part_N``; a
product with several solids gives NAME, NAME_2, ... . Units come from the file: the reader
converts them to metres (an inch file reads as 0.0254 m an inch).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from OCP.collections import Sequence_TDF_Label
from OCP.IFSelect import IFSelect_RetDone
from OCP.Interface import Interface_Static
from OCP.STEPCAFControl import STEPCAFControl_Reader, STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_AsIs
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDF import TDF_Label
from OCP.TDocStd import TDocStd_Document
from OCP.TopAbs import TopAbs_SOLID
from OCP.TopLoc import TopLoc_Location
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_DocumentTool, XCAFDoc_ShapeTool

from ..atomic import atomic_path
from .occ import explore

# A STEP file ends with this line (ISO 10303-21, 5.2); without it the file was cut short,
# and OCCT would read what it could without saying so.
_END = b"END-ISO-10303-21;"
# The units a written file may be in (the STEP names OCCT's writer takes).
WRITE_UNITS = {"m": "M", "mm": "MM", "inch": "INCH"}
# A name the case files accept as a scene object (weldcpp.file_names' rule for names).
_NAME_CHARS = re.compile(r"[^A-Za-z0-9_.-]+")


class CadError(ValueError):
    """A STEP file that cannot be read, or holds no solid."""


@dataclass(frozen=True)
class Part:
    """One solid of an assembly, placed in the assembly's frame, with its name."""

    name: str
    solid: object  # TopoDS_Solid, metres


def _document() -> TDocStd_Document:
    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(doc)
    XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 1.0)  # the document's unit: the metre
    return doc


def _name(label: TDF_Label) -> str:
    attr = TDataStd_Name()
    if not label.FindAttribute(TDataStd_Name.GetID_s(), attr):
        return ""
    return _NAME_CHARS.sub("_", attr.Get().ToExtString()).strip("_.-")


def _walk(label: TDF_Label, location: TopLoc_Location, name: str, found: list) -> None:
    """Collect (name, solid) under ``label``: an assembly's components, each placed by its
    own and its parents' locations; a part's solids."""
    if XCAFDoc_ShapeTool.IsAssembly_s(label):
        components = Sequence_TDF_Label()
        XCAFDoc_ShapeTool.GetComponents_s(label, components, False)
        for i in range(1, components.Length() + 1):
            component = components.Value(i)
            referred = TDF_Label()
            XCAFDoc_ShapeTool.GetReferredShape_s(component, referred)
            placed = location.Multiplied(XCAFDoc_ShapeTool.GetLocation_s(component))
            _walk(referred, placed, _name(referred) or _name(component), found)
        return
    shape = XCAFDoc_ShapeTool.GetShape_s(label).Moved(location)
    for solid in explore(shape, TopAbs_SOLID):
        found.append((name or _name(label), solid))


def _unique(names: list[str]) -> list[str]:
    out, seen = [], {}
    for i, n in enumerate(names, 1):
        n = n or f"part_{i}"
        seen[n] = seen.get(n, 0) + 1
        out.append(n if seen[n] == 1 else f"{n}_{seen[n]}")
    return out


def read_step(path: str | Path) -> list[Part]:
    """The solids of a STEP file, in metres, named (module docstring).

    Raises CadError for a missing, truncated or unreadable file and for one without a solid.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise CadError(f"{path}: cannot read the STEP file ({e.strerror or e})") from None
    if not data.lstrip().startswith(b"ISO-10303-21;"):
        raise CadError(f"{path}: not a STEP file (it does not start with ISO-10303-21;)")
    if _END not in data[-4096:]:
        raise CadError(f"{path}: the STEP file is truncated (it does not end with END-ISO-10303-21;)")
    reader = STEPCAFControl_Reader()
    reader.SetNameMode(True)
    if reader.ReadFile(str(path)) != IFSelect_RetDone:
        raise CadError(f"{path}: OpenCASCADE cannot read this STEP file")
    doc = _document()
    if not reader.Transfer(doc):
        raise CadError(f"{path}: OpenCASCADE read the STEP file but could not make shapes of it")
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    roots = Sequence_TDF_Label()
    tool.GetFreeShapes(roots)
    found: list = []
    for i in range(1, roots.Length() + 1):
        _walk(roots.Value(i), TopLoc_Location(), "", found)
    if not found:
        raise CadError(f"{path}: the STEP file holds no solid (an empty assembly, or surfaces only)")
    names = _unique([n for n, _ in found])
    return [Part(n, s) for n, (_, s) in zip(names, found)]


def write_step(parts: list[Part], path: str | Path, unit: str = "mm") -> None:
    """Write ``parts`` (metres) as a STEP assembly of named products, in ``unit`` ("m",
    "mm" or "inch"). The file is written whole or not at all (a temporary file renamed)."""
    if unit not in WRITE_UNITS:
        raise CadError(f"unit: expected one of {', '.join(WRITE_UNITS)}, got {unit!r}")
    doc = _document()
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    for part in parts:
        label = tool.AddShape(part.solid, False)
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(part.name))
    writer = STEPCAFControl_Writer()  # its first construction initialises the STEP statics
    writer.SetNameMode(True)
    Interface_Static.SetCVal_s("write.step.unit", WRITE_UNITS[unit])
    if not writer.Transfer(doc, STEPControl_AsIs):
        raise CadError(f"{path}: OpenCASCADE could not translate the parts to STEP")
    with atomic_path(path) as tmp:
        if writer.Write(str(tmp)) != IFSelect_RetDone:
            raise CadError(f"{path}: OpenCASCADE could not write the STEP file")
