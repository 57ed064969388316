"""The friction section of ``analyze``: closure with friction, the Ferrari-Canny quality and the
friction bound of the frictionless prediction, for a grasp some of whose contacts have mu > 0."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..grasp import Grasp
from ..results import Record
from .closure import FrictionalClosureResult, frictional_closure
from .cones import DEFAULT_EDGES
from .quality import FerrariCannyResult, ferrari_canny

__all__ = ["FrictionAnalysis", "analyze_friction"]


@dataclass(frozen=True)
class FrictionAnalysis(Record):
    """``closure`` (:func:`.frictional_closure`), ``quality`` (:func:`.ferrari_canny`) and
    ``bound`` (:func:`.friction_bound` of the frictionless prediction), with the grasp's ``mu``."""

    mu: Any
    closure: FrictionalClosureResult
    quality: FerrariCannyResult
    bound: Any = None


def analyze_friction(grasp: Grasp, motion: Any = None, edges: int = DEFAULT_EDGES) -> FrictionAnalysis:
    """Every friction analysis of ``grasp`` (``motion``: its frictionless prediction, if known)."""
    from .bound import friction_bound

    bound = friction_bound(grasp, motion=motion, edges=edges)
    return FrictionAnalysis(grasp.mu, frictional_closure(grasp, edges), ferrari_canny(grasp, edges), bound)
