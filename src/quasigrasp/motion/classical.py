"""The "classical" approach to quasi-static frictionless motion, by enumeration (Section II).

Trinkle (1992), Section II: "(3), (5), and (6) can be used, in what we call the 'classical'
approach, to determine the quasi-static, instantaneous velocity of the object caused by the
instantaneous joint velocities. This is accomplished by considering all 2^{n_c} possible
combinations of contact interactions (i.e., sliding or breaking). For each combination, one
must solve for the object velocity q_dot, check that the contacts presumed to be breaking
satisfy the kinematic constraints (3), and finally test the feasibility of the equilibrium
equations, (5) and (6)." The abstract adds that the remaining combination "(sometimes there
are more than one)" gives the velocity and the contact forces, and the end of Section II
mentions the cheaper variant that forgoes degenerate solutions and solves only the
C(n_c, n_q) systems "corresponding to the possible ways to maintain n_q contacts".

A combination splits the contacts into maintained ``M`` and breaking ``B`` ones
(``A = W_n^T``, ``b = J_n theta_dot``, all on the normalised problem of
:mod:`quasigrasp.tolerances`). It is *consistent* when

* kinematics: some q_dot has ``A_M q_dot = b_M`` and ``A_B q_dot > b_B`` (a breaking contact
  separates: its slack exceeds the feasibility tolerance);
* equilibrium (5), (6): some ``c_M >= 0`` has ``W_M c_M = -g_ext`` (zero force on ``B``).

When ``W_M`` has rank n_q the velocity of the combination is unique (least squares plus a
consistency check); otherwise the kinematic set is a relatively open subset of an affine
space and q_dot is not unique. If ``rank W_M = rank W_n`` the slacks of ``B`` are constant
on that affine space, so the check is direct; otherwise a small LP
``max t  s.t.  A_B (q0 + N z) - t >= b_B,  t <= 1`` decides it (HiGHS, only for combinations
that already passed equilibrium). Equilibrium is an exact solve when ``W_M`` has independent
columns and NNLS otherwise. The checks are batched with numpy over all combinations of one
size; a combination that fails the cheaper test is not given the dearer one, but every
combination is tested.

Status, in the vocabulary of :class:`quasigrasp.motion.MotionStatus`:

* ``infeasible``: no combination is kinematically consistent (``W_n^T q_dot >= b`` is empty;
  decided on the combinations with ``rank W_M = rank W_n``, since a nonempty polyhedron has
  a minimal face);
* ``unstable``: some are kinematically consistent, none passes equilibrium;
* ``first_order_stable``: exactly one consistent combination, with a unique q_dot;
* ``indeterminate``: several consistent combinations, or one with a nonunique q_dot.

An optimal pair (q_dot, c_n) of the velocity/force formulations is exactly a consistent
combination with ``M`` the contacts tight at q_dot (complementary slackness), so the status
agrees with :func:`quasigrasp.motion.predict_motion`, and the consistent combinations are the
faces of the feasible polyhedron that lie in the LP's optimal face.

A box on a level floor under gravity: it may stay, or slide sideways at any speed:

>>> from quasigrasp import Grasp, Gravity
>>> box = Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]],
...                    gravity=Gravity(1.0, [0, 1], [0, -9.81]))
>>> r = classical_motion(box)
>>> r.status.value, r.combinations_checked, [s.velocity_unique for s in r.solutions]
('indeterminate', 4, [False])
>>> r.solutions[0].contact_modes, r.solutions[0].contact_forces.round(6).tolist()
(('maintained', 'maintained'), [4.905, 4.905])
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from ..grasp import Grasp, as_grasp, null_space, numerical_rank
from ..lp import LinearProgram, LPStatus, solve
from ..results import Record, Result
from ..tolerances import DEFAULT_TOLERANCES, Tolerances
from ..validation import GraspInputError
from .velocity import MotionStatus

__all__ = [
    "STATUS_CODES",
    "ClassicalResult",
    "ClassicalSolution",
    "classical_motion",
    "classical_status",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: ``classical_status`` returns ``STATUS_CODES.index(status)``.
STATUS_CODES: tuple[MotionStatus, ...] = (
    MotionStatus.FIRST_ORDER_STABLE,
    MotionStatus.INDETERMINATE,
    MotionStatus.UNSTABLE,
    MotionStatus.INFEASIBLE,
)

_VARIANTS = ("all", "square")


@dataclass(frozen=True)
class ClassicalSolution(Record):
    """One consistent contact-mode combination (physical units).

    ``contact_modes`` "maintained"/"breaking" per contact (the hypothesis of the
    combination); ``object_velocity`` its q_dot (when not unique, a representative: the
    least-norm point of ``{W_M^T q = b_M}`` when that point separates the breaking contacts,
    else a point of the combination's kinematic set near it); ``contact_forces`` c_n with
    zeros at breaking contacts (when ``forces_unique`` is False, one of several
    equilibrium solutions); ``velocity_unique`` whether q_dot is unique (rank W_M = n_q).
    """

    contact_modes: tuple[str, ...]
    object_velocity: FloatArray
    contact_forces: FloatArray
    velocity_unique: bool
    forces_unique: bool = True


@dataclass(frozen=True)
class ClassicalResult(Result):
    """What the classical enumeration finds: the status and every consistent combination.

    ``combinations_checked`` is 2^n_c for variant "all", C(n_c, n_q) for "square".
    ``complete`` is False for "square": it cannot see degenerate or indeterminate solutions
    (nonunique q_dot, or more or fewer than n_q maintained contacts).
    """

    status: MotionStatus
    solutions: tuple[ClassicalSolution, ...]
    combinations_checked: int
    variant: str
    message: str
    complete: bool = True

    @property
    def object_velocity(self) -> FloatArray | None:
        """q_dot when exactly one solution was found, else None."""
        return self.solutions[0].object_velocity if len(self.solutions) == 1 else None


@dataclass(frozen=True)
class _Found:
    """A consistent combination on the normalised problem."""

    maintained: BoolArray
    q: FloatArray
    c: FloatArray
    velocity_unique: bool
    forces_unique: bool


# ---------------------------------------------------------------------------- batched algebra


@functools.lru_cache(maxsize=512)
def _combos(n: int, k: int) -> NDArray[np.intp]:
    """All k-subsets of range(n), lexicographic, one per row (cached, read-only)."""
    count = math.comb(n, k)
    if k == 0:
        out = np.zeros((1, 0), dtype=np.intp)
    else:
        out = np.fromiter(
            itertools.chain.from_iterable(itertools.combinations(range(n), k)),
            dtype=np.intp,
            count=count * k,
        ).reshape(count, k)
    out.setflags(write=False)
    return out


def _batched_svd(am: FloatArray, rtol: float) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """SVD of each (k x n_q) matrix; returns U, s, Vt, and 1/s with small s zeroed."""
    u, s, vt = np.linalg.svd(am, full_matrices=False)
    smax = s[:, :1]
    keep = (s > rtol * smax) & (smax > 0.0)
    inv = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
    return u, s, vt, inv


def _slack_tol(a: FloatArray, q: FloatArray, b: FloatArray, tol: float) -> FloatArray:
    """Per-contact tolerance ``tol (1 + |a_i|^T |q| + |b_i|)``, the slack at which contact i is
    tight: :func:`quasigrasp.core.motion.slack_tolerance` (the one rule, also the LP path's),
    vectorised over the contacts (the rows of ``a``) and the points (q is (n_q,) or (N, n_q))."""
    return tol * (1.0 + np.abs(q) @ np.abs(a).T + np.abs(b))


def _equilibrium_one(wm: FloatArray, g: FloatArray, tol: Tolerances) -> FloatArray | None:
    """c >= 0 with ``wm c = -g`` by NNLS (dependent columns), or None."""
    if wm.shape[1] == 0:
        return np.zeros(0) if np.max(np.abs(g)) <= tol.feasibility else None
    c, _ = nnls(wm, -g, maxiter=tol.nnls_iterations_per_variable * (wm.shape[1] + wm.shape[0]))
    resid = np.abs(wm @ c + g)
    if np.all(resid <= tol.feasibility * (1.0 + np.abs(wm) @ c + np.abs(g))):
        return c
    return None


def _strict_lp(
    a_m: FloatArray, a_b: FloatArray, b_b: FloatArray, q0: FloatArray, tol: Tolerances
) -> FloatArray | None:
    """A point of ``{a_m q = b_m, a_b q > b_b}`` (q0 solves the equalities), or None.

    ``max t  s.t.  a_b (q0 + N z) - t >= b_b,  t <= 1`` with N a basis of null(a_m).
    """
    n_q = q0.shape[0]
    nb = null_space(a_m, tol.rank) if a_m.shape[0] else np.eye(n_q)
    p = nb.shape[1]
    rows = np.hstack([a_b @ nb, -np.ones((a_b.shape[0], 1))])
    cost = np.zeros(p + 1)
    cost[-1] = -1.0
    col_upper = np.concatenate([np.full(p, np.inf), [1.0]])
    lp = LinearProgram(cost, rows, b_b - a_b @ q0, np.full(a_b.shape[0], np.inf), None, col_upper)
    sol = solve(lp, "highs")
    if sol.status is not LPStatus.OPTIMAL:
        raise RuntimeError(f"classical kinematics LP: solver returned {sol.status.value} {sol.message}")
    q = q0 + nb @ sol.x[:p]
    slack = a_b @ q - b_b
    if not np.all(slack > _slack_tol(a_b, q, b_b, tol.feasibility)):
        return None
    return _towards(a_b, b_b, q, q0, tol)


def _towards(
    a_b: FloatArray, b_b: FloatArray, q: FloatArray, q0: FloatArray, tol: Tolerances
) -> FloatArray:
    """Move the strictly separating point q towards q0 (the least-norm solution of the
    equalities) as far as keeps half its margin on every breaking contact."""
    slack = a_b @ q - b_b
    thresh = _slack_tol(a_b, q, b_b, tol.feasibility)
    d = q0 - q
    margin = slack - thresh
    rate = a_b @ d
    lam = 1.0
    shrinking = rate < 0.0
    if np.any(shrinking):
        lam = min(1.0, float(np.min(0.5 * margin[shrinking] / -rate[shrinking])))
    q_near = q + lam * d
    slack_near = a_b @ q_near - b_b
    if np.all(slack_near > _slack_tol(a_b, q_near, b_b, tol.feasibility)):
        return q_near
    return q


def _enumerate_all(
    w: FloatArray, g: FloatArray, b: FloatArray, tol: Tolerances
) -> tuple[list[_Found], bool]:
    """Every consistent combination of the 2^n_c; and whether any is kinematically consistent.

    Combinations with ``rank W_M = rank W_n`` are the candidate minimal faces of the
    polyhedron ``P = {W_n^T q >= b}``; the kinematic set of one is an affine space on which
    the slacks of B are constant, so its check is direct. For the others (rank-deficient
    W_M) that already pass equilibrium and whose least-norm point q0 does not separate B,
    the decision is deferred to the end: every face of a nonempty P contains a minimal face,
    so with ``J`` the kinematically consistent minimal faces whose maintained set contains
    M, the combination is inconsistent when J is empty, consistent when the maintained sets
    of J intersect to exactly M (the mean of their points separates B), and otherwise
    decided by the LP of :func:`_strict_lp` (the face may hold rays but no further vertex).
    """
    n_q, n_c = w.shape
    a = w.T
    rank_w = numerical_rank(w, tol.rank)
    bits = np.left_shift(np.int64(1), np.arange(n_c, dtype=np.int64))
    found: list[_Found] = []
    deferred: list[tuple[BoolArray, FloatArray, FloatArray, bool]] = []
    face_masks: list[NDArray[np.int64]] = []
    face_points: list[FloatArray] = []
    for k in range(n_c + 1):
        idx = _combos(n_c, k)
        n = idx.shape[0]
        maint = np.zeros((n, n_c), dtype=bool)
        maint[np.arange(n)[:, None], idx] = True
        if k == 0:
            q0 = np.zeros((1, n_q))
            rank_m = np.zeros(1, dtype=np.intp)
            u = s_inv = vt = None
        else:
            am = a[idx]  # (N, k, n_q)
            u, _, vt, s_inv = _batched_svd(am, tol.rank)
            rank_m = np.count_nonzero(s_inv, axis=1)
            coef = np.einsum("nkj,nk->nj", u, b[idx]) * s_inv
            q0 = np.einsum("nji,nj->ni", vt, coef)  # least-norm solution of A_M q = b_M
        slack = q0 @ a.T - b[None, :]  # (N, n_c)
        stol = _slack_tol(a, q0, b, tol.feasibility)
        eq_ok = np.all(np.where(maint, np.abs(slack) <= stol, True), axis=1)
        strict_ok = np.all(np.where(maint, True, slack > stol), axis=1)
        kin_direct = rank_m == rank_w  # slacks of B constant on the affine set
        kin_ok_direct = kin_direct & eq_ok & strict_ok
        if np.any(kin_ok_direct):
            face_masks.append(maint[kin_ok_direct] @ bits)
            face_points.append(q0[kin_ok_direct])
        # which combinations still need the equilibrium test
        candidates = kin_ok_direct | (~kin_direct & eq_ok)
        if not np.any(candidates):
            continue
        # equilibrium (5), (6): exact when the columns of W_M are independent
        cand = np.flatnonzero(candidates)
        independent = rank_m[cand] == k
        forces = np.zeros((cand.size, n_c))
        eq_pass = np.zeros(cand.size, dtype=bool)
        if k == 0:
            eq_pass[:] = np.max(np.abs(g)) <= tol.feasibility
        else:
            assert u is not None and vt is not None and s_inv is not None
            # c = pinv(W_M) (-g) = U S^-1 Vt (-g)
            cm = np.einsum("nkj,nj->nk", u[cand], s_inv[cand] * (vt[cand] @ -g))
            wm = np.transpose(a[idx[cand]], (0, 2, 1))  # (N, n_q, k)
            resid = np.abs(np.einsum("nik,nk->ni", wm, cm) + g[None, :])
            rtol_eq = tol.feasibility * (
                1.0 + np.einsum("nik,nk->ni", np.abs(wm), np.abs(cm)) + np.abs(g)[None, :]
            )
            in_span = np.all(resid <= rtol_eq, axis=1)
            nonneg = np.all(cm >= -tol.positive, axis=1)
            eq_pass |= independent & in_span & nonneg
            forces[np.arange(cand.size)[:, None], idx[cand]] = np.maximum(cm, 0.0)
            for j in np.flatnonzero(~independent & in_span):
                c = _equilibrium_one(wm[j], g, tol)
                if c is not None:
                    eq_pass[j] = True
                    forces[j] = 0.0
                    forces[j, idx[cand[j]]] = c
        for j in np.flatnonzero(eq_pass):
            row = int(cand[j])
            item = (maint[row].copy(), q0[row].copy(), forces[j].copy(), bool(independent[j]))
            if kin_direct[row] or strict_ok[row]:
                found.append(_Found(item[0], item[1], item[2], bool(rank_m[row] == n_q), item[3]))
            else:
                deferred.append(item)
    any_kinematic = bool(face_masks)
    if deferred and any_kinematic:
        masks = np.concatenate(face_masks)
        points = np.concatenate(face_points)
        for m_mask, q0_row, c, independent_cols in deferred:
            m_bits = np.int64(m_mask @ bits)
            containing = (masks & m_bits) == m_bits
            if not np.any(containing):
                continue  # no minimal face inside: the kinematic set is empty
            q: FloatArray | None = None
            if np.bitwise_and.reduce(masks[containing]) == m_bits:
                q = points[containing].mean(axis=0)
                sl = a[~m_mask] @ q - b[~m_mask]
                if not np.all(sl > _slack_tol(a[~m_mask], q, b[~m_mask], tol.feasibility)):
                    q = None
            if q is None:
                q = _strict_lp(a[m_mask], a[~m_mask], b[~m_mask], q0_row, tol)
            else:
                q = _towards(a[~m_mask], b[~m_mask], q, q0_row, tol)
            if q is not None:
                found.append(_Found(m_mask, q, c, False, independent_cols))
    found.sort(key=lambda f: (int(f.maintained.sum()), tuple(np.flatnonzero(f.maintained))))
    return found, any_kinematic


def _enumerate_square(
    w: FloatArray, g: FloatArray, b: FloatArray, tol: Tolerances
) -> tuple[list[_Found], bool]:
    """The C(n_c, n_q) square systems: keep exactly n_q contacts, check the rest with >=."""
    n_q, n_c = w.shape
    a = w.T
    idx = _combos(n_c, n_q)
    n = idx.shape[0]
    if n == 0:
        return [], False
    am = a[idx]  # (N, n_q, n_q)
    u, _, vt, s_inv = _batched_svd(am, tol.rank)
    regular = np.count_nonzero(s_inv, axis=1) == n_q
    q = np.einsum("nji,nj->ni", vt, np.einsum("nkj,nk->nj", u, b[idx]) * s_inv)
    slack = q @ a.T - b[None, :]
    kin = regular & np.all(slack >= -_slack_tol(a, q, b, tol.feasibility), axis=1)
    cm = np.einsum("nkj,nj->nk", u, s_inv * (vt @ -g))
    eq = np.all(cm >= -tol.positive, axis=1)
    found: list[_Found] = []
    for row in np.flatnonzero(kin & eq):
        m_mask = np.zeros(n_c, dtype=bool)
        m_mask[idx[row]] = True
        c = np.zeros(n_c)
        c[idx[row]] = np.maximum(cm[row], 0.0)
        found.append(_Found(m_mask, q[row].copy(), c, True, True))
    return found, bool(np.any(kin))


def _same_twist(q: FloatArray, r: FloatArray, tol: Tolerances) -> bool:
    """Whether two (normalised) velocities are one (``Tolerances.same_twist``)."""
    return bool(np.max(np.abs(q - r)) <= tol.same_twist * (1.0 + np.max(np.abs(r))))


def _distinct_velocities(found: list[_Found], tol: Tolerances) -> int:
    reps: list[FloatArray] = []
    for f in found:
        if not any(_same_twist(f.q, r, tol) for r in reps):
            reps.append(f.q)
    return len(reps)


def _status(found: list[_Found], any_kinematic: bool, variant: str, tol: Tolerances) -> MotionStatus:
    if not found:
        return MotionStatus.UNSTABLE if any_kinematic else MotionStatus.INFEASIBLE
    if variant == "square":
        count = _distinct_velocities(found, tol)
        return MotionStatus.FIRST_ORDER_STABLE if count == 1 else MotionStatus.INDETERMINATE
    if len(found) == 1 and found[0].velocity_unique:
        return MotionStatus.FIRST_ORDER_STABLE
    return MotionStatus.INDETERMINATE


def _check_args(n_q: int, n_c: int, rank_w: int, variant: str, max_contacts: int, force: bool) -> None:
    if not isinstance(variant, str) or variant not in _VARIANTS:
        raise GraspInputError("variant", f"expected 'all' or 'square', got {variant!r}")
    if type(max_contacts) is not int or max_contacts < 1:
        raise GraspInputError("max_contacts", f"expected an integer >= 1, got {max_contacts!r}")
    if n_c > max_contacts and not force:
        raise GraspInputError(
            "max_contacts",
            f"n_c = {n_c} contacts exceeds max_contacts = {max_contacts}: the classical approach "
            f"enumerates 2^n_c = {2**n_c} combinations; pass force=True or raise max_contacts",
        )
    if variant == "square" and rank_w < n_q:
        raise GraspInputError(
            "variant",
            f"'square' needs rank(W_n) = n_q = {n_q}, got rank {rank_w} (n_c = {n_c}): "
            "no square system is regular; use variant='all'",
        )


def _run(
    w: FloatArray, g: FloatArray, b: FloatArray, variant: str, tol: Tolerances
) -> tuple[list[_Found], bool, int]:
    n_q, n_c = w.shape
    if variant == "all":
        found, any_kin = _enumerate_all(w, g, b, tol)
        return found, any_kin, 2**n_c
    found, any_kin = _enumerate_square(w, g, b, tol)
    return found, any_kin, math.comb(n_c, n_q)


def classical_motion(
    grasp: Grasp, variant: str = "all", max_contacts: int = 16, force: bool = False
) -> ClassicalResult:
    """Object velocity, contact forces and stability by the classical approach (Section II).

    ``variant="all"`` tests every one of the 2^n_c combinations of maintained and breaking
    contacts (see the module docstring); ``variant="square"`` only the C(n_c, n_q) ways of
    maintaining exactly n_q contacts (regular square W_M; the other contacts are checked
    against (3) with ``>=``), the cheaper variant the paper mentions at the end of Section II.
    The square variant "forgoes the possibility of degenerate solutions": it cannot see a
    nonunique q_dot, so it reports ``first_order_stable`` whenever it finds one velocity, and
    it needs rank W_n = n_q (else ValueError). Results are in physical units.

    More than ``max_contacts`` contacts raise ValueError unless ``force=True``.

    A box in the corner of a floor tilted down to the left (gravity tilted here) rests on the
    floor and the wall, with forces (4, 4, 6) from (5):

    >>> from quasigrasp import Grasp, Gravity
    >>> corner = Grasp.planar([[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]],
    ...                       gravity=Gravity(1.0, [0, 1], [-6.0, -8.0]))
    >>> r = classical_motion(corner)
    >>> r.status.value, len(r.solutions), r.solutions[0].contact_forces.round(9).tolist()
    ('first_order_stable', 1, [4.0, 4.0, 6.0])
    >>> classical_motion(corner, variant="square").solutions[0].contact_modes
    ('maintained', 'maintained', 'maintained')
    """
    grasp = as_grasp(grasp)
    tol = grasp.tolerances
    ng = grasp.normalized()
    w, g, b = ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity
    n_q, n_c = w.shape
    rank_w = numerical_rank(w, tol.rank)
    _check_args(n_q, n_c, rank_w, variant, max_contacts, force)
    found, any_kin, checked = _run(w, g, b, variant, tol)
    status = _status(found, any_kin, variant, tol)
    if variant == "square":
        found = _dedupe_square(found, tol)
    solutions = tuple(
        ClassicalSolution(
            tuple("maintained" if m else "breaking" for m in f.maintained),
            ng.twist_to_physical(f.q) + 0.0,
            ng.intensity_to_physical(f.c) + 0.0,
            f.velocity_unique,
            f.forces_unique,
        )
        for f in found
    )
    messages = {
        MotionStatus.INFEASIBLE: "no combination is kinematically consistent: "
        "the hand's motion would crush the object",
        MotionStatus.UNSTABLE: "kinematically consistent combinations exist but none satisfies "
        "equilibrium (5), (6): unstable",
        MotionStatus.FIRST_ORDER_STABLE: "exactly one consistent combination, unique q_dot",
        MotionStatus.INDETERMINATE: f"{len(solutions)} consistent combination(s)"
        + ("" if all(s.velocity_unique for s in solutions) else ", q_dot not unique")
        + ": velocity indeterminate to first order",
    }
    message = messages[status]
    if variant == "square":
        message = ("square variant (exactly n_q maintained contacts; cannot see degenerate or "
                   "indeterminate solutions): " + message)
    return ClassicalResult(status, solutions, checked, variant, message, variant == "all")


def _dedupe_square(found: list[_Found], tol: Tolerances) -> list[_Found]:
    """One solution per distinct velocity (a degenerate vertex appears in several bases)."""
    out: list[_Found] = []
    for f in found:
        if not any(_same_twist(f.q, o.q, tol) for o in out):
            out.append(f)
    return out


def classical_status(
    w: FloatArray,
    g: FloatArray,
    b: FloatArray,
    variant: str = "all",
    tolerances: Tolerances = DEFAULT_TOLERANCES,
    max_contacts: int = 16,
    force: bool = False,
) -> tuple[int, FloatArray]:
    """The classical status of a normalised problem ``(W_n, g_ext, J_n theta_dot)``.

    For benchmarks: no Grasp object, no result objects. Returns
    ``(STATUS_CODES.index(status), q_dot)`` with q_dot (normalised) the velocity of the
    unique solution, the first solution's (representative) velocity when indeterminate, and
    nan when unstable or infeasible. Same enumeration as :func:`classical_motion`.

    >>> w = np.array([[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [-1.0, 1.0, -1.0]])
    >>> code, q = classical_status(w, np.array([-0.75, -1.0, 0.75]), np.zeros(3))
    >>> STATUS_CODES[code].value, q.tolist()
    ('first_order_stable', [0.0, 0.0, 0.0])
    """
    w = np.asarray(w, dtype=np.float64)
    g = np.asarray(g, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    n_q, n_c = w.shape
    rank_w = numerical_rank(w, tolerances.rank)
    _check_args(n_q, n_c, rank_w, variant, max_contacts, force)
    found, any_kin, _ = _run(w, g, b, variant, tolerances)
    status = _status(found, any_kin, variant, tolerances)
    q = found[0].q + 0.0 if found else np.full(n_q, np.nan)
    return STATUS_CODES.index(status), q
