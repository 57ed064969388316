"""What a quasi-static simulation run produces: one record per step, and the outcome.

These types are the interface between the simulator (:mod:`quasigrasp.simulation.simulate`)
and its consumers (the ``simulate`` command, the study, the GIF animation).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..motion import MotionStatus
from ..results import Record, Result, SimulationOutcome, json_meta

__all__ = ["SimulationResult", "SimulationStep"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SimulationStep(Record):
    """The state at the start of one step and what the velocity formulation said of it.

    ``object_pose`` ``(x, y, theta)`` of the object frame in the world; ``joint_angles`` the
    hand's theta; ``contact_points``/``contact_normals`` (n_c x 2, world; normals into the
    object); ``object_velocity`` the twist ``(vx, vy, w)`` of the object frame's origin in
    world coordinates (None when unstable/infeasible); ``contact_forces`` c_n;
    ``contact_modes`` per contact; ``contact_bodies`` which hand body each contact is on
    ("palm", "finger 0 link 1", ...); ``resolution`` for indeterminate steps: how the
    indeterminacy was settled ("higher_order_stable", "higher_order_unstable",
    "unresolved"), None otherwise; ``falling_acceleration`` the start of the fall of an unstable
    step (Gauss's principle, :attr:`quasigrasp.motion.MotionResult.falling_acceleration`: only
    with the hand at rest); ``grasp`` the step's grasp (not in the JSON).
    """

    index: int
    time: float
    object_pose: FloatArray
    joint_angles: FloatArray
    contact_points: FloatArray
    contact_normals: FloatArray
    status: MotionStatus
    object_velocity: FloatArray | None
    contact_forces: FloatArray | None
    contact_modes: tuple[str, ...] | None
    contact_bodies: tuple[str, ...] = ()
    resolution: str | None = None
    falling_acceleration: Any = None  # a quasigrasp.motion.falling.FallingMotion
    grasp: Any = field(default=None, repr=False, compare=False, metadata=json_meta(json=False))


@dataclass(frozen=True)
class SimulationResult(Result):
    """A whole run: the steps, why it stopped, and the indeterminacy counts.

    ``outcome`` (and ``status``, the same as a :class:`~quasigrasp.results.SimulationOutcome`):
    "completed" (end of the trajectory), "unstable" (Theorem 4: the object
    falls), "infeasible" (the hand would crush the object), "lost" (no contact left and
    gravity acting: the object falls free), "ejected" (wedged out between the contacts:
    the contact forces and the object's speed grow without bound, a step can no longer keep
    the contacts closed, and dynamics take over), or "error" (with ``message``).
    ``indeterminate_steps`` counts the first-order indeterminate steps, of which
    ``resolved_steps`` were settled by the local potential-energy check.
    """

    steps: tuple[SimulationStep, ...]
    outcome: str
    message: str
    status: SimulationOutcome = field(init=False)
    indeterminate_steps: int = 0
    resolved_steps: int = 0
    scene: Any = field(default=None, repr=False, compare=False)
    ambiguous_contacts: int = 0  # vertex-vertex contacts met, given the bisector of their normal cone

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", SimulationOutcome(self.outcome))

    @property
    def final_pose(self) -> FloatArray:
        return self.steps[-1].object_pose if self.steps else np.full(3, np.nan)

    def friction_budget(self) -> tuple[float, int | None, str]:
        """The run's friction budget: the least friction bound μ̄
        (:func:`quasigrasp.friction_bound`) over its first-order stable and indeterminate steps,
        ``(mu_bar, step index, what binds it)``; ``(inf, None, ...)`` when friction can spoil
        none of them. Friction up to μ̄ at every contact leaves every step's frictionless
        prediction a consistent Coulomb solution. Computed when asked (a few ms a step).

        (``inf`` is written as null in :meth:`to_dict`.)
        """
        from ..friction import friction_bound

        kept = [s for s in self.steps
                if s.grasp is not None and s.status in (MotionStatus.FIRST_ORDER_STABLE, MotionStatus.INDETERMINATE)]
        if not kept:
            return float("inf"), None, "no step has a frictionless prediction to keep"
        best, where, why = float("inf"), None, "friction spoils no step's prediction"
        for s in kept:
            bound = friction_bound(s.grasp)
            if bound.mu_bar < best:
                best, where, why = float(bound.mu_bar), s.index, bound.binding
        return best, where, why

    def status_counts(self) -> dict[str, int]:
        counts: dict[str, int] = {}
        for s in self.steps:
            counts[s.status.value] = counts.get(s.status.value, 0) + 1
        return counts

    def _budget_json(self) -> tuple[float | None, int | None, str]:
        mu_bar, step, why = self.friction_budget()
        return (mu_bar if np.isfinite(mu_bar) else None), step, why

    def to_dict(self) -> dict[str, Any]:
        return {  # the summary keys (n_steps, status_counts, final_pose) beside the fields
            "status": self.status.value,
            "outcome": self.outcome,
            "message": self.message,
            "n_steps": len(self.steps),
            "indeterminate_steps": self.indeterminate_steps,
            "resolved_steps": self.resolved_steps,
            "ambiguous_contacts": self.ambiguous_contacts,
            "status_counts": self.status_counts(),
            "final_pose": np.asarray(self.final_pose).tolist(),
            "friction_budget": dict(zip(("mu_bar", "step", "binding"), self._budget_json(), strict=True)),
            "steps": [s.to_dict() for s in self.steps],
        }
