"""All the analyses of one grasp, as ``quasigrasp analyze`` reports them.

>>> import quasigrasp as qg
>>> g = qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
...                    external_wrench=[-0.5, -1, -0.5])
>>> d = qg.analyze(g).to_dict()
>>> d["closure"], d["motion"]["status"], d["form_closure"]["form_closure"]
('force', 'first_order_stable', False)
>>> qg.closure_type(g.with_changes(external_wrench=[0, 1, 0]))  # pulled up: nothing holds it
'none'
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from .closure import (
    FormClosureResult,
    Normalization,
    StrongForceClosureResult,
    form_closure,
    strong_force_closure,
)
from .closure.size import check_contacts, engine_for
from .friction.cones import has_friction
from .grasp import Grasp, as_grasp
from .motion import MotionResult, MotionStatus, predict_motion
from .motion.forces import ForceAnalysis, force_indeterminacy
from .motion.sensitivity import Sensitivity, motion_sensitivity
from .results import to_json_value
from .validation import GraspInputError

__all__ = ["CLOSURE_TYPES", "GraspAnalysis", "analyze", "closure_type"]

#: the closure classes, strongest first, and what each means
CLOSURE_TYPES: dict[str, str] = {
    "form": "form closure: the contacts balance every external wrench (eq 25-28)",
    "strong_force": "strong force closure: they balance g_ext and can squeeze the object without bound (Theorem 3)",
    "force": "force closure: the contacts can balance g_ext with compressive forces",
    "none": "no equilibrium: no compressive contact forces balance g_ext",
}


@dataclass(frozen=True)
class GraspAnalysis:
    """Closure, motion, force indeterminacy and sensitivities of one grasp: the results of each
    analysis (each a :class:`quasigrasp.results.Result` with its own status), and
    ``closure`` (:data:`CLOSURE_TYPES`: "form", "strong_force", "force", or "none" where no
    compressive contact forces balance g_ext); ``friction`` (some contact has mu > 0) closure,
    quality and friction bound with friction (:mod:`quasigrasp.friction`)."""

    grasp: Grasp
    form: FormClosureResult
    strong: StrongForceClosureResult
    closure: str
    motion: MotionResult
    forces: ForceAnalysis
    sensitivity: Sensitivity
    second_order: Any = None  # HigherOrderResult, or a str saying why it could not be done
    friction: Any = None  # quasigrasp.friction.summary.FrictionAnalysis, when some contact has mu > 0

    def to_dict(self) -> dict[str, Any]:
        """The ``analyze --json`` object."""
        g = self.grasp
        ng = g.normalized()
        out = {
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
        }
        if self.friction is not None:
            out["friction"] = self.friction.to_dict()
        return to_json_value(out)


def analyze(
    grasp: Grasp,
    engine: str = "auto",
    normalization: tuple[Any, Any] | Normalization | None = None,
    tie_break: str = "auto",
    second_order: str | None = None,
    exact: bool = False,
    *,
    max_contacts: int | None = None,
) -> GraspAnalysis:
    """Run every analysis on ``grasp``: form closure (25–28), strong force closure (37–39),
    the velocity/force formulations (13, 3', 15, 5, 6) with Theorems 2–5, force
    indeterminacy (Section IV-A) and sensitivities (14), (16).

    ``second_order`` ("object_faces" or "hand_faces"): for a first-order indeterminate
    velocity, also check the potential energy to second order along the free directions
    (:func:`quasigrasp.motion.second_order.resolve_indeterminate`), modelling the contacts as
    flat object faces on fixed hand points, or object vertices on flat hand faces.
    ``exact``: decide closure and the motion status in exact arithmetic (:mod:`quasigrasp.exact`).

    A grasp some of whose contacts have friction (``mu``) also gets a ``friction`` section:
    force closure with friction and ``min_friction``, the Ferrari-Canny quality, and the friction
    bound of the frictionless prediction (:mod:`quasigrasp.friction`); every other answer is the
    paper's frictionless one.

    ``max_contacts``: refuse (``GraspInputError("contacts", ...)``, one line) a grasp of more
    contacts (default :data:`quasigrasp.closure.size.MAX_CONTACTS`, 200,000); the cost of every
    analysis is linear in the number of contacts, except the per-contact families, skipped above
    :data:`quasigrasp.closure.size.PER_CONTACT_LIMIT` contacts (:mod:`quasigrasp.closure.size`)."""
    grasp = as_grasp(grasp)
    check_contacts(grasp.n_c, max_contacts)
    engine = engine_for(engine, grasp.n_c)
    try:
        return _analyze(grasp, engine, normalization, tie_break, second_order, exact)
    except MemoryError:  # a last resort: one line naming the size, not a traceback
        raise GraspInputError("contacts", f"{grasp.n_c} contacts: out of memory in the analysis "
                                          "(--max-contacts refuses such grasps up front)") from None


def _analyze(grasp: Grasp, engine: str, normalization: tuple[Any, Any] | Normalization | None, tie_break: str,
             second_order: str | None, exact: bool) -> GraspAnalysis:
    """:func:`analyze` on a checked grasp and a resolved engine."""
    form = form_closure(grasp, normalization, engine, exact=exact)
    strong = strong_force_closure(grasp, normalization, engine, form=form, exact=exact)
    motion = predict_motion(grasp, engine, tie_break, exact=exact)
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
    friction = None
    if has_friction(grasp):
        from .friction.summary import analyze_friction

        friction = analyze_friction(grasp, motion)
    kind = closure_type(grasp, engine, form=form, strong=strong, motion=motion)
    if higher is not None and not isinstance(higher, str):
        motion = dataclasses.replace(motion, message=_second_order_note(motion.message, higher.resolution,
                                                                        second_order))
    return GraspAnalysis(grasp, form, strong, kind, motion, forces, sens, higher, friction)


#: what the motion's note says until the second-order check has answered
_NEEDS_HIGHER_ORDER = "stability needs higher-order information"
_SECOND_ORDER_WORDS = {
    "higher_order_stable": "stable to second order ({model}: the potential energy has a strict minimum "
                           "along the free directions)",
    "higher_order_unstable": "unstable to second order ({model}: the potential energy falls along a free direction)",
    "unresolved": "flat to second order too ({model}): stability needs information beyond the second order",
}


def _second_order_note(message: str, resolution: str, model: str | None) -> str:
    """The motion's note with the second-order answer in place of "stability needs higher-order
    information" (added at the end if the note does not say it)."""
    words = _SECOND_ORDER_WORDS.get(resolution, resolution + " to second order ({model})").format(model=model)
    if _NEEDS_HIGHER_ORDER in message:
        return message.replace(_NEEDS_HIGHER_ORDER, words)
    return f"{message}; {words}" if message else words


def closure_type(
    grasp: Grasp,
    engine: str = "auto",
    *,
    form: FormClosureResult | None = None,
    strong: StrongForceClosureResult | None = None,
    motion: MotionResult | None = None,
) -> str:
    """The closure class of ``grasp`` (:data:`CLOSURE_TYPES`): "form" (form closure, eq 25-28),
    "strong_force" (Theorem 3), "force" (some compressive contact forces balance g_ext) or
    "none" (none do: no equilibrium, the object cannot stay at rest whatever the hand does).

    ``form``, ``strong``, ``motion``: results already computed for ``grasp`` (as :func:`analyze`
    has them), so that nothing is solved twice.

    >>> import quasigrasp as qg
    >>> floor = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], external_wrench=[0, -1, 0])
    >>> qg.closure_type(floor), qg.closure_type(floor.with_changes(external_wrench=[1, -1, 0]))
    ('force', 'none')
    """
    grasp = as_grasp(grasp)
    form = form if form is not None else form_closure(grasp, None, engine)
    if form.form_closure:
        return "form"
    strong = strong if strong is not None else strong_force_closure(grasp, None, engine, form=form, per_contact=False)
    if strong.strong_force_closure:
        return "strong_force"
    return "force" if _balances_external_wrench(grasp, engine, motion) else "none"


def _balances_external_wrench(grasp: Grasp, engine: str, motion: MotionResult | None) -> bool:
    """Do some intensities c >= 0 give ``W_n c = -g_ext``? The force formulation (15) is feasible
    exactly when the velocity formulation (13) is bounded (LP duality): stable or indeterminate
    yes, unstable (Theorem 4) no. Where the hand's motion is infeasible, ask again with the hand
    at rest (then (13) is feasible: q_dot = 0)."""
    if motion is None or motion.status is MotionStatus.INFEASIBLE:
        if motion is not None or np.any(grasp.hand_normal_velocity):
            grasp = grasp.with_changes(hand_normal_velocity=np.zeros(grasp.n_c), hand_velocity=None,
                                       joint_velocity=None)
        motion = predict_motion(grasp, engine)
    return motion.status in (MotionStatus.FIRST_ORDER_STABLE, MotionStatus.INDETERMINATE)
