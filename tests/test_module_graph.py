"""The package's import structure, read from its sources with ``ast``: the intra-package
import graph (module-level and function-level imports alike; not those under ``if
TYPE_CHECKING:``, which never run) has no cycle, no module imports another's underscore
names (``_core``, the compiled extension, is a module and is allowed), and the study
loads without the viewer or Dask (issue: the study code as a package)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = "weldcpp"
ROOT = Path(__file__).resolve().parents[1] / "python" / PACKAGE


def _module_name(path: Path) -> str:
    parts = [PACKAGE, *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


SOURCES = {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}
PACKAGES = {_module_name(p) for p in ROOT.rglob("__init__.py")}


def _is_type_checking(node: ast.AST) -> bool:
    t = node.test if isinstance(node, ast.If) else None
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def _nodes(tree: ast.AST):
    """Every node, leaving out the bodies of ``if TYPE_CHECKING:`` (their else runs)."""
    stack = [tree]
    while stack:
        node = stack.pop()
        yield node
        if _is_type_checking(node):
            stack.extend(node.orelse)
        else:
            stack.extend(ast.iter_child_nodes(node))


def _base(module: str, node: ast.ImportFrom) -> str:
    """The absolute module a ``from ... import`` reads from."""
    if not node.level:
        return node.module or ""
    package = module if module in PACKAGES else module.rpartition(".")[0]
    parts = package.split(".")
    parts = parts[:len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


def _scan(module: str):
    """(modules this one imports, its underscore-name uses of other modules)."""
    tree = ast.parse(SOURCES[module].read_text(), str(SOURCES[module]))
    edges, bad, bound = set(), [], {}  # bound: local name -> the package module it names
    for node in _nodes(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith(PACKAGE + ".") or a.name == PACKAGE:
                    edges.add(a.name)
                    if a.asname:
                        bound[a.asname] = a.name
        elif isinstance(node, ast.ImportFrom):
            base = _base(module, node)
            if not (base == PACKAGE or base.startswith(PACKAGE + ".")):
                continue
            for a in node.names:
                sub = f"{base}.{a.name}"
                if sub in SOURCES or sub == f"{PACKAGE}._core":
                    edges.add(sub)
                    bound[a.asname or a.name] = sub
                    continue
                edges.add(base)
                if a.name.startswith("_") and not a.name.startswith("__"):
                    bad.append(f"{module}:{node.lineno} imports {a.name} from {base}")
    for node in _nodes(tree):  # module._name, the module imported under a name
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in bound
                and node.attr.startswith("_") and not node.attr.startswith("__")
                and bound[node.value.id] != f"{PACKAGE}._core"):
            bad.append(f"{module}:{node.lineno} uses {bound[node.value.id]}.{node.attr}")
    return {e for e in edges if e in SOURCES and e != module}, bad


GRAPH, BAD = {}, []
for _m in SOURCES:
    GRAPH[_m], _bad = _scan(_m)
    BAD += _bad


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, on, stack, out = {}, {}, set(), [], []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_graph_is_read():
    # The scan sees what it should: a module-level import, a function-level one, a package.
    assert "weldcpp.study.plan" in GRAPH["weldcpp.study.aggregate"]
    assert "weldcpp.study.dynamics" in GRAPH["weldcpp.tables"]  # inside dynamics_table
    assert "weldcpp.study" in GRAPH["weldcpp.report"]


def test_no_import_cycles():
    assert _cycles(GRAPH) == []


def test_no_underscore_names_across_modules():
    assert BAD == []


def test_the_study_loads_without_the_viewer_or_dask():
    code = "import sys, weldcpp.study; print('\\n'.join(sorted(sys.modules)))"
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    heavy = ("weldcpp.viewer", "viser", "dask", "distributed")
    assert [m for m in loaded if any(m == h or m.startswith(h + ".") for h in heavy)] == []


@pytest.mark.parametrize("name", ["plan", "aggregate", "compare"])
def test_the_package_names_the_stage_functions(name):
    # weldcpp.study.plan (and aggregate, compare) is the function, as before the package,
    # though a stage module has the same name.
    import weldcpp.study

    assert callable(getattr(weldcpp.study, name)) and not isinstance(getattr(weldcpp.study, name), type(sys))
    assert sys.modules[f"weldcpp.study.{name}"].__name__ == f"weldcpp.study.{name}"


def test_the_cli_starts_without_opencascade():
    # issue 29: `weldcpp seams` is a command of every CLI start; OpenCASCADE (0.8 s to load)
    # is imported only when it runs (weldcpp.cad's names are imported on first use).
    code = "import sys, weldcpp.cli; weldcpp.cli.build_parser(); print('\\n'.join(sorted(sys.modules)))"
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert "weldcpp.cad.command" in loaded
    assert [m for m in loaded if m == "OCP" or m.startswith("OCP.")] == []
