"""Strong force closure: Theorem 3, the LP (37)–(39) and its two-stage measure (Section III-C).

With ``c_row = -W_n^+ g_ext`` fixed (Theorem 3's proof), the printed test is

    max 1^T c_null   s.t.   W_n c_null = 0                      (22)
                            c_row + c_null >= 0                 (23), with (38) implied
                            c_null >= 0                         (39)
                            A c_null >= h                       (28)   default box

The yes/no answer follows Theorem 3 itself, which does not depend on the size of g_ext:
the grasp has strong force closure iff it has no form closure, is in equilibrium
(``W_n c_row = -g_ext``), and some nonnegative null vector of W_n is positive on every
contact where c_row is negative. The set of contacts on which *some* nonnegative null
vector is positive (the "squeezable" contacts, whose intensities can grow without bound) is
found exactly by one LP (:func:`squeezable_contacts`); the paper's brute force, one LP per
contact maximising its own null intensity, is :func:`max_null_intensities`.

The two-stage measure: stage 1 finds the squeezable set S, stage 2 is the form-closure LP
with the slack d on S only: ``max d  s.t.  W c = 0, c_i >= d (i in S), c >= 0, box``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core import closure as core
from ..core.jit import resolve_engine, run_core
from ..exact.certificates import StrongForceClosureCertificate
from ..exact.hint import near, with_hint
from ..grasp import Grasp, as_grasp
from ..lp import LinearProgram, LPStatus, solve
from ..results import ClosureStatus, Result, json_meta
from ..validation import GraspInputError
from . import size
from .form import FormClosureResult, Normalization, form_closure
from .size import engine_for

__all__ = [
    "StrongForceClosureResult",
    "closure_type",
    "max_null_intensities",
    "squeezable_contacts",
    "strong_force_closure",
]

FloatArray = NDArray[np.float64]


def squeezable_contacts(w: FloatArray, engine: str = "auto", tol: float = 1e-9) -> NDArray[np.bool_]:
    """Contacts i for which some c >= 0 with ``W c = 0`` has ``c_i > 0`` (the largest support of
    the nonnegative null vectors; :func:`quasigrasp.core.closure.squeezable_support`).

    >>> squeezable_contacts(np.array([[1.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]))
    array([ True,  True, False])
    """
    w = np.ascontiguousarray(w, dtype=np.float64)
    support = np.zeros(w.shape[1], dtype=np.bool_)
    st = run_core(core.squeezable_single, resolve_engine(engine), w, tol, support)
    if st != 0:
        raise RuntimeError(f"squeezable-contacts LP: status {st}")
    return support


def max_null_intensities(w: FloatArray, engine: str = "auto") -> FloatArray:
    """For each contact i, ``max c_i  s.t.  W c = 0,  0 <= c <= 1`` (the paper's brute force
    after Table II, for nullity > 1; :func:`quasigrasp.core.closure.max_null_intensities`).
    Positive entries are the squeezable contacts.

    >>> max_null_intensities(np.array([[1.0, -1.0], [0.0, 0.0], [0.0, 0.0]]))
    array([1., 1.])
    """
    w = np.ascontiguousarray(w, dtype=np.float64)
    out = np.zeros(w.shape[1])
    st = run_core(core.max_null_intensities, resolve_engine(engine), w, out)
    if st != 0:
        raise RuntimeError(f"max-null-intensity LPs: status {st}")
    return out + 0.0


def _box_or_rows(
    n_c: int, normalization: Normalization | None, lower: FloatArray
) -> tuple[list[FloatArray], list[FloatArray], list[FloatArray], FloatArray, FloatArray]:
    """Bounds for ``lower <= c`` with either the box ``c <= 1`` or the rows ``A c >= h``."""
    rows: list[FloatArray] = []
    lo: list[FloatArray] = []
    up: list[FloatArray] = []
    col_upper = np.ones(n_c) if normalization is None else np.full(n_c, np.inf)
    if normalization is not None:
        rows.append(normalization.A)
        lo.append(normalization.h)
        up.append(np.full(normalization.A.shape[0], np.inf))
    return rows, lo, up, lower, col_upper


def _clean(x: FloatArray, tiny: float = 1e-12) -> FloatArray:
    """A copy with |x_i| < tiny set to 0 (no -0.0 or 1e-17 noise in reports)."""
    out = np.where(np.abs(x) < tiny, 0.0, x)
    return out + 0.0


def strong_force_closure_lp(
    w: FloatArray, c_row: FloatArray, normalization: Normalization | None = None
) -> LinearProgram:
    """The LP (37), (22), (23), (39), (28) with c_row fixed; variables c_null."""
    n_q, n_c = w.shape
    rows, lo, up, col_lower, col_upper = _box_or_rows(n_c, normalization, np.maximum(0.0, -c_row))
    a = np.vstack([w, *rows]) if rows else w
    row_lower = np.concatenate([np.zeros(n_q), *lo])
    row_upper = np.concatenate([np.zeros(n_q), *up])
    return LinearProgram(-np.ones(n_c), a, row_lower, row_upper, col_lower, col_upper)


def two_stage_measure(
    w: FloatArray, support: NDArray[np.bool_], normalization: Normalization | None = None,
    engine: str = "auto",
) -> tuple[float, FloatArray]:
    """Stage 2 of the quantitative test: ``max d`` with ``c_i >= d`` on ``support`` only
    (:func:`quasigrasp.core.closure.two_stage_measure`)."""
    n_c = w.shape[1]
    support = np.asarray(support, dtype=np.bool_)
    if n_c > core.LARGE_N_C and support.any() and not (normalization is None and support.all()):
        # a row c_i >= d per contact: sparse, to HiGHS (the dense core would hold n_c^2 entries)
        from ._sparse import two_stage_sparse

        st, d, c = two_stage_sparse(w, support, None if normalization is None else normalization.A,
                                    None if normalization is None else normalization.h)
        if st == 2:
            raise GraspInputError("normalization", "(A, h) does not bound the LP (28)")
        if st != 0:
            raise RuntimeError(f"two-stage measure LP: status {st}")
        return d, _clean(c)
    c = np.zeros(n_c)
    if normalization is None:
        args = (w, support, np.zeros((0, n_c)), np.zeros(0), True, c)
    else:
        args = (w, support, normalization.A, normalization.h, False, c)
    st, d = run_core(core.two_stage_measure, resolve_engine(engine), *args)
    if st == 2:
        raise GraspInputError("normalization", "(A, h) does not bound the LP (28)")
    if st != 0:
        raise RuntimeError(f"two-stage measure LP: status {st}")
    return float(d), _clean(c)


@dataclass(frozen=True)
class StrongForceClosureResult(Result):
    """Outcome of the strong-force-closure test.

    ``status`` closed (strong force closure, Theorem 3) or open, as ``strong_force_closure``.
    ``objective``/``null_intensities`` are the printed LP (37)'s (nan - null in JSON - and
    None when ``lp_feasible`` is False: the box (28) cannot hold ``c_row + c_null >= 0``,
    although Theorem 3 may hold). ``row_intensities`` is c_row (physical units);
    ``squeezable`` the contacts whose intensities can grow without bound;
    ``max_null_intensities`` the per-contact brute-force LP values; ``measure`` the two-stage
    quantitative measure (0 without squeezable contacts) and ``measure_intensities`` its c;
    ``message`` why. ``borderline`` (floating point): a decision within tolerance of its
    boundary (the form-closure one, a c_row entry near 0, a squeezable intensity near the
    tolerance): run with ``exact=True``. With ``exact=True``: ``exact_objective`` is LP (37)'s
    optimum as a Fraction (None when infeasible) and ``exact_certificate`` the
    :class:`~quasigrasp.exact.certificates.StrongForceClosureCertificate`; the float fields are
    the floats of the exact values.
    """

    status: ClosureStatus
    strong_force_closure: bool
    objective: float
    null_intensities: FloatArray | None
    lp_feasible: bool
    row_intensities: FloatArray
    in_equilibrium: bool
    squeezable: NDArray[np.bool_]
    max_null_intensities: FloatArray | None
    measure: float
    measure_intensities: FloatArray
    nullity: int
    form_closure: bool = field(metadata=json_meta(json=False))  # the form-closure section says it
    message: str = ""
    borderline: bool = False
    exact: bool = False
    exact_objective: Fraction | None = None
    exact_certificate: StrongForceClosureCertificate | None = None


def strong_force_closure(
    grasp: Grasp,
    normalization: tuple[ArrayLike, ArrayLike] | Normalization | None = None,
    engine: str = "auto",
    form: FormClosureResult | None = None,
    per_contact: bool = True,
    *,
    exact: bool = False,
) -> StrongForceClosureResult:
    """The strong-force-closure test (Theorem 3, LP (37)–(39)) and its two-stage measure.

    ``exact=True`` decides it in exact rational arithmetic (:mod:`quasigrasp.exact`;
    ``form``, if given, is recomputed exactly unless it is an exact result).

    Table II's square, a = 0.4 (gravity on contact 1):

    >>> g = Grasp.from_matrices([[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]], [0, -1, 0])
    >>> r = strong_force_closure(g)
    >>> r.strong_force_closure, round(r.objective, 6), r.null_intensities.round(6).tolist()
    (True, 2.0, [0.0, 0.7, 0.3, 1.0])
    """
    grasp = as_grasp(grasp)
    engine = engine_for(engine, grasp.n_c)
    tol = grasp.tolerances
    ng = grasp.normalized()
    w = ng.wrench_matrix
    n_c = w.shape[1]
    normalization = Normalization.coerce(normalization, n_c)
    if exact:
        if form is None or not form.exact:
            form = form_closure(grasp, normalization, engine, exact=True)
        return _exact_strong(grasp, normalization, engine, form, per_contact)
    if form is None:
        form = form_closure(grasp, normalization, engine)
    c_row_n = np.zeros(n_c)
    squeeze = np.zeros(n_c, dtype=np.bool_)
    c_null_box = np.zeros(n_c)
    flags = np.zeros(4, dtype=np.bool_)
    args = (w, ng.external_wrench, ng.force_scale, tol.as_array(), c_row_n, squeeze, c_null_box, flags)
    st, objective, _ = run_core(core.strong_force_single, engine, *args)
    if st != 0:
        raise RuntimeError(f"strong-force-closure LPs: status {st}")
    objective = float(objective)
    in_equilibrium = bool(flags[core.FLAG_EQUILIBRIUM])
    nullity = n_c - form.rank
    negative = c_row_n < -tol.positive
    # the printed LP (37) takes c_row in the units of the grasp (c_row = -W^+ g_ext), so a
    # large g_ext can make it infeasible within the box (28) although Theorem 3 holds
    c_row = ng.intensity_to_physical(c_row_n)
    if normalization is None:
        lp_feasible = bool(flags[core.FLAG_LP_FEASIBLE])
        c_null = _clean(c_null_box) if lp_feasible else None
    else:
        sol = solve(strong_force_closure_lp(w, c_row, normalization), engine)
        if sol.status is LPStatus.UNBOUNDED:
            raise GraspInputError("normalization", "(A, h) does not bound the LP (28)")
        lp_feasible = sol.status is LPStatus.OPTIMAL
        objective = -sol.objective if lp_feasible else float("nan")
        c_null = _clean(sol.x) if lp_feasible else None
        if lp_feasible and abs(objective) <= tol.positive:
            objective = 0.0
    measure, measure_c = two_stage_measure(w, squeeze, normalization, engine)
    per_skipped = per_contact and n_c > size.PER_CONTACT_LIMIT
    per = max_null_intensities(w, engine) if per_contact and not per_skipped else None

    sfc = bool(flags[core.FLAG_STRONG])  # Theorem 3, decided by the core
    if flags[core.FLAG_FORM_CLOSURE]:
        reason = "the grasp has form closure (strong force closure excludes it)"
    elif not in_equilibrium:
        reason = "no equilibrium: g_ext is not in the range of W_n"
    elif not squeeze.any():
        reason = "no nonnegative null vector of W_n: no intensity can grow without bound"
    elif not sfc:
        bad = np.flatnonzero(negative & ~squeeze).tolist()
        reason = f"c_row is negative on contacts {bad}, which cannot be squeezed"
    else:
        reason = "contacts " + str(np.flatnonzero(squeeze).tolist()) + " can be squeezed without bound"
        if not lp_feasible:
            reason += " (the printed LP (37) is infeasible within the box (28) for this g_ext)"
    if per_skipped:
        reason += "; " + size.per_contact_note(n_c, "max_null_intensities")
    borderline = form.borderline or any(near(v, tol.positive) for v in c_row_n.tolist())
    if per is not None:
        borderline = borderline or any(near(v, tol.positive) for v in per.tolist())
    if nullity > n_c - ng.wrench_matrix.shape[0] and in_equilibrium:  # rank-deficient W: g_ext on a subspace
        residual = ng.wrench_matrix @ c_row_n + ng.external_wrench
        borderline = borderline or near(float(np.max(np.abs(residual))), max(tol.feasibility, tol.equilibrium))
    return StrongForceClosureResult(
        status=ClosureStatus.CLOSED if sfc else ClosureStatus.OPEN,
        strong_force_closure=sfc,
        objective=objective,
        null_intensities=c_null,
        lp_feasible=lp_feasible,
        row_intensities=c_row,
        in_equilibrium=in_equilibrium,
        squeezable=squeeze,
        max_null_intensities=per,
        measure=measure if sfc or form.form_closure else 0.0,
        measure_intensities=measure_c,
        nullity=nullity,
        form_closure=form.form_closure,
        message=with_hint(reason, borderline),
        borderline=borderline,
    )


def _floats(values: tuple[Fraction, ...] | list[Fraction]) -> FloatArray:
    return np.array([float(v) for v in values], dtype=np.float64) + 0.0


def _exact_strong(grasp: Grasp, normalization: Normalization | None, engine: str, form: FormClosureResult,
                  per_contact: bool) -> StrongForceClosureResult:
    """:func:`strong_force_closure` with ``exact=True``
    (:func:`quasigrasp.exact.closure.exact_strong_force_closure`)."""
    from ..exact.closure import ExactFormClosure, exact_strong_force_closure
    from ..exact.data import exact_problem

    problem = exact_problem(grasp)
    cert = form.exact_certificate
    assert cert is not None
    ex_form = ExactFormClosure(cert.closed, cert.rank, cert.measure, (), cert.twist, cert)
    norm = None if normalization is None else ([[Fraction(v) for v in row] for row in normalization.A.tolist()],
                                               [Fraction(v) for v in normalization.h.tolist()])
    try:
        ex = exact_strong_force_closure(problem, ex_form, norm, per_contact, engine)
    except ValueError:
        raise GraspInputError("normalization", "(A, h) does not bound the LP (28)") from None
    squeeze = np.array(ex.squeezable, dtype=np.bool_)
    if form.form_closure:
        reason = "the grasp has form closure (strong force closure excludes it)"
    elif not ex.in_equilibrium:
        reason = "no equilibrium: g_ext is not in the range of W_n (exact)"
    elif not squeeze.any():
        reason = "no nonnegative null vector of W_n: no intensity can grow without bound (exact)"
    elif not ex.strong_force_closure:
        reason = f"c_row is negative on contacts {list(ex.negative_unsqueezable)}, which cannot be squeezed (exact)"
    else:
        reason = "contacts " + str(np.flatnonzero(squeeze).tolist()) + " can be squeezed without bound (exact)"
        if not ex.lp_feasible:
            reason += " (the printed LP (37) is infeasible within the box (28) for this g_ext)"
    floating = strong_force_closure(grasp, normalization, engine, per_contact=False)
    if floating.strong_force_closure != ex.strong_force_closure:
        reason += f"; the floating-point test, deciding by tolerances, says {floating.status.value}"
    sfc = ex.strong_force_closure
    return StrongForceClosureResult(
        status=ClosureStatus.CLOSED if sfc else ClosureStatus.OPEN,
        strong_force_closure=sfc,
        objective=float(ex.objective) if ex.objective is not None else float("nan"),
        null_intensities=None if ex.null_intensities is None else _floats(ex.null_intensities),
        lp_feasible=ex.lp_feasible,
        row_intensities=_floats(ex.row_intensities),
        in_equilibrium=ex.in_equilibrium,
        squeezable=squeeze,
        max_null_intensities=None if ex.max_null_intensities is None else _floats(ex.max_null_intensities),
        measure=float(ex.measure) if sfc or form.form_closure else 0.0,
        measure_intensities=_floats(ex.measure_intensities),
        nullity=problem.n_c - form.rank,
        form_closure=form.form_closure,
        message=reason,
        exact=True,
        exact_objective=ex.objective,
        exact_certificate=ex.certificate,
    )


def closure_type(form: FormClosureResult, strong: StrongForceClosureResult) -> str:
    """The closure class of ``analyze``: "form", "strong_force" or "force"."""
    if form.form_closure:
        return "form"
    if strong.strong_force_closure:
        return "strong_force"
    return "force"
