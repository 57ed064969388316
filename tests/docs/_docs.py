"""Running the documentation: every example in docs/*.md is executed, in the order it appears.

A page is cut into fenced blocks (a fence is a line starting with three backticks; fences are
never indented in these pages). What runs:

* ``pycon`` blocks: doctests (``>>>`` lines and their output), one namespace per page;
* ``console`` blocks: ``$ quasigrasp ...`` lines run through :func:`quasigrasp.cli.main` in this
  process, the lines after each (up to the next ``$``) its expected stdout then stderr, compared
  as a doctest's output (``...`` matches anything); ``$ quasigrasp ... > FILE`` writes stdout
  to FILE instead;
* a block preceded by a marker comment, ``<!-- KIND -->`` or ``<!-- KIND: FILE -->``: written
  to FILE (in the page's scratch directory, where every command and doctest of the page runs)
  and checked as KIND: ``grasp`` (a grasp file), ``scene`` (a scene file), ``batch`` (a batch
  file of grasps), ``analysis`` (one ``analyze --json`` object: the schema), ``batch-output``
  (results of ``batch``: the schema), ``json`` or ``yaml`` (parsed only);
* any other block (``sh``: installation commands; ``text``) is not run, and may not mention
  a ``quasigrasp`` command (so that none shown goes unchecked) unless it is ``text``.
"""

from __future__ import annotations

import doctest
import json
import re
import shlex
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
SCHEMAS = DOCS / "schema"
PAGES = sorted(DOCS.glob("*.md"))

_MARKER = re.compile(r"^<!--\s*([a-z-]+)(?::\s*(\S+))?\s*-->\s*$")
MARKER_KINDS = ("grasp", "scene", "batch", "analysis", "batch-output", "json", "yaml", "help")
#: info strings of blocks that run, and of blocks that only show text
RUN = ("pycon", "console")
SHOWN = ("sh", "text", "python", "json", "yaml", "jsonl")


@dataclass
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    info: str  # the fence's info string ("pycon", "console", "json", ...)
    text: str
    marker: str | None = None  # the kind of a marker comment just above the fence
    target: str | None = None  # its FILE

    @property
    def where(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line}"


def blocks(page: Path) -> list[Block]:
    """The fenced blocks of ``page``, with the marker comment (if any) on the line above each."""
    lines = page.read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("```"):
            info = line[3:].strip().split(" ")[0]
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            if j == len(lines):
                raise AssertionError(f"{page.name}:{i + 1}: unclosed fence")
            marker = target = None
            k = i - 1
            while k >= 0 and not lines[k].strip():
                k -= 1
            m = _MARKER.match(lines[k]) if k >= 0 else None
            if m:
                marker, target = m.group(1), m.group(2)
            out.append(Block(page, i + 1, info, "\n".join(lines[i + 1: j]) + "\n", marker, target))
            i = j + 1
        else:
            i += 1
    return out


@dataclass
class Command:
    argv: list[str]
    redirect: str | None
    expected: str
    line: int


def console_commands(block: Block) -> list[Command]:
    """The ``$ quasigrasp ...`` commands of a console block with their expected output."""
    cmds: list[Command] = []
    for offset, line in enumerate(block.text.splitlines(), start=block.line + 1):
        if line.startswith("$ "):
            words = shlex.split(line[2:])
            assert words and words[0] == "quasigrasp", f"{block.page.name}:{offset}: only quasigrasp commands run"
            redirect = None
            if len(words) >= 3 and words[-2] == ">":
                redirect, words = words[-1], words[:-2]
            cmds.append(Command(words[1:], redirect, "", offset))
        else:
            assert cmds, f"{block.page.name}:{offset}: output before any command"
            cmds[-1].expected += line + "\n"
    return cmds


_CHECKER = doctest.OutputChecker()
_FLAGS = doctest.ELLIPSIS


def output_matches(expected: str, got: str) -> bool:
    """Doctest's comparison (``...`` matches anything), trailing blanks of each line ignored."""
    want = "\n".join(s.rstrip() for s in expected.rstrip("\n").splitlines()) + "\n"
    have = "\n".join(s.rstrip() for s in got.rstrip("\n").splitlines()) + "\n"
    if not expected.strip():
        return not got.strip()
    return _CHECKER.check_output(want, have, _FLAGS)


def run_doctest(block: Block, globs: dict[str, Any]) -> None:
    """The ``>>>`` examples of a pycon block, in ``globs`` (the page's namespace)."""
    parser = doctest.DocTestParser()
    test = parser.get_doctest(block.text, globs, block.where, str(block.page), block.line)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list[str] = []
    runner.run(test, out=report.append, clear_globs=False)
    globs.update(test.globs)  # the DocTest ran in a copy: the next block sees its names
    failed = runner.summarize(verbose=False).failed
    assert not failed, "".join(report)


def load_schema(name: str) -> Any:
    return json.loads((SCHEMAS / name).read_text(encoding="utf-8"))


def validate(instance: Any, schema_name: str) -> None:
    import jsonschema

    schema = load_schema(schema_name)
    jsonschema.Draft202012Validator(schema).validate(instance)


def check_marked(block: Block, directory: Path) -> None:
    """Write a marked block to its file (if it names one) and check it as its kind."""
    from quasigrasp.files.batch_records import read_records
    from quasigrasp.files.grasp_file import grasp_from_dict, load_grasp
    from quasigrasp.files.scene_file import load_scene, scene_from_dict

    kind, text = block.marker, block.text
    assert kind in MARKER_KINDS, f"{block.where}: unknown marker {kind!r}"
    path = None
    if block.target:
        path = directory / block.target
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    checks: dict[str, Callable[[], object]] = {
        "grasp": lambda: load_grasp(path) if path else grasp_from_dict(json.loads(text)),
        "scene": lambda: load_scene(path) if path else scene_from_dict(json.loads(text)),
        "batch": lambda: [grasp_from_dict(r) for r in read_records(text.encode())],
        "analysis": lambda: validate(json.loads(text), "analysis.schema.json"),
        "batch-output": lambda: [validate(json.loads(s), "batch.schema.json") for s in text.splitlines() if s],
        "json": lambda: json.loads(text),
        "yaml": lambda: __import__("yaml").safe_load(text),
        "help": lambda: None,
    }
    checks[kind]()
