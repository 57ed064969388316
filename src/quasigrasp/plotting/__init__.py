"""Drawings of grasps and animations of simulation runs (matplotlib, headless).

Nothing here is imported by ``import quasigrasp``: matplotlib is loaded only when one of the
names below is first used (``quasigrasp.plotting.plot_grasp`` etc.), so the command line
keeps its start-up time.

* :func:`plot_grasp` / :func:`save_grasp_plot` (:mod:`quasigrasp.plotting.grasp_plot`): the
  object (or the contacts' hull, labelled so), the hand, the numbered contacts, their normals,
  the contact forces and the load on one force scale, and the predicted motion (ICR with its
  sense and velocity field planar; linear velocity and screw axis spatial), the free directions
  and the fall of an unstable grasp; status, closure and d in the title. They return a
  :class:`PlotData` with the numbers drawn; a grasp in matrix form has nothing to draw.
* :func:`write_gif` (:mod:`quasigrasp.plotting.animate`): a GIF of a
  :class:`~quasigrasp.simulation.result.SimulationResult` (with the trail, the ICR and, after an
  unstable run, its predicted fall); returns an :class:`AnimationData`.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "AnimationData",
    "PlotData",
    "instantaneous_center",
    "plot_grasp",
    "save_grasp_plot",
    "scene_parts",
    "velocity_field",
    "write_gif",
]

_WHERE = {
    "PlotData": "grasp_plot",
    "instantaneous_center": "grasp_plot",
    "plot_grasp": "grasp_plot",
    "save_grasp_plot": "grasp_plot",
    "velocity_field": "grasp_plot",
    "AnimationData": "animate",
    "scene_parts": "animate",
    "write_gif": "animate",
}


def __getattr__(name: str) -> Any:
    """Import the submodule holding ``name`` on first use (keeps matplotlib out until then)."""
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
