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
    form_closure,
    strong_force_closure,
)
from .conventions import from_modern_robotics, to_modern_robotics
from .exact import CertificateError, check_certificate
from .files.grasp_file import load_grasp, save_grasp
from .friction import ferrari_canny, friction_bound, frictional_closure
from .grasp import Grasp, Gravity
from .motion import MotionResult, MotionStatus, predict_motion
from .tolerances import DEFAULT_TOLERANCES, Tolerances
from .validation import GraspInputError

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_TOLERANCES",
    "CertificateError",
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
    "check_certificate",
    "classical_motion",
    "closure_type",
    "ferrari_canny",
    "form_closure",
    "friction_bound",
    "frictional_closure",
    "from_modern_robotics",
    "load_grasp",
    "predict_motion",
    "save_grasp",
    "strong_force_closure",
    "to_modern_robotics",
]


def __dir__() -> list[str]:
    """The API only (``__all__``), not the submodules or helpers the package imports."""
    return sorted([*__all__, "__version__"])


def analyze(grasp: Grasp, **kwargs: Any) -> Any:
    """Every analysis of a grasp; ``.to_dict()`` is the ``analyze --json`` object."""
    from .analysis import analyze as _analyze

    return _analyze(grasp, **kwargs)


def closure_type(grasp: Grasp, engine: str = "auto") -> str:
    """The closure class of ``grasp``: "form", "strong_force", "force" (the contacts can balance
    g_ext) or "none" (they cannot: no equilibrium); see quasigrasp.analysis.closure_type."""
    from .analysis import closure_type as _closure_type

    return _closure_type(grasp, engine)


def classical_motion(grasp: Grasp, **kwargs: Any) -> Any:
    """The classical approach: all 2^n_c contact-mode combinations (see quasigrasp.motion.classical);
    for a grasp with friction (some contact's mu > 0) and ``friction=True`` (the default then),
    the frictional one: break, stick or slide per contact (quasigrasp.friction.classical)."""
    from .friction.cones import has_friction

    if kwargs.pop("friction", has_friction(grasp) if isinstance(grasp, Grasp) else False):
        from .friction.classical import classical_motion as _frictional

        return _frictional(grasp, **kwargs)
    from .motion.classical import classical_motion as _classical

    return _classical(grasp, **kwargs)
