"""The example files shipped inside the package, and the ``example:NAME`` input names.

The examples are package data, ``quasigrasp/examples_data/`` (installed with the package by
``pyproject.toml``; the repository's ``examples/`` is the same directory):

* ``*.json``: grasp files (``quasigrasp analyze``, ``quasigrasp plot``, :func:`quasigrasp.load_grasp`);
* ``scenes/*.json``: scene files of the simulator (``quasigrasp simulate``, ``docs/scenes.md``);
* ``*.jsonl``: batch files, one grasp per line (``quasigrasp batch``).

An example's name is its file name without the suffix; names are unique across the kinds.
Wherever a grasp, scene or batch file is read (:func:`quasigrasp.files.json_input.read_bytes`
and the batch reader), the path ``example:NAME`` means the packaged example NAME
(:func:`resolve_input`, the one place that knows it): ``quasigrasp analyze example:figure5_v_groove``,
``qg.load_grasp("example:box_on_floor")``. A file that really is called ``example:...`` is read
by a path that does not start with ``example:`` (``/full/path/example:...``).

>>> [e.name for e in examples() if e.kind == "scene"]
['box_into_tilted_corner', 'box_on_tilted_palm', 'box_push_level_palm']
>>> find_example("figure5_v_groove").command
'analyze'
>>> resolve_input("example:box_on_floor").name
'box_on_floor.json'
>>> resolve_input("grasp.json")
PosixPath('grasp.json')
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import cache
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path

from ..validation import GraspInputError

__all__ = ["EXAMPLE_PREFIX", "KINDS", "Example", "example_text", "examples", "find_example", "one_line",
           "resolve_input"]

#: the prefix that names a packaged example instead of a file
EXAMPLE_PREFIX = "example:"
#: kind -> (where its files are in the data directory, their suffix, the command that reads them)
KINDS: dict[str, tuple[str, str, str]] = {
    "grasp": ("", ".json", "analyze"),
    "scene": ("scenes", ".json", "simulate"),
    "batch": ("", ".jsonl", "batch"),
}
#: the data directory inside the package
DATA_DIRECTORY = "examples_data"
#: what a batch file says about itself (JSON lines have no room for a description)
_BATCH_DESCRIPTIONS = {
    "sample_batch": "Every example grasp file above, one per line: input for quasigrasp batch",
}


@dataclass(frozen=True)
class Example:
    """A packaged example: its ``name``, ``kind`` (grasp, scene or batch), ``path`` inside the data
    directory (``scenes/box_on_tilted_palm.json``), a one-line ``description`` and the
    ``command`` that reads it."""

    name: str
    kind: str
    path: str
    description: str
    command: str

    def file(self) -> Traversable:
        """The packaged file."""
        return data_directory().joinpath(*self.path.split("/"))


def data_directory() -> Traversable:
    """The directory of the packaged examples."""
    return resources.files("quasigrasp").joinpath(DATA_DIRECTORY)


#: the end of a sentence: a full stop and a capital, not after an abbreviation ("Fig. 4")
_SENTENCE_END = re.compile(r"(?<!\bFig)(?<!\bFigs)(?<!\bEq)(?<!\be\.g)(?<!\bi\.e)\.\s+(?=[A-Z])")
#: the longest description listed (cut at a word, with "...")
DESCRIPTION_WIDTH = 110


def one_line(text: str, width: int = DESCRIPTION_WIDTH) -> str:
    """The first sentence of ``text`` on one line, at most ``width`` characters.

    >>> one_line("Fig. 4 in motion. A finger pushes a box.")
    'Fig. 4 in motion'
    """
    first = _SENTENCE_END.split(" ".join(text.split()), maxsplit=1)[0].rstrip(".")
    if len(first) <= width:
        return first
    return first[: width - 3].rsplit(" ", 1)[0].rstrip(",;:") + "..."


def _one_line(data: object, name: str) -> str:
    """A file's ``name`` (scene files have a short one), else its ``description`` (grasp files)."""
    if isinstance(data, dict):
        for key in ("name", "description"):
            text = data.get(key)
            if isinstance(text, str) and text.strip():
                return one_line(text)
    return _BATCH_DESCRIPTIONS.get(name, "")


@cache
def examples() -> tuple[Example, ...]:
    """Every packaged example, grasps first, then scenes, then batch files, each kind by name."""
    found: list[Example] = []
    root = data_directory()
    for kind, (folder, suffix, command) in KINDS.items():
        where = root.joinpath(folder) if folder else root
        if not where.is_dir():  # pragma: no cover - a broken installation
            continue
        for entry in sorted(where.iterdir(), key=lambda e: e.name):
            if not entry.is_file() or not entry.name.endswith(suffix):
                continue
            name = entry.name[: -len(suffix)]
            data = json.loads(entry.read_text(encoding="utf-8")) if suffix == ".json" else None
            path = f"{folder}/{entry.name}" if folder else entry.name
            found.append(Example(name, kind, path, _one_line(data, name), command))
    return tuple(found)


def find_example(name: str, field: str = "file") -> Example:
    """The packaged example ``name`` (with or without the ``example:`` prefix); an unknown name
    raises GraspInputError(field), listing the known ones."""
    bare = name[len(EXAMPLE_PREFIX):] if name.startswith(EXAMPLE_PREFIX) else name
    for e in examples():
        if e.name == bare:
            return e
    known = ", ".join(e.name for e in examples())
    raise GraspInputError(field, f"{EXAMPLE_PREFIX}{bare}: no such example (quasigrasp examples lists them: {known})")


def example_text(name: str, field: str = "file") -> str:
    """The text of the packaged example ``name``."""
    return find_example(name, field).file().read_text(encoding="utf-8")


def resolve_input(path: str | Path, field: str = "file") -> Path:
    """The file to read for the input name ``path``: the packaged example for ``example:NAME``,
    else ``path`` itself. An unknown example raises GraspInputError(field)."""
    if str(path).startswith(EXAMPLE_PREFIX):
        file = find_example(str(path), field).file()
        if not isinstance(file, Path):  # pragma: no cover - installed as a zip file
            raise GraspInputError(field, f"{path}: the package is not installed as files; "
                                  "write it out with 'quasigrasp examples NAME > FILE'")
        return file
    return Path(path)
