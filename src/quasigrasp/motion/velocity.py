"""Quasi-static frictionless motion: the velocity formulation (13), (3') and its dual, the
force formulation (15), (5), (6); stability by Theorems 2 and 4, indeterminacy by Theorem 5.

    velocity formulation    min  -g_ext^T q_dot   s.t.  W_n^T q_dot >= J_n theta_dot   (13), (3')
    force formulation       max  theta_dot^T J_n^T c_n  s.t.  W_n c_n = -g_ext, c_n >= 0

The optimal duals of (3') are the wrench intensities c_n. The status:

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

import dataclasses
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..closure.size import engine_for
from ..core import motion as core
from ..core.jit import interpreted, is_active, resolve_engine, run_core
from ..exact.certificates import MotionCertificate
from ..exact.hint import near, with_hint
from ..frozen import construct
from ..grasp import Grasp, NormalizedGrasp, as_grasp
from ..lp import LinearProgram
from ..results import MotionStatus, Result, json_meta
from ..validation import GraspInputError

if TYPE_CHECKING:
    from .falling import FallingMotion

__all__ = ["MotionResult", "MotionStatus", "predict_motion", "velocity_formulation_lp"]

FloatArray = NDArray[np.float64]


def _directions_as_rows(free: FloatArray) -> list[list[float]]:
    return free.T.tolist()


@dataclass(frozen=True)
class MotionResult(Result):
    """What the velocity and force formulations say of a grasp (physical units).

    ``object_velocity`` q_dot (for ``indeterminate``: the optimal q_dot of least kinetic
    energy, or least Euclidean norm, as ``velocity_tie_break`` says); ``contact_forces`` the
    wrench intensities c_n (optimal duals); ``contact_modes`` "maintained"/"breaking" per
    contact at that q_dot; ``power`` the potential-energy rate ``-g_ext^T q_dot`` and
    ``hand_power`` ``theta_dot^T J_n^T c_n`` with ``power_residual`` their difference (duality
    theorem). ``active_contacts`` the contacts with positive intensity; ``free_directions`` a
    basis (columns; rows in JSON) of the null space of W_ac^T (eq 43): the directions along
    which q_dot is free, subject to (44) for the inactive contacts;
    ``active_contacts_independent`` Corollary 5.3's premise. ``unstable_twist`` (unstable) a
    kinematically feasible twist that lowers the potential energy; ``crushing_intensities``
    (infeasible) c >= 0 with W_n c = 0 and (J_n theta_dot)^T c > 0, the Farkas certificate of
    infeasibility. ``falling_acceleration`` (unstable, with inertia and the hand at rest) the
    start of the fall by Gauss's principle (:mod:`quasigrasp.motion.falling`): the initial twist
    acceleration, the contacts that stay and break, the forces.
    """

    status: MotionStatus
    object_velocity: FloatArray | None
    contact_forces: FloatArray | None
    contact_modes: tuple[str, ...] | None
    velocity_tie_break: str | None = None
    power: float | None = None
    hand_power: float | None = None
    power_residual: float | None = None
    active_contacts: tuple[int, ...] = ()
    tight_contacts: tuple[int, ...] = ()
    free_directions: FloatArray | None = field(default=None, metadata=json_meta(encode=_directions_as_rows))
    free_dimension: int | None = None
    corollary_5_2: bool | None = None
    active_contacts_independent: bool | None = None
    unstable_twist: FloatArray | None = None
    crushing_intensities: FloatArray | None = None
    falling_acceleration: FallingMotion | None = None
    lp_velocity: FloatArray | None = field(default=None, repr=False, metadata=json_meta(json=False))
    message: str = ""
    #: floating point: the status was decided within tolerance of a boundary (an indeterminate
    #: velocity always is: Theorem 5's degeneracy holds only exactly); run with exact=True
    borderline: bool = False
    #: exact=True: the status decided in exact arithmetic, ``exact_velocity``/``exact_forces`` an
    #: optimal pair as Fractions (the float fields are their floats; an indeterminate velocity is
    #: the LP's vertex, not the tie-break's choice) and ``exact_certificate`` the
    #: :class:`~quasigrasp.exact.certificates.MotionCertificate`
    exact: bool = False
    exact_velocity: tuple[Fraction, ...] | None = None
    exact_forces: tuple[Fraction, ...] | None = None
    exact_certificate: MotionCertificate | None = None

    @property
    def stable(self) -> bool | None:
        """True (first-order stable), False (unstable), None (not decided to first order)."""
        if self.status is MotionStatus.FIRST_ORDER_STABLE:
            return True
        if self.status is MotionStatus.UNSTABLE:
            return False
        return None


def _falling(grasp: Grasp) -> FallingMotion | None:
    """The falling motion of an unstable grasp, where it applies (inertia known, hand at rest)."""
    from .falling import falling_applies, falling_motion

    return falling_motion(grasp) if falling_applies(grasp) is None else None


def velocity_formulation_lp(w: FloatArray, g: FloatArray, b: FloatArray) -> LinearProgram:
    """(13), (3'): ``min -g^T x  s.t.  W^T x >= b``, x free (:func:`quasigrasp.core.motion.velocity_formulation`)."""
    return LinearProgram(*interpreted(core.velocity_formulation)(w, g, b))


def tie_break_factor(grasp: Grasp, ng: NormalizedGrasp, tie_break: str) -> tuple[FloatArray, str]:
    """R with ``||R x||`` the tie-break's norm of a normalised twist x, and the tie-break's name.

    Least kinetic energy (``R^T R`` the mass matrix, taken about the normalisation's centre where it
    is well conditioned: the energy does not depend on that point) when the grasp knows its
    inertia and ``tie_break`` allows it; else the Euclidean norm of q_dot about the reference point.
    Built by :func:`quasigrasp.core.motion.tie_break_factor_into`, as the one-call path
    (:func:`run_contacts_motion`) builds it inside the core.
    """
    kinetic = kinetic_tie_break(grasp, tie_break)
    name = "least_kinetic_energy" if kinetic else "least_norm"
    gravity = grasp.gravity
    if kinetic and ng.center is None:  # matrix form: the mass factor about the reference point
        assert gravity is not None
        ref = grasp.reference_point if grasp.reference_point is not None else np.zeros(grasp.dimension)
        factor = gravity.mass_factor(ref)
        assert factor is not None
        return np.ascontiguousarray(factor @ (ng.velocity_scale * ng.twist_map)), name
    out = np.empty_like(ng.twist_map)
    if kinetic:
        assert gravity is not None and ng.center is not None
        root, rel = float(np.sqrt(gravity.mass)), gravity.center_of_mass - ng.center
        lower_t = gravity.inertia_factor_t()
    else:
        root, rel, lower_t = 0.0, np.zeros(0), _NO_FACTOR
    run = core.tie_break_factor_into if is_active() else interpreted(core.tie_break_factor_into)
    run(kinetic, root, np.array(rel, dtype=np.float64), lower_t, float(ng.velocity_scale), ng.row_scale,
        ng.twist_map, out)
    return out, name


def kinetic_tie_break(grasp: Grasp, tie_break: str) -> bool:
    """Does ``tie_break`` ("auto", "kinetic_energy", "norm") pick least kinetic energy for this
    grasp? (Only when it knows its inertia; "kinetic_energy" without it is refused.)"""
    if tie_break in ("auto", "kinetic_energy") and grasp.gravity is not None and grasp.gravity.inertia is not None:
        return True
    if tie_break == "kinetic_energy":
        raise GraspInputError("tie_break", "kinetic_energy needs gravity with mass and inertia (gravity.inertia)")
    return False


def _physical(grasp: Grasp, ng: NormalizedGrasp) -> tuple[FloatArray, FloatArray]:
    """The grasp's g_ext and J_n theta_dot as writable arrays (the type the compiled cache holds)."""
    if ng.physical_arrays is not None:
        return ng.physical_arrays
    return grasp.external_wrench.copy(), grasp.hand_normal_velocity.copy()


def run_core_motion(grasp: Grasp, ng: NormalizedGrasp, r_factor: FloatArray, engine: str, extras: bool,
                    tie_break_lp: bool) -> tuple[int, FloatArray, NDArray[np.bool_], NDArray[np.int64]]:
    """:func:`quasigrasp.core.motion.motion_single` on ``engine`` ("fast" or "highs"), HiGHS taking
    over after numerical trouble of the compiled engine: ``(status, fout, bout, info)`` with the
    packed physical outputs of :func:`quasigrasp.core.motion.motion_physical`."""
    n_q, n_c = ng.wrench_matrix.shape
    fout = np.empty(_packed_size(n_q, n_c))
    bout = np.empty(2 * n_c, dtype=np.bool_)
    info = np.empty(core.INFO_SIZE, dtype=np.int64)
    status = run_core(core.motion_single, engine, ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity,
                      r_factor, grasp.tolerances.as_array(n_c), extras, tie_break_lp, ng.twist_map, ng.velocity_scale,
                      ng.force_scale, *_physical(grasp, ng), fout, bout, info, trouble=(core.NUMERICAL_TROUBLE,))
    return int(status), fout, bout, info


def run_contacts_motion(grasp: Grasp, kinetic: bool, tie_break_lp: bool
                        ) -> tuple[int, FloatArray, NDArray[np.bool_], NDArray[np.int64], float]:
    """:func:`run_core_motion` of a grasp given by contact points whose normalised problem is not
    made yet, on the compiled engine: one compiled call normalises and solves
    (:func:`quasigrasp.core.motion.motion_of_contacts`, the same functions
    :meth:`~quasigrasp.grasp.Grasp.normalized` and :func:`run_core_motion` call, the same numbers).
    ``(status, fout, bout, info, force_scale)``."""
    assert grasp.points is not None
    n_q, n_c = grasp.wrench_matrix.shape
    dim = grasp.points.shape[1]
    fout = np.empty(_packed_size(n_q, n_c))
    bout = np.empty(2 * n_c, dtype=np.bool_)
    info = np.empty(core.INFO_SIZE, dtype=np.int64)
    gravity = grasp.gravity
    com = np.zeros(0) if gravity is None else np.array(gravity.center_of_mass, dtype=np.float64)
    if kinetic:
        assert gravity is not None
        root, lower_t = float(np.sqrt(gravity.mass)), gravity.inertia_factor_t()
    else:
        root, lower_t = 0.0, _NO_FACTOR
    ref = grasp.reference_point
    # writable C-ordered copies: the array types the compiled core's cache holds
    status, force_scale = run_core(
        core.motion_of_contacts, "fast", np.array(grasp.wrench_matrix, order="C"), grasp.external_wrench.copy(),
        grasp.hand_normal_velocity.copy(), np.array(grasp.points, dtype=np.float64, order="C"),
        np.zeros(dim) if ref is None else np.array(ref, dtype=np.float64), com, root, lower_t, kinetic,
        grasp.tolerances.as_array(n_c), True, tie_break_lp, fout, bout, info, trouble=(core.NUMERICAL_TROUBLE,))
    return int(status), fout, bout, info, float(force_scale)


_NO_FACTOR = np.zeros((0, 0))
_PACKED: dict[tuple[int, int], int] = {}


def _packed_size(n_q: int, n_c: int) -> int:
    """:func:`quasigrasp.core.motion.packed_size`, remembered per shape."""
    size = _PACKED.get((n_q, n_c))
    if size is None:
        size = _PACKED[(n_q, n_c)] = int(interpreted(core.packed_size)(n_q, n_c))
    return size


def predict_motion(grasp: Grasp, engine: str = "auto", tie_break: str = "auto", *, exact: bool = False
                   ) -> MotionResult:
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

    ``exact=True`` decides the status in exact rational arithmetic on the grasp's numbers
    (:mod:`quasigrasp.exact`), with a certificate (``exact_certificate``) that
    :func:`quasigrasp.check_certificate` verifies; the floor above is then indeterminate for
    certain (``exact_certificate.free_direction`` slides it sideways).
    """
    grasp = as_grasp(grasp)
    floating, force_scale = _predict_float(grasp, engine, tie_break)
    if floating is None:  # ill-conditioned: exact arithmetic decides, whatever the engine
        return _exact_predict_motion(grasp, engine, None)
    floating = _with_borderline(grasp, floating, force_scale)
    return _exact_predict_motion(grasp, engine, floating) if exact else floating


def _predict_float(grasp: Grasp, engine: str, tie_break: str) -> tuple[MotionResult | None, float]:
    """The floating-point answer and the force scale F of the normalisation; None for an
    ill-conditioned grasp (``tolerances.conditioning``: a singular value of the normalised W
    between roundoff and ``conditioning`` times the largest), whose answer would depend on the
    engine's own tolerances."""
    if tie_break not in ("auto", "kinetic_energy", "norm", "lp"):
        raise GraspInputError("tie_break", f"expected auto, kinetic_energy, norm or lp, got {tie_break!r}")
    grasp = as_grasp(grasp)
    engine = engine_for(engine, grasp.n_c)  # "auto": HiGHS for big grasps
    n_q, n_c = grasp.wrench_matrix.shape
    metric = "norm" if tie_break == "lp" else tie_break
    if engine == "fast" and grasp.points is not None and "_normalized" not in grasp.__dict__:
        kinetic = kinetic_tie_break(grasp, metric)
        metric_name = "least_kinetic_energy" if kinetic else "least_norm"
        code, fout, bout, info_arr, force_scale = run_contacts_motion(grasp, kinetic, tie_break == "lp")
    else:
        ng = grasp.normalized()
        r_factor, metric_name = tie_break_factor(grasp, ng, metric)
        code, fout, bout, info_arr = run_core_motion(grasp, ng, r_factor, engine, True, tie_break == "lp")
        force_scale = ng.force_scale
    return _motion_result(grasp, code, fout, bout, info_arr.tolist(), n_q, n_c, metric_name), force_scale


def _motion_result(grasp: Grasp, code: int, fout: FloatArray, bout: NDArray[np.bool_], info: list[int], n_q: int,
                   n_c: int, metric_name: str) -> MotionResult | None:
    """The :class:`MotionResult` of the core's packed answer (:func:`run_core_motion`)."""
    k = 2 * n_q + n_c  # fout: q_dot, q_lp, forces | free (n_q x n_q) | falling twist, crushing | 3 powers
    tail = k + n_q * n_q
    if code == core.ILL_CONDITIONED:
        return None
    if code == core.NUMERICAL_TROUBLE:
        raise RuntimeError("motion: the LP engines met numerical trouble on this grasp")
    if code == core.INFEASIBLE_MOTION:
        return construct(
            MotionResult, MotionStatus.INFEASIBLE, None, None, None,
            crushing_intensities=fout[tail + n_q: tail + n_q + n_c] if info[core.INFO_CERTIFICATE] else None,
            message="the hand's motion violates (3'): it would crush the object",
        )
    if code == core.UNSTABLE:
        return construct(
            MotionResult, MotionStatus.UNSTABLE, None, None, None,
            unstable_twist=fout[tail: tail + n_q] if info[core.INFO_CERTIFICATE] else None,
            falling_acceleration=_falling(grasp),
            message="the velocity formulation is unbounded (no equilibrium): unstable (Theorem 4)",
        )
    unique = code == core.FIRST_ORDER_STABLE
    if unique:
        used = "unique"
    elif info[core.INFO_FACE_FOUND]:
        used = metric_name
    else:
        used = "lp"
    k_free = int(info[core.INFO_FREE_DIMENSION])
    kept = bout[:n_c].tolist()
    power, hand_power, residual = fout[-3:].tolist()
    return construct(
        MotionResult, MotionStatus.FIRST_ORDER_STABLE if unique else MotionStatus.INDETERMINATE,
        fout[:n_q],
        fout[2 * n_q: k],
        tuple(["maintained" if t else "breaking" for t in kept]),
        velocity_tie_break=used,
        power=power,
        hand_power=hand_power,
        power_residual=residual,
        active_contacts=tuple([i for i, a in enumerate(bout[n_c:].tolist()) if a]),
        tight_contacts=tuple([i for i, t in enumerate(kept) if t]),
        free_directions=fout[k:tail].reshape(n_q, n_q)[:, :k_free] if k_free else None,
        free_dimension=k_free,
        corollary_5_2=bool(info[core.INFO_COROLLARY_5_2]),
        active_contacts_independent=bool(info[core.INFO_INDEPENDENT]),
        lp_velocity=fout[n_q: 2 * n_q],
        message="" if unique else "first-order indeterminate velocity (Theorem 5): "
        "stability needs higher-order information",
    )


def exact_motion(grasp: Grasp, engine: str = "auto") -> MotionResult:
    """The motion of an ill-conditioned grasp as :func:`predict_motion` gives it: decided in exact
    arithmetic, with no floating-point answer to compare (the batch kernels' rows of such grasps)."""
    return _exact_predict_motion(as_grasp(grasp), engine, None)


#: the note of a motion decided in exact arithmetic because the grasp is ill-conditioned
ILL_CONDITIONED_NOTE = ("decided in exact arithmetic: the wrench matrix nearly loses rank (tolerances.conditioning), "
                        "where floating-point engines disagree")


def _with_borderline(grasp: Grasp, result: MotionResult, force_scale: float) -> MotionResult:
    """``result`` marked borderline when its status was decided within tolerance of a boundary
    (``force_scale`` the normalisation's F):
    an indeterminate velocity (always), a first-order stable one whose smallest active force
    (normalised) is within :data:`quasigrasp.exact.hint.BORDERLINE_FACTOR` tolerances of 0, an
    unstable or infeasible one without a certificate above tolerance."""
    status = result.status
    if status is MotionStatus.INDETERMINATE:
        borderline = True
    elif status is MotionStatus.FIRST_ORDER_STABLE:
        forces = result.contact_forces
        borderline = False
        if forces is not None and result.active_contacts:
            smallest = min(abs(float(forces[i])) for i in result.active_contacts) / force_scale
            borderline = near(smallest, grasp.tolerances.positive)
    elif status is MotionStatus.UNSTABLE:
        borderline = result.unstable_twist is None
    else:
        borderline = result.crushing_intensities is None
    if not borderline:
        return result
    return dataclasses.replace(result, borderline=True, message=with_hint(result.message, True))


def _floats(values: tuple[Fraction, ...] | list[Fraction]) -> FloatArray:
    return np.array([float(v) for v in values], dtype=np.float64) + 0.0


def _unit(values: tuple[Fraction, ...] | list[Fraction]) -> FloatArray:
    v = _floats(values)
    norm = float(np.linalg.norm(v))
    return v / norm if norm > 0 else v


def _exact_predict_motion(grasp: Grasp, engine: str, floating: MotionResult | None) -> MotionResult:
    """:func:`predict_motion` with ``exact=True`` (:func:`quasigrasp.exact.motion.exact_motion`), or
    of an ill-conditioned grasp (``floating`` None)."""
    from ..exact.data import exact_problem
    from ..exact.motion import exact_motion

    p = exact_problem(grasp)
    ex = exact_motion(p, resolve_engine(engine))
    status = MotionStatus(ex.status)
    if floating is None:
        falling = _falling(grasp) if status is MotionStatus.UNSTABLE else None
        base = MotionResult(status, None, None, None, falling_acceleration=falling)
        differs = f"; {ILL_CONDITIONED_NOTE}"
    else:
        base = floating if floating.status is status else MotionResult(status, None, None, None)
        differs = "" if floating.status is status else (
            f"; the floating-point answer, deciding by tolerances, is {floating.status.value}")
    reset = {"velocity_tie_break": None, "power": None, "hand_power": None, "power_residual": None,
             "active_contacts": (), "tight_contacts": (), "free_directions": None, "free_dimension": None,
             "corollary_5_2": None, "active_contacts_independent": None, "unstable_twist": None,
             "crushing_intensities": None, "lp_velocity": None, "borderline": False, "exact": True,
             "exact_certificate": ex.certificate}
    if status is MotionStatus.INFEASIBLE:
        assert ex.crushing is not None
        return dataclasses.replace(base, object_velocity=None, contact_forces=None, contact_modes=None, **{
            **reset, "crushing_intensities": _floats(ex.crushing),
            "message": "the hand's motion violates (3'): it would crush the object (exact)" + differs})
    if status is MotionStatus.UNSTABLE:
        assert ex.falling_twist is not None
        return dataclasses.replace(base, object_velocity=None, contact_forces=None, contact_modes=None, **{
            **reset, "unstable_twist": _unit(ex.falling_twist),
            "message": "the velocity formulation is unbounded (no equilibrium): unstable (Theorem 4, exact)" + differs})
    assert ex.velocity is not None and ex.intensities is not None
    q, c = ex.velocity, ex.intensities
    g, b = p.g, p.b
    unique = status is MotionStatus.FIRST_ORDER_STABLE
    free = [list(v) for v in ex.free_directions] if not unique else []
    tight = set(ex.tight)
    active_w = [[row[j] for j in ex.active] for row in p.W]
    from ..exact.rational import rank

    independent = (rank(active_w) if ex.active else 0) == len(ex.active)
    cor52 = all(sum((gi * vi for gi, vi in zip(g, v, strict=True)), Fraction(0)) == 0 for v in ex.free_directions)
    power = -sum((gi * qi for gi, qi in zip(g, q, strict=True)), Fraction(0))
    hand = sum((bi * ci for bi, ci in zip(b, c, strict=True)), Fraction(0))
    message = "" if unique else ("first-order indeterminate velocity (Theorem 5, exact): stability needs "
                                 "higher-order information; object_velocity is an optimal vertex of (13)")
    return dataclasses.replace(base, object_velocity=_floats(q), contact_forces=_floats(c), contact_modes=tuple(
        "maintained" if i in tight else "breaking" for i in range(p.n_c)), **{
        **reset, "velocity_tie_break": "unique" if unique else "lp", "power": float(power),
        "hand_power": float(hand), "power_residual": float(abs(power - hand)), "active_contacts": ex.active,
        "tight_contacts": ex.tight,
        "free_directions": np.column_stack([_unit(v) for v in free]) if free else None,
        "free_dimension": len(free), "corollary_5_2": cor52, "active_contacts_independent": independent,
        "lp_velocity": _floats(q), "exact_velocity": q, "exact_forces": c,
        "message": (message + differs).lstrip("; ")})
