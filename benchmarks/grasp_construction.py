"""Time building a grasp: ``python benchmarks/grasp_construction.py [--repeat N]``.

Prints the median time (µs, one call) of ``Grasp.planar(points, normals, external_wrench=...,
hand_velocity=...)`` for an 8-contact planar grasp whose inputs are Python lists and numpy
arrays, and of ``Grasp.spatial`` for the same with 8 spatial contacts.

Medians on one core of the development machine (a shared VM whose speed drifts by up to 1.5x;
compare runs made back to back):

=============================  =========================  ==================================
case                           before (commit c69fde8)    after (fast construction path)
=============================  =========================  ==================================
planar, 8 contacts, arrays     87 - 90 µs                 15 - 16 µs
planar, 8 contacts, lists      123 - 128 µs               17.5 - 18.5 µs
spatial, 8 contacts, arrays    107 - 111 µs               23 - 25 µs
spatial, 8 contacts, lists     157 - 166 µs               27 - 30 µs
=============================  =========================  ==================================

Timed back to back in one process against a copy of the original, the planar grasp takes 0.17x
(arrays) and 0.14x (lists) of the original's time.
"""

from __future__ import annotations

import argparse
import statistics
import timeit
from collections.abc import Callable
from typing import Any

import numpy as np

from quasigrasp import Grasp


def _planar_inputs(n: int = 8) -> dict[str, Any]:
    angles = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    points = np.column_stack([np.cos(angles), np.sin(angles)])
    normals = -points * 2.0  # inward, not unit: the constructor normalises
    hand = np.tile([0.1, -0.2], (n, 1))
    return {"points": points, "normals": normals, "external_wrench": np.array([0.0, -9.81, 0.0]),
            "hand_velocity": hand}


def _spatial_inputs(n: int = 8) -> dict[str, Any]:
    rng = np.random.default_rng(0)
    points = rng.normal(size=(n, 3))
    normals = -points * 3.0
    hand = np.tile([0.1, -0.2, 0.05], (n, 1))
    return {"points": points, "normals": normals, "external_wrench": np.array([0.0, 0.0, -9.81, 0.0, 0.0, 0.0]),
            "hand_velocity": hand}


def _as_lists(data: dict[str, Any]) -> dict[str, Any]:
    return {k: v.tolist() for k, v in data.items()}


def median_us(fn: Callable[[], object], repeat: int, number: int) -> float:
    """The median over ``repeat`` runs of the mean time (µs) of ``number`` calls of ``fn``."""
    fn()  # warm up
    times = timeit.repeat(fn, repeat=repeat, number=number)
    return statistics.median(times) / number * 1e6


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=200, help="timing runs (default 200)")
    parser.add_argument("--number", type=int, default=50, help="calls per run (default 50)")
    args = parser.parse_args(argv)

    planar = _planar_inputs()
    spatial = _spatial_inputs()
    cases: list[tuple[str, Callable[[], object]]] = []
    for label, data in (("arrays", planar), ("lists", _as_lists(planar))):
        pts, nrm = data["points"], data["normals"]
        kw = {"external_wrench": data["external_wrench"], "hand_velocity": data["hand_velocity"]}
        cases.append((f"Grasp.planar, 8 contacts, {label}", lambda p=pts, n=nrm, k=kw: Grasp.planar(p, n, **k)))
    for label, data in (("arrays", spatial), ("lists", _as_lists(spatial))):
        pts, nrm = data["points"], data["normals"]
        kw = {"external_wrench": data["external_wrench"], "hand_velocity": data["hand_velocity"]}
        cases.append((f"Grasp.spatial, 8 contacts, {label}", lambda p=pts, n=nrm, k=kw: Grasp.spatial(p, n, **k)))
    for name, fn in cases:
        print(f"{name:<40} median {median_us(fn, args.repeat, args.number):8.2f} µs")


if __name__ == "__main__":
    main()
