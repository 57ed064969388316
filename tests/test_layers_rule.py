"""The package's layers, and the rule that keeps them (checked on the source).

``LAYERS`` below, bottom first, is the documentation: each layer names the modules and
packages it holds. The rule:

* every module of ``src/quasigrasp`` belongs to exactly one layer (the longest entry that
  names it or a package above it; the entry ``quasigrasp`` alone names only the package's own
  ``__init__``, so that a new top-level module has to be placed here);
* a module imports only from its own layer or the layers below it;
* there is no import cycle at all, not even through imports inside functions.

What counts as an import: every ``import`` and ``from ... import`` statement of the module,
wherever it is - at the top, inside a function or method, under ``try`` or ``if``, and also
under ``if TYPE_CHECKING:`` (a type named there is still a dependency of the source; the
layering is about the source, not about what happens to run). ``from package import name``
is an import of the submodule ``package.name`` when there is one, else of ``package``.
Importing ``a.b.c`` also runs the ``__init__`` of ``a`` and ``a.b``; that is not counted as
an edge (every package ``__init__`` is itself a module checked like the others). Imports by
name at run time (``importlib.import_module``) are not seen: the command line loads its
subcommands that way, downwards, from ``quasigrasp.cli.COMMANDS``.

``PENDING`` lists, with the reason, the edges that break the rule today and are waiting for
the owner of the file they are in; the rule holds for everything else, and a pending edge
that has gone must be struck from the list (``test_pending_edges_still_exist``).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import quasigrasp

PACKAGE = Path(quasigrasp.__file__).resolve().parent
ROOT = "quasigrasp"

#: (what the layer is, the modules and packages in it), bottom first
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    ("foundations: tolerances, input validation, writing output files in one piece, fast frozen records",
     ("quasigrasp.tolerances", "quasigrasp.validation", "quasigrasp.atomic", "quasigrasp.frozen")),
    ("numerics: the analysis core (compiled or interpreted), the LP kernels it calls, normalisation",
     ("quasigrasp.core", "quasigrasp.lp._simplex", "quasigrasp.lp.highs", "quasigrasp.lp.problem",
      "quasigrasp.normalization")),
    ("the LP engines behind one interface",
     ("quasigrasp.lp",)),
    ("the grasp model: grasps, shapes and contacts, hands and their kinematics",
     ("quasigrasp.grasp", "quasigrasp.geometry", "quasigrasp.hand", "quasigrasp.conventions")),
    ("the analyses: closure, motion (with the classical approach and the second-order check), "
     "the batch kernels, their one result convention, friction, exact answers",
     ("quasigrasp.results", "quasigrasp.closure", "quasigrasp.motion", "quasigrasp.batch_kernels",
      "quasigrasp.friction", "quasigrasp.exact")),
    ("every analysis of one grasp, and text reports",
     ("quasigrasp.analysis", "quasigrasp.report")),
    ("the simulator and the drawings",
     ("quasigrasp.simulation", "quasigrasp.plotting")),
    ("files: grasp files, hand sections, scenes, batch records, their JSON errors",
     ("quasigrasp.files",)),
    ("the public API (import quasigrasp as qg) and batch analysis",
     (ROOT, "quasigrasp.batch")),
    ("the paper's reproduction: examples, timing experiment, simulation study",
     ("quasigrasp.reproduction",)),
    ("the command line",
     ("quasigrasp.cli", "quasigrasp.__main__")),
]

#: edges that break the rule today: (importer, imported) -> why, and who can remove it
PENDING: dict[tuple[str, str], str] = {}


# ------------------------------------------------------------------------------ the graph
def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


MODULES = _modules()


def _resolve(importer: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = importer.split(".") if is_package else importer.split(".")[:-1]
    base = base[: len(base) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def imports_in(tree: ast.AST, importer: str, is_package: bool) -> set[str]:
    """The modules of the package imported by any statement of ``tree`` (the source of ``importer``)."""
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(importer, is_package, node)
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                out.add(sub if sub in MODULES else target)
    return {m for m in out if m == ROOT or m.startswith(ROOT + ".")} - {importer}


def imports_of(name: str) -> set[str]:
    """The modules of the package that module ``name`` imports (every import statement)."""
    path = MODULES[name]
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    return imports_in(tree, name, path.name == "__init__.py")


GRAPH = {name: imports_of(name) for name in MODULES}


def layer_of(module: str) -> int | None:
    best: tuple[int, int] | None = None  # (length of the entry, layer)
    for index, (_, entries) in enumerate(LAYERS):
        for entry in entries:
            hit = module == entry if entry == ROOT else (module == entry or module.startswith(entry + "."))
            if hit and (best is None or len(entry) > best[0]):
                best = (len(entry), index)
    return None if best is None else best[1]


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle through each strongly connected component of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                components.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    cycles = []
    for comp in components:  # a shortest cycle back to the component's first module
        members, start = set(comp), comp[0]
        paths = {start: [start]}
        frontier = [start]
        found = None
        while frontier and found is None:
            nxt = []
            for v in frontier:
                for w in sorted(graph[v] & members):
                    if w == start:
                        found = [*paths[v], start]
                        break
                    if w not in paths:
                        paths[w] = [*paths[v], w]
                        nxt.append(w)
                if found:
                    break
            frontier = nxt
        cycles.append(found or comp)
    return cycles


def _without_pending(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    return {a: {b for b in targets if (a, b) not in PENDING} for a, targets in graph.items()}


# ------------------------------------------------------------------------------ the tests
def test_every_module_is_in_one_layer() -> None:
    assert len(MODULES) > 40
    unplaced = sorted(m for m in MODULES if layer_of(m) is None)
    assert not unplaced, f"add these modules to LAYERS: {unplaced}"


def test_layer_entries_exist() -> None:
    missing = [e for _, entries in LAYERS for e in entries if e not in MODULES]
    assert not missing, missing


def test_no_import_cycles() -> None:
    cycles = _cycles(_without_pending(GRAPH))
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_imports_go_down_the_layers() -> None:
    bad = []
    for a, targets in sorted(_without_pending(GRAPH).items()):
        la = layer_of(a)
        for b in sorted(targets):
            lb = layer_of(b)
            if la is not None and lb is not None and lb > la:
                bad.append(f"{a} ({LAYERS[la][0].split(':')[0]}) imports {b} ({LAYERS[lb][0].split(':')[0]})")
    assert not bad, "imports up the layers:\n" + "\n".join(bad)


@pytest.mark.parametrize("edge", sorted(PENDING), ids=lambda e: f"{e[0]}->{e[1]}")
def test_pending_edges_still_exist(edge: tuple[str, str]) -> None:
    """Strike an edge from PENDING once it is gone; each one is a cycle or goes up a layer."""
    a, b = edge
    assert b in GRAPH[a], f"{a} no longer imports {b}: remove it from PENDING"
    la, lb = layer_of(a), layer_of(b)
    assert la is not None and lb is not None
    assert lb > la or a in GRAPH[b] or any(a in cycle for cycle in _cycles(GRAPH)), edge


def test_the_rule_sees_imports_inside_functions_and_type_checking() -> None:
    src = ("from typing import TYPE_CHECKING\n"
           "if TYPE_CHECKING:\n    from ..grasp import Grasp\n"
           "def f():\n    from ..files import grasp_file\n    import quasigrasp.cli\n"
           "    try:\n        from . import velocity\n    except ImportError:\n        pass\n")
    found = imports_in(ast.parse(src), "quasigrasp.motion.x", is_package=False)
    assert found == {"quasigrasp.grasp", "quasigrasp.files.grasp_file", "quasigrasp.cli", "quasigrasp.motion.velocity"}
    assert imports_in(ast.parse("from .json_input import parse_json"), "quasigrasp.files", True) == {
        "quasigrasp.files.json_input"}
    assert layer_of("quasigrasp") != layer_of("quasigrasp.batch_kernels")
    assert layer_of("quasigrasp.lp._simplex") < layer_of("quasigrasp.lp.fast")
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c", "a"]]
