"""The example grasps the reproduction runs, shipped inside the package.

They are package data, the examples of :mod:`quasigrasp.files.examples`
(``quasigrasp/examples_data/``, installed with the package by ``pyproject.toml``), found through
:mod:`importlib.resources`: nothing here reaches out of the installed package.

>>> load_example("cube_in_corner.json").n_q
6
"""

from __future__ import annotations

from contextlib import AbstractContextManager
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path

from ..files.examples import find_example
from ..files.grasp_file import load_grasp
from ..grasp import Grasp

__all__ = ["EXAMPLES", "example_file", "example_path", "load_example"]

#: the example files the reproduction runs (the timing experiment times ``analyze`` on the first)
EXAMPLES = ("cube_in_corner.json",)


def example_file(name: str) -> Traversable:
    """The packaged example ``name`` (one of :data:`EXAMPLES`)."""
    if name not in EXAMPLES:
        raise KeyError(f"{name!r} is not an example of the reproduction (known: {', '.join(EXAMPLES)})")
    return find_example(name.removesuffix(".json")).file()


def example_path(name: str) -> AbstractContextManager[Path]:
    """A context manager giving a file-system path of the packaged example ``name`` (for a subprocess)."""
    return resources.as_file(example_file(name))


def load_example(name: str) -> Grasp:
    """The packaged example ``name`` as a :class:`~quasigrasp.grasp.Grasp`."""
    example_file(name)  # known to the reproduction
    return load_grasp(f"example:{name.removesuffix('.json')}")
