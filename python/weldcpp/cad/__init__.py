"""CAD in (docs/cad.md): a STEP assembly read as named solids (``read_step``), the fillet
seams found on its B-rep (``find_seams``), each solid tessellated for the collision scene,
and a case file written from them (``write_case``). It produces the same scene objects and
``Seam``s as a hand-written case file, so nothing downstream knows where a seam came from.

OpenCASCADE comes through the OCP binding (the ``cadquery-ocp-novtk`` wheel), imported
only here: ``import weldcpp`` does not load it.
"""

import importlib

# Each public name and its module: imported on first use, so that the CLI, which adds the
# ``seams`` command from weldcpp.cad.command, does not load OpenCASCADE at every start.
_WHERE = {"write_case": "case_file", "case_parts": "from_case", "SeamCandidate": "seam_finder",
          "find_seams": "seam_finder", "CadError": "step_file", "Part": "step_file", "read_step": "step_file",
          "write_step": "step_file", "triangles": "tessellation", "write_stl": "tessellation"}
__all__ = ["CadError", "Part", "SeamCandidate", "case_parts", "find_seams", "read_step", "triangles", "write_case",
           "write_step", "write_stl"]  # the keys of _WHERE


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
