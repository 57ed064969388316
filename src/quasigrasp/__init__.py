"""quasigrasp: stability and instantaneous velocity of grasped frictionless objects.

An implementation of J. C. Trinkle, "On the Stability and Instantaneous Velocity of Grasped
Frictionless Objects", IEEE Transactions on Robotics and Automation 8(5), 1992, and beyond.

>>> import quasigrasp as qg
>>> g = qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
...                    external_wrench=[-0.5, -1, -0.5])
>>> m = qg.predict_motion(g)
>>> m.status.value, m.contact_forces.round(6).tolist()
('first_order_stable', [0.25, 0.75, 0.5])
"""

from __future__ import annotations

from typing import Any

from .closure import (
    FormClosureResult,
    Normalization,
    StrongForceClosureResult,
    closure_type,
    form_closure,
    strong_force_closure,
)
from .files.grasp_file import load_grasp, save_grasp
from .grasp import Grasp, Gravity
from .motion import MotionResult, MotionStatus, predict_motion
from .tolerances import DEFAULT_TOLERANCES, Tolerances
from .validation import GraspInputError

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_TOLERANCES",
    "FormClosureResult",
    "Grasp",
    "GraspInputError",
    "Gravity",
    "MotionResult",
    "MotionStatus",
    "Normalization",
    "StrongForceClosureResult",
    "Tolerances",
    "analyze",
    "classical_motion",
    "closure_type",
    "form_closure",
    "load_grasp",
    "predict_motion",
    "save_grasp",
    "strong_force_closure",
]


def analyze(grasp: Grasp, **kwargs: Any) -> Any:
    """Every analysis of a grasp; ``.to_dict()`` is the ``analyze --json`` object."""
    from .analysis import analyze as _analyze

    return _analyze(grasp, **kwargs)


def classical_motion(grasp: Grasp, **kwargs: Any) -> Any:
    """The classical approach: all 2^n_c contact-mode combinations (see quasigrasp.motion.classical)."""
    from .motion.classical import classical_motion as _classical

    return _classical(grasp, **kwargs)
