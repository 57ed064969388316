"""Quasi-static manipulation of a planar convex polygon by a planar hand."""

from .result import SimulationResult, SimulationStep
from .scene import Scene, load_scene, polygon_inertia, save_scene, scene_from_dict, scene_to_dict
from .simulate import integrate_twist, simulate
from .stability import ContactState, HigherOrderResult, resolve_indeterminate
from .study import StudyResult, random_scene, run_study, study_summary

__all__ = [
    "ContactState",
    "HigherOrderResult",
    "Scene",
    "SimulationResult",
    "SimulationStep",
    "StudyResult",
    "integrate_twist",
    "load_scene",
    "polygon_inertia",
    "random_scene",
    "resolve_indeterminate",
    "run_study",
    "save_scene",
    "scene_from_dict",
    "scene_to_dict",
    "simulate",
    "study_summary",
]
