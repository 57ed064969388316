"""All the analyses of one grasp, as ``quasigrasp analyze`` reports them.

>>> import quasigrasp as qg
>>> g = qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
...                    external_wrench=[-0.5, -1, -0.5])
>>> d = qg.analyze(g).to_dict()
>>> d["closure"], d["motion"]["status"], d["form_closure"]["form_closure"]
('force', 'first_order_stable', False)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .closure import (
    FormClosureResult,
    Normalization,
    StrongForceClosureResult,
    closure_type,
    form_closure,
    strong_force_closure,
)
from .grasp import Grasp, as_grasp
from .motion import MotionResult, predict_motion
from .motion.forces import ForceAnalysis, force_indeterminacy
from .motion.sensitivity import Sensitivity, motion_sensitivity
from .results import to_json_value
from .validation import GraspInputError

__all__ = ["GraspAnalysis", "analyze"]


@dataclass(frozen=True)
class GraspAnalysis:
    """Closure, motion, force indeterminacy and sensitivities of one grasp: the results of each
    analysis (each a :class:`quasigrasp.results.Result` with its own status), and
    ``closure`` ("form", "strong_force" or "force")."""

    grasp: Grasp
    form: FormClosureResult
    strong: StrongForceClosureResult
    closure: str
    motion: MotionResult
    forces: ForceAnalysis
    sensitivity: Sensitivity
    second_order: Any = None  # HigherOrderResult, or a str saying why it could not be done

    def to_dict(self) -> dict[str, Any]:
        """The ``analyze --json`` object."""
        g = self.grasp
        ng = g.normalized()
        return to_json_value({
            "n_q": g.n_q,
            "n_c": g.n_c,
            "rank": self.form.rank,
            "length_scale": ng.length_scale,
            "form_closure": self.form.to_dict(),
            "strong_force_closure": self.strong.to_dict(),
            "closure": self.closure,
            "motion": self.motion.to_dict(),
            "forces": self.forces.to_dict(),
            "sensitivity": self.sensitivity.to_dict(),
            "second_order": None if self.second_order is None else (
                {"resolution": None, "message": self.second_order} if isinstance(self.second_order, str)
                else self.second_order.to_dict()),
        })


def analyze(
    grasp: Grasp,
    engine: str = "auto",
    normalization: tuple[Any, Any] | Normalization | None = None,
    tie_break: str = "auto",
    second_order: str | None = None,
) -> GraspAnalysis:
    """Run every analysis on ``grasp``: form closure (25–28), strong force closure (37–39),
    the velocity/force formulations (13, 3', 15, 5, 6) with Theorems 2–5, force
    indeterminacy (Section IV-A) and sensitivities (14), (16).

    ``second_order`` ("object_faces" or "hand_faces"): for a first-order indeterminate
    velocity, also check the potential energy to second order along the free directions
    (:func:`quasigrasp.motion.second_order.resolve_indeterminate`), modelling the contacts as
    flat object faces on fixed hand points, or object vertices on flat hand faces."""
    grasp = as_grasp(grasp)
    form = form_closure(grasp, normalization, engine)
    strong = strong_force_closure(grasp, normalization, engine, form=form)
    motion = predict_motion(grasp, engine, tie_break)
    forces = force_indeterminacy(grasp, motion, engine)
    sens = motion_sensitivity(grasp, motion)
    higher: Any = None
    if second_order is not None:
        if second_order not in ("object_faces", "hand_faces"):
            raise GraspInputError("second_order", f"expected object_faces or hand_faces, got {second_order!r}")
        if motion.status.value != "indeterminate":
            higher = f"not needed: the motion is {motion.status.value}"
        elif grasp.points is None or grasp.gravity is None:
            higher = "needs contact points and gravity (the potential energy)"
        else:
            from .motion.second_order import resolve_indeterminate

            higher = resolve_indeterminate(grasp, motion, model=second_order)
    return GraspAnalysis(grasp, form, strong, closure_type(form, strong), motion, forces, sens, higher)
