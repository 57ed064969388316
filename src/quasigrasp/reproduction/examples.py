"""The example grasps the reproduction runs, shipped inside the package.

They are package data (``quasigrasp/reproduction/data/*.json``, installed with the package by
``pyproject.toml``), found through :mod:`importlib.resources`: nothing here reaches out of the
installed package. Each is a copy of the file of the same name in the repository's
``examples/`` directory (a test keeps the two identical).

>>> load_example("cube_in_corner.json").n_q
6
"""

from __future__ import annotations

import json
from contextlib import AbstractContextManager
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path

from ..files.grasp_file import grasp_from_dict
from ..grasp import Grasp

__all__ = ["EXAMPLES", "example_file", "example_path", "load_example"]

#: the example files shipped with the reproduction
EXAMPLES = ("cube_in_corner.json",)


def example_file(name: str) -> Traversable:
    """The packaged example ``name`` (one of :data:`EXAMPLES`)."""
    if name not in EXAMPLES:
        raise KeyError(f"{name!r} is not a packaged example (known: {', '.join(EXAMPLES)})")
    return resources.files(__package__).joinpath("data", name)


def example_path(name: str) -> AbstractContextManager[Path]:
    """A context manager giving a file-system path of the packaged example ``name`` (for a subprocess)."""
    return resources.as_file(example_file(name))


def load_example(name: str) -> Grasp:
    """The packaged example ``name`` as a :class:`~quasigrasp.grasp.Grasp`."""
    return grasp_from_dict(json.loads(example_file(name).read_text(encoding="utf-8")))
