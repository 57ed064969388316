"""Quasi-static frictionless motion: the velocity formulation (13), (3') and its dual, the
force formulation (15), (5), (6); stability by Theorems 2 and 4, indeterminacy by Theorem 5.

    velocity formulation    min  -g_ext^T q_dot   s.t.  W_n^T q_dot >= J_n theta_dot   (13), (3')
    force formulation       max  theta_dot^T J_n^T c_n  s.t.  W_n c_n = -g_ext, c_n >= 0

The optimal duals of (3') are the wrench intensities c_n. The status (SPEC.md):

* ``infeasible``: (3') has no solution: the hand's motion would crush the object;
* ``unstable``: (13) is unbounded, i.e. the force formulation is infeasible (Theorem 4);
* ``first_order_stable``: bounded, feasible and the optimal q_dot is unique (Theorem 2);
* ``indeterminate``: bounded and feasible but the optimal q_dot is not unique (Theorem 5).

Uniqueness is decided for the problem, not the basis: with x* optimal and T its tight
contacts, the optimal velocities from x* are x* + {d : W_T^T d >= 0, g_ext^T d = 0}. Given
any optimal dual c* (positive on P, zero on Z = T \\ P) that cone is
``{d : W_P^T d = 0, W_Z^T d >= 0}``; it is {0} iff W_T has rank n_q and the auxiliary LP
``max 1^T W_Z^T d  s.t.  W_P^T d = 0, 0 <= W_Z^T d <= 1`` has optimum 0 (solved only when Z
is nonempty). The answer therefore does not depend on the order of the contacts.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..core import motion as core
from ..core.jit import interpreted, resolve_engine, run_core
from ..grasp import Grasp, NormalizedGrasp, as_grasp
from ..lp import LinearProgram
from ..validation import GraspInputError

__all__ = ["MotionResult", "MotionStatus", "predict_motion", "velocity_formulation_lp"]

FloatArray = NDArray[np.float64]


class MotionStatus(enum.StrEnum):
    """Outcome of motion prediction (SPEC.md)."""

    FIRST_ORDER_STABLE = "first_order_stable"
    INDETERMINATE = "indeterminate"
    UNSTABLE = "unstable"
    INFEASIBLE = "infeasible"


@dataclass(frozen=True)
class MotionResult:
    """What the velocity and force formulations say of a grasp (physical units).

    ``object_velocity`` q_dot (for ``indeterminate``: the optimal q_dot of least kinetic
    energy, or least Euclidean norm, as ``tie_break`` says); ``contact_forces`` the wrench
    intensities c_n (optimal duals); ``contact_modes`` "maintained"/"breaking" per contact at
    that q_dot; ``power`` the potential-energy rate ``-g_ext^T q_dot`` and ``hand_power``
    ``theta_dot^T J_n^T c_n`` with ``power_residual`` their difference (duality theorem).
    ``active_contacts`` the contacts with positive intensity; ``free_directions`` a basis of
    the null space of W_ac^T (eq 43): the directions along which q_dot is free, subject to
    (44) for the inactive contacts. ``unstable_twist`` (unstable) a kinematically feasible
    twist that lowers the potential energy; ``crushing_intensities`` (infeasible) c >= 0
    with W_n c = 0 and (J_n theta_dot)^T c > 0, the Farkas certificate of infeasibility.
    """

    status: MotionStatus
    object_velocity: FloatArray | None
    contact_forces: FloatArray | None
    contact_modes: tuple[str, ...] | None
    tie_break: str | None = None
    power: float | None = None
    hand_power: float | None = None
    power_residual: float | None = None
    active_contacts: tuple[int, ...] = ()
    tight_contacts: tuple[int, ...] = ()
    free_directions: FloatArray | None = None
    free_dimension: int | None = None
    corollary_5_2: bool | None = None
    active_independent: bool | None = None
    unstable_twist: FloatArray | None = None
    crushing_intensities: FloatArray | None = None
    lp_velocity: FloatArray | None = field(default=None, repr=False)
    message: str = ""

    @property
    def stable(self) -> bool | None:
        """True (first-order stable), False (unstable), None (not decided to first order)."""
        if self.status is MotionStatus.FIRST_ORDER_STABLE:
            return True
        if self.status is MotionStatus.UNSTABLE:
            return False
        return None

    def to_dict(self) -> dict[str, object]:
        def arr(a: FloatArray | None) -> list[float] | None:
            return None if a is None else np.asarray(a).tolist()

        return {
            "status": self.status.value,
            "object_velocity": arr(self.object_velocity),
            "contact_forces": arr(self.contact_forces),
            "contact_modes": None if self.contact_modes is None else list(self.contact_modes),
            "velocity_tie_break": self.tie_break,
            "power": self.power,
            "hand_power": self.hand_power,
            "power_residual": self.power_residual,
            "active_contacts": list(self.active_contacts),
            "tight_contacts": list(self.tight_contacts),
            "free_directions": None if self.free_directions is None else self.free_directions.T.tolist(),
            "free_dimension": self.free_dimension,
            "corollary_5_2": self.corollary_5_2,
            "active_contacts_independent": self.active_independent,
            "unstable_twist": arr(self.unstable_twist),
            "crushing_intensities": arr(self.crushing_intensities),
            "message": self.message,
        }


def velocity_formulation_lp(w: FloatArray, g: FloatArray, b: FloatArray) -> LinearProgram:
    """(13), (3'): ``min -g^T x  s.t.  W^T x >= b``, x free (:func:`quasigrasp.core.motion.velocity_formulation`)."""
    return LinearProgram(*interpreted(core.velocity_formulation)(w, g, b))


def tie_break_factor(grasp: Grasp, ng: NormalizedGrasp, tie_break: str) -> tuple[FloatArray, str]:
    """R with ``||R x||`` the tie-break's norm of a normalised twist x, and the tie-break's name.

    Least kinetic energy (``R^T R`` the mass matrix, taken about the normalisation's centre where it
    is well conditioned: the energy does not depend on that point) when the grasp knows its
    inertia and ``tie_break`` allows it; else the Euclidean norm of q_dot about the reference point.
    """
    if tie_break in ("auto", "kinetic_energy") and grasp.gravity is not None and grasp.gravity.inertia is not None:
        if ng.center is not None:
            mass = grasp.gravity.mass_matrix(ng.center)
            assert mass is not None
            scale = ng.velocity_scale * ng.row_scale
            return np.linalg.cholesky(mass).T * scale[None, :], "least_kinetic_energy"
        mass = grasp.mass_matrix
        assert mass is not None
        return np.linalg.cholesky(mass).T @ (ng.velocity_scale * ng.twist_map), "least_kinetic_energy"
    if tie_break == "kinetic_energy":
        raise GraspInputError("tie_break", "kinetic_energy needs gravity with mass and inertia (gravity.inertia)")
    return np.ascontiguousarray(ng.velocity_scale * ng.twist_map), "least_norm"


def run_core_motion(w: FloatArray, g: FloatArray, b: FloatArray, r_factor: FloatArray, tols: FloatArray,
                    engine: str, extras: bool, tie_break_lp: bool) -> tuple[int, tuple[FloatArray, ...]]:
    """:func:`quasigrasp.core.motion.motion_single` on ``engine`` ("fast" or "highs"), HiGHS taking
    over after numerical trouble of the compiled engine; ``(status, outputs)``."""
    n_q, n_c = w.shape
    fout = np.zeros(3 * n_q + n_q * n_q + 2 * n_c)
    bout = np.zeros(2 * n_c, dtype=np.bool_)
    info = np.zeros(core.INFO_SIZE, dtype=np.int64)
    status = run_core(core.motion_single, engine, w, g, b, r_factor, tols, extras, tie_break_lp, fout, bout, info)
    k = 2 * n_q + n_c
    out = (fout[:n_q], fout[n_q:2 * n_q], fout[2 * n_q:k], bout[:n_c], bout[n_c:],
           fout[k:k + n_q * n_q].reshape(n_q, n_q), info, fout[k + n_q * n_q:])
    return int(status), out


def predict_motion(grasp: Grasp, engine: str = "auto", tie_break: str = "auto") -> MotionResult:
    """Object velocity, contact forces, contact modes and stability (eq 13, 3', 15, 5, 6).

    A thin layer over :func:`quasigrasp.core.motion.motion_one`. ``engine``: "auto" (the compiled
    core where numba is present, else HiGHS), "fast" or "highs"; the status never depends on it.
    ``tie_break`` picks q_dot for indeterminate grasps: "auto" (least kinetic energy when
    the grasp knows the mass and inertia, else least Euclidean norm), "kinetic_energy",
    "norm", or "lp" (whatever vertex the LP returned).

    A box resting on a level floor under gravity is indeterminate (it may slide sideways at
    any speed); on a floor tilted down to the left (gravity tilted here) and pushed uphill by a
    finger it slides along at the finger's speed:

    >>> from quasigrasp import Grasp, Gravity
    >>> floor = dict(points=[[-1, 0], [1, 0]], normals=[[0, 1], [0, 1]],
    ...              gravity=Gravity(1.0, [0, 1], [0, -9.81]))
    >>> predict_motion(Grasp.planar(**floor)).status.value
    'indeterminate'
    >>> push = Grasp.planar([[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]],
    ...                     gravity=Gravity(1.0, [0, 1], [-1.0, -9.76]),
    ...                     hand_velocity=[[0, 0], [0, 0], [0.1, 0]])
    >>> m = predict_motion(push)
    >>> m.status.value, m.object_velocity.round(9).tolist(), m.contact_modes
    ('first_order_stable', [0.1, 0.0, 0.0], ('maintained', 'maintained', 'maintained'))
    """
    if tie_break not in ("auto", "kinetic_energy", "norm", "lp"):
        raise GraspInputError("tie_break", f"expected auto, kinetic_energy, norm or lp, got {tie_break!r}")
    engine = resolve_engine(engine)
    grasp = as_grasp(grasp)
    ng = grasp.normalized()
    w, g, b = ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity
    n_q = w.shape[0]
    r_factor, metric_name = tie_break_factor(grasp, ng, "norm" if tie_break == "lp" else tie_break)
    code, out = run_core_motion(w, g, b, r_factor, grasp.tolerances.as_array(), engine, True, tie_break == "lp")
    x_rep, x_lp, c, maint, active, free, info_arr, cert = out
    info = info_arr.tolist()
    if code == core.NUMERICAL_TROUBLE:
        raise RuntimeError("motion: the LP engines met numerical trouble on this grasp")
    if code == core.INFEASIBLE_MOTION:
        return MotionResult(
            MotionStatus.INFEASIBLE, None, None, None,
            crushing_intensities=cert[n_q:].copy() if info[core.INFO_CERTIFICATE] else None,
            message="the hand's motion violates (3'): it would crush the object",
        )
    if code == core.UNSTABLE:
        twist = None
        if info[core.INFO_CERTIFICATE]:
            twist = ng.twist_direction_to_physical(cert[:n_q])
            twist = twist / np.linalg.norm(twist)
        return MotionResult(
            MotionStatus.UNSTABLE, None, None, None,
            unstable_twist=twist,
            message="the velocity formulation is unbounded (no equilibrium): unstable (Theorem 4)",
        )
    unique = code == core.FIRST_ORDER_STABLE
    if unique:
        used = "unique"
    elif info[core.INFO_FACE_FOUND]:
        used = metric_name
    else:
        used = "lp"
    q_dot = ng.twist_to_physical(x_rep) + 0.0  # no negative zeros
    forces = ng.intensity_to_physical(c) + 0.0
    power = float(-grasp.external_wrench @ q_dot)
    hand_power = float(grasp.hand_normal_velocity @ forces)
    k_free = int(info[core.INFO_FREE_DIMENSION])
    free_phys = None
    if k_free:
        free_phys = ng.twist_direction_to_physical(free[:, :k_free])
        free_phys = free_phys / np.linalg.norm(free_phys, axis=0)
    kept = maint.tolist()
    return MotionResult(
        MotionStatus.FIRST_ORDER_STABLE if unique else MotionStatus.INDETERMINATE,
        q_dot,
        forces,
        tuple(["maintained" if t else "breaking" for t in kept]),
        tie_break=used,
        power=power,
        hand_power=hand_power,
        power_residual=float(core.power_residual(grasp.external_wrench, q_dot, grasp.hand_normal_velocity, forces)),
        active_contacts=tuple([i for i, a in enumerate(active.tolist()) if a]),
        tight_contacts=tuple([i for i, t in enumerate(kept) if t]),
        free_directions=free_phys,
        free_dimension=k_free,
        corollary_5_2=bool(info[core.INFO_COROLLARY_5_2]),
        active_independent=bool(info[core.INFO_INDEPENDENT]),
        lp_velocity=ng.twist_to_physical(x_lp),
        message="" if unique else "first-order indeterminate velocity (Theorem 5): "
        "stability needs higher-order information",
    )
