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

from ..grasp import Grasp, as_grasp, null_space, numerical_rank
from ..lp import LinearProgram, LPStatus, solve
from ..validation import GraspInputError
from .least_norm import least_norm_on_face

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
    """(13), (3'): ``min -g^T x  s.t.  W^T x >= b``, x free."""
    return LinearProgram(-g, w.T, b, np.full(w.shape[1], np.inf))


def _slack_tolerance(a: FloatArray, x: FloatArray, b: FloatArray, tol: float) -> FloatArray:
    return tol * (1.0 + np.abs(a) @ np.abs(x) + np.abs(b))


def _cone_is_trivial(a_p: FloatArray, a_z: FloatArray, engine: str, tol: float) -> bool:
    """Is ``{d : a_p d = 0, a_z d >= 0}`` only {0}? (Given rank([a_p; a_z]) = n.)"""
    if a_z.shape[0] == 0:
        return True
    n = a_z.shape[1]
    k = a_z.shape[0]
    # variables (d, s):  a_p d = 0,  a_z d - s = 0,  0 <= s <= 1;  max 1^T s
    a = np.vstack([np.hstack([a_p, np.zeros((a_p.shape[0], k))]), np.hstack([a_z, -np.eye(k)])])
    rows = a.shape[0]
    cost = np.concatenate([np.zeros(n), -np.ones(k)])
    col_lower = np.concatenate([np.full(n, -np.inf), np.zeros(k)])
    col_upper = np.concatenate([np.full(n, np.inf), np.ones(k)])
    sol = solve(LinearProgram(cost, a, np.zeros(rows), np.zeros(rows), col_lower, col_upper), engine)
    if sol.status is not LPStatus.OPTIMAL:
        raise RuntimeError(f"uniqueness LP: solver returned {sol.status.value} {sol.message}")
    return -sol.objective <= tol


def _largest_dual_support(w: FloatArray, g: FloatArray, b: FloatArray, z: float, engine: str,
                          tol: float) -> NDArray[np.bool_]:
    """Contacts with a positive intensity in some optimal c of the force formulation.

    Homogenised so that the optimal set becomes a cone: ``max 1^T t  s.t.  W c = -g lam,
    b^T c = z lam, c - t >= 0, 0 <= t <= 1, lam >= 1``; at the optimum t is the indicator
    of the largest support (a sum of optimal solutions is one, after scaling).
    """
    n_q, n_c = w.shape
    # variables (c, t, lam)
    top = np.hstack([w, np.zeros((n_q, n_c)), g[:, None]])
    mid = np.hstack([b[None, :], np.zeros((1, n_c)), np.array([[-z]])])
    bot = np.hstack([np.eye(n_c), -np.eye(n_c), np.zeros((n_c, 1))])
    a = np.vstack([top, mid, bot])
    row_lower = np.concatenate([np.zeros(n_q + 1), np.zeros(n_c)])
    row_upper = np.concatenate([np.zeros(n_q + 1), np.full(n_c, np.inf)])
    slack = 1e-9 * (1.0 + abs(z))
    row_lower[n_q] -= slack
    row_upper[n_q] += slack
    cost = np.concatenate([np.zeros(n_c), -np.ones(n_c), [0.0]])
    col_lower = np.concatenate([np.zeros(2 * n_c), [1.0]])
    col_upper = np.concatenate([np.full(n_c, np.inf), np.ones(n_c), [np.inf]])
    sol = solve(LinearProgram(cost, a, row_lower, row_upper, col_lower, col_upper), engine)
    if sol.status is not LPStatus.OPTIMAL:
        return np.zeros(n_c, dtype=bool)
    return sol.x[n_c : 2 * n_c] > 0.5


def _descent_twist(w: FloatArray, g: FloatArray, engine: str) -> FloatArray | None:
    """A twist d with W^T d >= 0 and g^T d > 0 (unboundedness ray), in a unit box."""
    n_q, n_c = w.shape
    lp = LinearProgram(-g, w.T, np.zeros(n_c), np.full(n_c, np.inf), -np.ones(n_q), np.ones(n_q))
    sol = solve(lp, engine)
    if sol.status is not LPStatus.OPTIMAL or -sol.objective <= 1e-12:
        return None
    return sol.x


def _crushing_certificate(w: FloatArray, b: FloatArray, engine: str) -> FloatArray | None:
    """c >= 0 with W c = 0 and b^T c > 0 (Farkas for W^T x >= b infeasible), c <= 1."""
    n_q, n_c = w.shape
    lp = LinearProgram(-b, w, np.zeros(n_q), np.zeros(n_q), np.zeros(n_c), np.ones(n_c))
    sol = solve(lp, engine)
    if sol.status is not LPStatus.OPTIMAL or -sol.objective <= 1e-12:
        return None
    return sol.x


def predict_motion(grasp: Grasp, engine: str = "highs", tie_break: str = "auto") -> MotionResult:
    """Object velocity, contact forces, contact modes and stability (eq 13, 3', 15, 5, 6).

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
    grasp = as_grasp(grasp)
    tol = grasp.tolerances
    ng = grasp.normalized()
    w, g, b = ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity
    n_q = w.shape[0]
    a = w.T
    sol = solve(velocity_formulation_lp(w, g, b), engine)

    if sol.status is LPStatus.INFEASIBLE:
        crush = _crushing_certificate(w, b, engine)
        return MotionResult(
            MotionStatus.INFEASIBLE, None, None, None,
            crushing_intensities=crush,
            message="the hand's motion violates (3'): it would crush the object",
        )
    if sol.status is LPStatus.UNBOUNDED:
        d = _descent_twist(w, g, engine)
        twist = None
        if d is not None:
            twist = ng.twist_direction_to_physical(d)
            twist = twist / np.linalg.norm(twist)
        return MotionResult(
            MotionStatus.UNSTABLE, None, None, None,
            unstable_twist=twist,
            message="the velocity formulation is unbounded (no equilibrium): unstable (Theorem 4)",
        )
    if sol.status is not LPStatus.OPTIMAL:
        raise RuntimeError(f"velocity formulation: solver returned {sol.status.value} {sol.message}")

    x = sol.x
    y = np.maximum(sol.row_dual, 0.0)
    slack = a @ x - b
    tight = slack <= _slack_tolerance(a, x, b, tol.feasibility)
    positive = y > tol.positive
    a_p = a[positive]
    a_t = a[tight | positive]
    if numerical_rank(a_t, tol.rank) < n_q:
        unique = False
    else:
        a_z = a[tight & ~positive]
        unique = _cone_is_trivial(a_p, a_z, engine, tol.optimality)

    forces = ng.intensity_to_physical(y) + 0.0
    if not unique:
        # the active contacts of Theorem 5 are those with a positive intensity in *some*
        # optimal solution (the largest support): independent of which dual the solver found
        positive = positive | _largest_dual_support(w, g, b, float(b @ y), engine, tol.positive)
        a_p = a[positive]
    active = tuple(int(i) for i in np.flatnonzero(positive))
    free = null_space(a_p, tol.rank) if a_p.shape[0] else np.eye(n_q)
    rank_ac = numerical_rank(a_p, tol.rank) if a_p.shape[0] else 0
    independent = rank_ac == a_p.shape[0]
    # Corollary 5.2: g_ext orthogonal to the left null space of W_ac
    cor52 = bool(free.shape[1] == 0 or np.max(np.abs(free.T @ g)) <= 1e-7)

    if unique:
        status = MotionStatus.FIRST_ORDER_STABLE
        x_rep, used = x, "unique"
        face_dim = 0
    else:
        status = MotionStatus.INDETERMINATE
        metric = None
        used = "least_norm"
        mass = grasp.mass_matrix
        if tie_break in ("auto", "kinetic_energy") and mass is not None:
            # kinetic energy does not depend on the point twists are taken about: take them
            # about the normalisation's centre, where the mass matrix is well conditioned
            assert grasp.gravity is not None
            if ng.center is not None:
                mass = grasp.gravity.mass_matrix(ng.center)
                assert mass is not None
                scale = ng.velocity_scale * ng.row_scale
                metric = scale[:, None] * mass * scale[None, :]
            else:
                t = ng.velocity_scale * ng.twist_map
                metric = t.T @ mass @ t
            used = "least_kinetic_energy"
        elif tie_break == "kinetic_energy":
            raise GraspInputError("tie_break", "kinetic_energy needs gravity with mass and inertia (gravity.inertia)")
        else:  # the Euclidean norm of q_dot about the grasp's reference point (SPEC)
            t = ng.velocity_scale * ng.twist_map
            metric = t.T @ t
        x_rep = None
        if tie_break != "lp":
            x_rep = least_norm_on_face(a_p, b[positive], a[~positive], b[~positive], metric, tol.rank)
        if x_rep is None:
            x_rep, used = x, "lp"
        face_dim = int(free.shape[1])

    q_dot = ng.twist_to_physical(x_rep) + 0.0  # no negative zeros
    slack_rep = a @ x_rep - b
    tight_rep = slack_rep <= _slack_tolerance(a, x_rep, b, tol.feasibility)
    modes = tuple("maintained" if t else "breaking" for t in tight_rep)
    g_phys, b_phys = grasp.external_wrench, grasp.hand_normal_velocity
    power = float(-g_phys @ q_dot)
    hand_power = float(b_phys @ forces)
    scale_p = 1.0 + float(np.abs(g_phys) @ np.abs(q_dot) + np.abs(b_phys) @ np.abs(forces))
    free_phys = None
    if free.shape[1] and not unique:
        free_phys = ng.twist_direction_to_physical(free)
        free_phys = free_phys / np.linalg.norm(free_phys, axis=0)
    return MotionResult(
        status,
        q_dot,
        forces,
        modes,
        tie_break=used,
        power=power,
        hand_power=hand_power,
        power_residual=abs(power - hand_power) / scale_p,
        active_contacts=active,
        tight_contacts=tuple(int(i) for i in np.flatnonzero(tight_rep)),
        free_directions=free_phys,
        free_dimension=face_dim,
        corollary_5_2=cor52,
        active_independent=independent,
        lp_velocity=ng.twist_to_physical(x),
        message="" if unique else "first-order indeterminate velocity (Theorem 5): "
        "stability needs higher-order information",
    )
