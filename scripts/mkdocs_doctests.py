"""A griffe extension for the API pages (mkdocs.yml): the doctests in quasigrasp's docstrings
become ``pycon`` code blocks, so that they render as code (and their output, ``[...]`` lists
and all, is not read as Markdown), and Sphinx roles (``:func:`name```) plain code. A doctest
is a run of lines from one starting with ``>>>`` to the next blank line, as the doctest module
reads it."""

from __future__ import annotations

import re
from typing import Any

import griffe

#: a Sphinx cross-reference role, :func:`~quasigrasp.x` (Markdown shows it as code)
_ROLE = re.compile(r":(?:func|class|mod|meth|data|attr|exc|obj|ref):`~?([^`]+)`")


def fence_doctests(text: str) -> str:
    """``text`` with every doctest wrapped in a fenced ``pycon`` block (at its own indentation)."""
    lines, out, i = text.splitlines(), [], 0
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith(">>>"):
            indent = line[: len(line) - len(line.lstrip())]
            if out and out[-1].strip():
                out.append("")
            out.append(f"{indent}```pycon")
            while i < len(lines) and lines[i].strip():
                out.append(lines[i])
                i += 1
            out.append(f"{indent}```")
            out.append("")
            continue
        out.append(line)
        i += 1
    while out and not out[-1].strip():
        out.pop()
    return "\n".join(out)


class DoctestFences(griffe.Extension):
    def on_object(self, *, obj: griffe.Object, loader: Any = None, **kwargs: Any) -> None:
        if obj.docstring is None:
            return
        text = _ROLE.sub(r"`\1`", obj.docstring.value)
        obj.docstring.value = fence_doctests(text) if ">>>" in text else text
