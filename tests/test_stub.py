"""python/weldcpp/_core.pyi (design.md: ship a .pyi stub) describes the module as built:
every public class, function and method of weldcpp._core is in it, and nothing else.
Regenerate with: .venv/bin/pybind11-stubgen weldcpp._core -o python --numpy-array-use-type-var"""

import ast
from pathlib import Path

import weldcpp._core as core

STUB = Path(__file__).resolve().parents[1] / "python" / "weldcpp" / "_core.pyi"


def stub_names() -> set[str]:
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.ClassDef):
            names |= {f"{node.name}.{m.name}" for m in node.body if isinstance(m, ast.FunctionDef)
                      and not m.name.startswith("_")}
        if isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    return names - {"__all__"}


def module_names() -> set[str]:
    names = set()
    for name in dir(core):
        if name.startswith("_"):
            continue
        obj = getattr(core, name)
        names.add(name)
        if isinstance(obj, type):
            names |= {f"{name}.{m}" for m in vars(obj) if not m.startswith("_")}
    return names


def test_stub_matches_module():
    assert stub_names() == module_names()
