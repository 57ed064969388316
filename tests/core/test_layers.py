"""The analysis core stands on its own: it imports nothing above it (checked on the source,
imports inside functions included), and importing the package compiles nothing."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import quasigrasp

PACKAGE = Path(quasigrasp.__file__).resolve().parent

#: what the core may import from quasigrasp (everything else is a layer above it)
CORE_MAY_IMPORT = {"quasigrasp.core", "quasigrasp.tolerances", "quasigrasp.validation", "quasigrasp.lp._simplex",
                   "quasigrasp.lp.highs", "quasigrasp.lp.problem"}


def _imports(path: Path, package: str) -> set[str]:
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {m for m in out if m.startswith("quasigrasp")}


def test_core_imports_only_the_layers_below() -> None:
    files = sorted((PACKAGE / "core").glob("*.py"))
    assert len(files) >= 5
    bad = {}
    for f in files:
        mods = _imports(f, "quasigrasp.core")
        wrong = {m for m in mods if not any(m == a or m.startswith(a + ".") for a in CORE_MAY_IMPORT)}
        if wrong:
            bad[f.name] = sorted(wrong)
    assert not bad, bad


def test_lp_simplex_is_below_the_analyses() -> None:
    mods = _imports(PACKAGE / "lp" / "_simplex.py", "quasigrasp.lp")
    assert mods == {"quasigrasp.core.jit", "quasigrasp.tolerances"}, mods  # its tolerances live in the one policy


def test_import_compiles_nothing_and_loads_no_numba() -> None:
    code = ("import sys, quasigrasp, quasigrasp.batch_kernels, quasigrasp.closure, quasigrasp.motion\n"
            "from quasigrasp.core import jit\nprint(jit.is_active(), 'numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "False False"
