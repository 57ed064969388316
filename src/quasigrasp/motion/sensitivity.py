"""Sensitivities of the motion prediction: eq (14), (16) and their active-set generalisation.

When W_n is square and nonsingular (n_c = n_q) the paper gives

    delta q_dot = W_n^-T J_n delta theta_dot      (14)
    delta c_n   = -W_n^-1 delta g_ext             (16)

In general, at a nondegenerate first-order-stable solution the maintained contacts T with
positive intensities stay so under small perturbations, and the prediction is linear in the
data: with W_T of full rank n_q, ``d q_dot / d b_T = W_T^{+T}`` (b = J_n theta_dot) and, when
the active contacts P are linearly independent, ``d c_P / d g_ext = -W_P^+``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..closure.size import rank_of
from ..grasp import Grasp, as_grasp
from ..results import Result, ValidityStatus
from .velocity import MotionResult, MotionStatus

__all__ = ["Sensitivity", "motion_sensitivity"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Sensitivity(Result):
    """Linear sensitivities of the prediction (physical units), valid locally.

    ``status`` valid, or not_applicable (``valid`` False: no unique first-order motion);
    ``velocity_per_hand_velocity`` (n_q x n_c): d q_dot / d (J_n theta_dot);
    ``velocity_per_joint_velocity`` (n_q x n_theta) when J_n is known (eq 14);
    ``force_per_external_wrench`` (n_c x n_q): d c_n / d g_ext (eq 16).
    ``square`` says whether eq (14), (16) apply as printed (W_n square and nonsingular).
    """

    status: ValidityStatus = field(init=False)
    valid: bool
    square: bool
    velocity_per_hand_velocity: FloatArray | None
    velocity_per_joint_velocity: FloatArray | None
    force_per_external_wrench: FloatArray | None
    message: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", ValidityStatus.VALID if self.valid else ValidityStatus.NOT_APPLICABLE)


def motion_sensitivity(grasp: Grasp, motion: MotionResult) -> Sensitivity:
    """Eq (14), (16) when W_n is square and nonsingular; the active-set version otherwise.

    >>> from quasigrasp import Grasp, predict_motion
    >>> g = Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
    ...                  external_wrench=[-0.5, -1, -0.5])
    >>> s = motion_sensitivity(g, predict_motion(g))
    >>> s.square, bool(np.allclose(s.force_per_external_wrench, -np.linalg.inv(g.wrench_matrix)))
    (True, True)
    """
    grasp = as_grasp(grasp)
    w = grasp.wrench_matrix
    n_q, n_c = w.shape
    rtol = grasp.tolerances.rank
    jn = grasp.normal_jacobian
    square = n_c == n_q and rank_of(grasp.normalized().wrench_matrix, rtol) == n_q
    if motion.status is not MotionStatus.FIRST_ORDER_STABLE:
        return Sensitivity(False, square, None, None, None,
                           f"no linear sensitivity: the motion is {motion.status.value}")
    tight = np.array([m == "maintained" for m in motion.contact_modes or ()], dtype=bool)
    active = np.zeros(n_c, dtype=bool)
    active[list(motion.active_contacts)] = True
    dq_db = np.zeros((n_q, n_c))
    w_t = w[:, tight]
    dq_db[:, tight] = np.linalg.pinv(w_t.T)
    dc_dg = np.zeros((n_c, n_q))
    w_p = w[:, active]
    independent = rank_of(grasp.normalized().wrench_matrix[:, active], rtol) == int(active.sum())
    if independent:
        dc_dg[active] = -np.linalg.pinv(w_p)
    dq_dtheta = dq_db @ jn if jn is not None else None
    degenerate = bool(tight.sum() > active.sum())
    msg = "eq (14), (16): W_n square and nonsingular" if square else (
        "active-set sensitivities of the maintained contacts")
    if degenerate:
        msg += "; degenerate (maintained contacts with zero force): valid for perturbations that keep them"
    if not independent:
        msg += "; intensities statically indeterminate: d c_n / d g_ext not defined"
    return Sensitivity(True, square, dq_db + 0.0, None if dq_dtheta is None else dq_dtheta + 0.0,
                       dc_dg + 0.0 if independent else None, msg)
