"""No import circle in memsyn_cli (issue 21, item 12): every `import` and `from ... import`, at the
top of a module or inside a function, is an edge of the module graph; the graph must be acyclic.
A circle is a design smell (two modules that are one concept, or a constant at the wrong level)
and a trap (a module that imports half-initialised). Importing a submodule also runs its
package's __init__, but that is not an edge: the package and its parts are one unit."""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

import memsyn_cli

ROOT = Path(memsyn_cli.__file__).resolve().parent


def modules() -> dict[str, Path]:
    out = {}
    for f in ROOT.rglob("*.py"):
        parts = list(f.relative_to(ROOT.parent).with_suffix("").parts)
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


def imported(node: ast.AST, package: str) -> list[str]:
    """The dotted names an import statement may bring in: the module, and each name as a submodule."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if isinstance(node, ast.ImportFrom):
        base = node.module or ""
        if node.level:  # relative: from the module's package up
            up = package.split(".")[: len(package.split(".")) - node.level + 1]
            base = ".".join(up + ([base] if base else []))
        return [f"{base}.{a.name}" for a in node.names] + [base]
    return []


def import_graph() -> nx.DiGraph:
    mods = modules()
    g = nx.DiGraph()
    g.add_nodes_from(mods)
    for name, f in mods.items():
        package = name if f.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            names = imported(node, package)
            if isinstance(node, ast.ImportFrom) and any(n in mods for n in names[:-1]):
                names = [n for n in names[:-1] if n in mods]  # `from pkg import submodule`: the submodule only
            for n in names:
                while n and n not in mods:  # memsyn_cli.x.f -> memsyn_cli.x
                    n = n.rpartition(".")[0]
                if n and n != name:
                    g.add_edge(name, n)
    return g


def test_the_graph_sees_a_circle_when_there_is_one():
    g = nx.DiGraph([("memsyn_cli.a", "memsyn_cli.b"), ("memsyn_cli.b", "memsyn_cli.a")])
    assert list(nx.simple_cycles(g))
    g = import_graph()  # and it is the real graph: known edges are in it
    assert g.has_edge("memsyn_cli.entry", "memsyn_cli.cli")
    assert g.has_edge("memsyn_cli.batch", "memsyn_cli.sweep")
    assert g.has_edge("memsyn_cli.export.files", "memsyn_cli.limits")
    assert len(g) > 100


def test_no_import_circle_in_memsyn_cli():
    """Red until layout/build.py takes GDS_LIMIT_UM from memsyn_cli.limits and export/report.py its
    figures from export.pictures (files owned by other engineers: the lead applies those two lines)."""
    cycles = sorted(nx.simple_cycles(import_graph()))
    assert not cycles, "import circles:\n" + "\n".join(" -> ".join(c) for c in cycles)
