"""Force indeterminacy (Section IV-A): are the wrench intensities unique, and if not, what is
the set of equilibrium intensities; eq (40): intensities from (some) joint torques.

The optimal intensities of the force formulation form the polytope

    C* = { c >= 0 : W_n c = -g_ext,  (J_n theta_dot)^T c = z* }

(dual feasible with the optimal objective z*). Given one optimal c* (positive on P, zero on
Z), C* is a single point iff no u != 0 has ``W u = 0, b^T u = 0, u_Z >= 0``: a rank test,
then (only if needed) one LP. When C* is not a point its extent is reported as the range
of each c_i over C* (2 n_c small LPs, :func:`quasigrasp.core.motion.force_ranges`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..closure import size
from ..closure.size import engine_for, rank_of
from ..core import motion as core
from ..core.closure import LARGE_N_C
from ..core.jit import run_core
from ..grasp import Grasp, as_grasp, numerical_rank
from ..lp import LinearProgram, LPStatus, solve
from ..results import ForceStatus, Result
from ..validation import GraspInputError, as_vector
from .velocity import MotionResult, MotionStatus

__all__ = ["ForceAnalysis", "TorqueSolution", "force_indeterminacy", "intensities_from_torques"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ForceAnalysis(Result):
    """Uniqueness of the wrench intensities and, when not unique, their ranges over C*.

    ``status`` unique, indeterminate or no_equilibrium (as ``unique``: True, False, None);
    ``lower``/``upper`` per-contact bounds of c_i over all optimal intensities (physical
    units); ``null_dimension`` the dimension of the null space of W_n restricted to the
    contacts that may carry force.
    """

    status: ForceStatus = field(init=False)
    unique: bool | None
    lower: FloatArray | None
    upper: FloatArray | None
    null_dimension: int
    message: str

    def __post_init__(self) -> None:
        status = ForceStatus.NO_EQUILIBRIUM if self.unique is None else (
            ForceStatus.UNIQUE if self.unique else ForceStatus.INDETERMINATE)
        object.__setattr__(self, "status", status)


def force_indeterminacy(grasp: Grasp, motion: MotionResult, engine: str = "auto",
                        ranges: bool = True) -> ForceAnalysis:
    """Are the intensities of ``motion`` the only optimal ones? (Section IV-A, Cor. 5.3)

    >>> from quasigrasp import Grasp, predict_motion
    >>> g = Grasp.planar([[-1, 0], [0, 0], [1, 0]], [[0, 1]] * 3, external_wrench=[0, -1, 0])
    >>> fa = force_indeterminacy(g, predict_motion(g))
    >>> fa.unique, fa.upper.round(6).tolist()
    (False, [0.5, 1.0, 0.5])
    """
    if motion.status in (MotionStatus.UNSTABLE, MotionStatus.INFEASIBLE) or motion.contact_forces is None:
        return ForceAnalysis(None, None, None, 0, "no equilibrium intensities: " + motion.status.value)
    grasp = as_grasp(grasp)
    tol = grasp.tolerances
    ng = grasp.normalized()
    w, g, b = ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity
    n_q, n_c = w.shape
    c = motion.contact_forces / ng.force_scale
    z = float(b @ c)
    zero = c <= tol.positive
    m = np.vstack([w, b[None, :]])
    if n_c > LARGE_N_C:  # no n_c x n_c array: rank [M; E_Z] = |Z| + rank M_P (Z's columns eliminated)
        null_dim = n_c - rank_of(m, tol.rank)
        spans = int(zero.sum()) + rank_of(m[:, ~zero], tol.rank) >= n_c
    else:
        null_dim = n_c - numerical_rank(m, tol.rank)
        sel = np.eye(n_c)[zero]
        spans = numerical_rank(np.vstack([m, sel]), tol.rank) >= n_c
    if not spans:
        unique = False
    elif not zero.any():
        unique = True
    else:
        k = int(zero.sum())
        # variables u (n_c): W u = 0, b^T u = 0, 0 <= u_Z <= 1; max 1^T u_Z
        cost = -zero.astype(float)
        lo = np.where(zero, 0.0, -np.inf)
        up = np.where(zero, 1.0, np.inf)
        sol = solve(LinearProgram(cost, m, np.zeros(n_q + 1), np.zeros(n_q + 1), lo, up), engine_for(engine, n_c))
        if sol.status is not LPStatus.OPTIMAL:
            raise RuntimeError(f"force-uniqueness LP: {sol.status.value}")
        unique = -sol.objective <= tol.optimality * max(1, k)
    if unique:
        return ForceAnalysis(True, motion.contact_forces, motion.contact_forces, null_dim,
                             "the wrench intensities are unique")
    message = ("statically indeterminate intensities (Section IV-A): "
               "each c_i ranges over [lower_i, upper_i]; eq (40) with joint torques "
               "can pin them down")
    if ranges and n_c > size.PER_CONTACT_LIMIT:
        return ForceAnalysis(False, None, None, null_dim,
                             "statically indeterminate intensities (Section IV-A); "
                             + size.per_contact_note(n_c, "the ranges of c_i"))
    lower = np.zeros(n_c)
    upper = np.full(n_c, np.inf)
    if ranges:
        args = (w, g, b, z, tol.feasibility, lower, upper)
        st = run_core(core.force_ranges, engine_for(engine, n_c), *args)
        if st != 0:
            raise RuntimeError(f"force-range LPs: status {st}")
    return ForceAnalysis(False, ng.force_scale * lower + 0.0, ng.force_scale * upper + 0.0, null_dim, message)


@dataclass(frozen=True)
class TorqueSolution(Result):
    """Solution of eq (40) for c_n and the unspecified joint torques.

    ``status`` unique when the system determines them (``unique``), else indeterminate (the
    least-norm solution); ``residual`` of the equations; ``nonnegative`` whether c_n >= 0
    (compressive) holds.
    """

    status: ForceStatus = field(init=False)
    contact_forces: FloatArray
    joint_torques: FloatArray
    unique: bool
    residual: float
    nonnegative: bool
    message: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", ForceStatus.UNIQUE if self.unique else ForceStatus.INDETERMINATE)


def intensities_from_torques(
    grasp: Grasp,
    joint_torques: ArrayLike,
    gravity_torques: ArrayLike | None = None,
) -> TorqueSolution:
    """Eq (40): ``[[W_n, 0], [J_n^T, -I]] [c_n; tau] = -[g_ext; G]`` with some torques given.

    ``joint_torques`` has one entry per joint, ``nan`` where the torque is not specified;
    the system is solved (least squares, minimum norm) for c_n and the unspecified torques.

    >>> from quasigrasp import Grasp
    >>> g = Grasp.from_matrices([[1.0, -1.0], [0, 0], [0, 0]], [0, 0, 0],
    ...                         normal_jacobian=np.eye(2), joint_velocity=np.zeros(2))
    >>> intensities_from_torques(g, [2.0, float("nan")]).contact_forces.round(9).tolist()
    [2.0, 2.0]
    """
    grasp = as_grasp(grasp)
    jn = grasp.normal_jacobian
    if jn is None:
        raise GraspInputError("hand", "eq (40) needs the hand's normal Jacobian J_n")
    n_q, n_c = grasp.wrench_matrix.shape
    n_t = jn.shape[1]
    tau = np.asarray(joint_torques, dtype=float).reshape(-1)
    if tau.shape[0] != n_t:
        raise GraspInputError("joint_torques", f"expected {n_t} numbers (nan = unspecified), got {tau.shape[0]}")
    if np.any(np.isinf(tau)):
        raise GraspInputError("joint_torques", "contains inf")
    gt = np.zeros(n_t) if gravity_torques is None else as_vector(gravity_torques, "gravity_torques", n_t)
    known = ~np.isnan(tau)
    # unknowns: c (n_c) and tau_unknown; J^T c - tau = -G  =>  J^T c - tau_u = -G + tau_k (known rows)
    unknown_idx = np.flatnonzero(~known)
    top = np.hstack([grasp.wrench_matrix, np.zeros((n_q, unknown_idx.size))])
    eye = -np.eye(n_t)[:, unknown_idx]
    bottom = np.hstack([jn.T, eye])
    a = np.vstack([top, bottom])
    rhs = np.concatenate([-grasp.external_wrench, -gt + np.where(known, tau, 0.0)])
    sol, *_ = np.linalg.lstsq(a, rhs, rcond=None)
    c = sol[:n_c]
    tau_full = tau.copy()
    tau_full[unknown_idx] = sol[n_c:]
    resid = float(np.max(np.abs(a @ sol - rhs), initial=0.0))
    unique = numerical_rank(a, grasp.tolerances.rank) == a.shape[1]
    scale = 1.0 + float(np.abs(c).max(initial=0.0))
    return TorqueSolution(c + 0.0, tau_full + 0.0, unique, resid,
                          bool(np.all(c >= -grasp.tolerances.feasibility * scale)),
                          "eq (40) determines c_n and the unspecified torques" if unique else
                          "eq (40) is underdetermined: the least-norm solution")
