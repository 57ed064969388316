"""Quasi-static frictionless motion on arrays: the force formulation (15) and the exact status.

For one *normalised* grasp ``(W, g, b)`` (``b = J_n theta_dot``):

    velocity formulation (13), (3')   min  -g^T q_dot         s.t.  W^T q_dot >= b
    force formulation    (15), (5), (6)  max  b^T c  (min -b^T c)  s.t.  W c = -g,  c >= 0

The core solves the force formulation (n_q rows, the paper's own choice) and takes
``q_dot = -y`` from its row duals ``y``. Then (:func:`motion_one`):

* force formulation **unbounded** - (3') is infeasible: status ``INFEASIBLE_MOTION``;
* **infeasible** - no equilibrium; the Farkas LP :func:`crushing_lp` decides whether (3') itself
  is infeasible (``INFEASIBLE_MOTION``) or the velocity formulation unbounded (``UNSTABLE``,
  Theorem 4);
* **optimal** - the tight contacts T (:func:`classify_contacts`, slack at most
  ``feasibility * (1 + |W_i|^T |q_dot| + |b_i|)``) and the positive ones P (``c_i > positive``);
  q_dot is unique (``FIRST_ORDER_STABLE``, Theorem 2) iff ``rank W_T = n_q`` and the cone
  ``{d : W_P^T d = 0, W_Z^T d >= 0}`` (Z = T \\ P) is {0} (:func:`uniqueness_cone_is_trivial`,
  not solved when Z is empty or ``rank W_P = n_q``), else ``INDETERMINATE`` (Theorem 5). The
  answer is the problem's, not the basis's: it does not depend on the order of the contacts.

For an indeterminate grasp the representative q_dot is the point of least ``||R q_dot||`` on
the optimal face ``{W_P^T q = b_P, W^T q >= b}`` (:func:`quasigrasp.core.linalg.least_norm_on_face`;
``R^T R`` is the kinetic-energy metric or the Euclidean one), the active contacts are the largest
optimal dual support (:func:`largest_dual_support`) and the free directions the null space of
``W_ac^T`` (eq 43).

Status codes, shared by every layer (:data:`STATUS_NAMES`): ``0`` first_order_stable,
``1`` indeterminate, ``2`` unstable, ``3`` infeasible, ``9`` numerical trouble; and ``8``
(:data:`ILL_CONDITIONED`), not an answer but a request to the layers above to decide the grasp in
exact arithmetic: a singular value of W_n between ``rank`` and ``conditioning`` times the largest
(normals through nearly one point) makes every floating-point decision depend on the engine's own
tolerances. Singular values between ``roundoff`` and ``rank`` times the largest are dropped from
W_n before anything is solved (:func:`quasigrasp.core.linalg.conditioning_class`): the rank rule
counts them as zero, and so do the LPs, on every engine.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import (
    CONDITIONING,
    DEFAULT_TOLERANCES,
    EQUILIBRIUM,
    FEASIBILITY,
    NO_LENGTH,
    OPTIMALITY,
    POSITIVE,
    RANK,
    ROUNDOFF,
    TWIST_ROUNDOFF,
)
from .jit import borrowed, interpreted, jit, prange
from .linalg import (
    conditioning_class,
    least_norm_on_face,
    null_space_basis,
    numerical_rank,
    rows_full_rank_proved,
    rows_into,
)
from .lp import (
    INFEASIBLE,
    OPTIMAL,
    UNBOUNDED,
    WS_C,
    WS_CL,
    WS_CU,
    WS_RL,
    WS_RU,
    WS_X,
    WS_Y,
    WS_Z,
    lp_solve,
    spare,
    warm_start_same_matrix,
    workspace,
)
from .scaling import normalize_contacts, scale_problem, twist_to_physical

__all__ = [
    "FIRST_ORDER_STABLE",
    "ILL_CONDITIONED",
    "INDETERMINATE",
    "INFEASIBLE_MOTION",
    "NUMERICAL_TROUBLE",
    "STATUS_NAMES",
    "UNSTABLE",
    "cannot_crush",
    "classify_contacts",
    "crushes",
    "crushing_lp",
    "crushing_lp_into",
    "descent_lp",
    "force_formulation",
    "force_formulation_into",
    "force_ranges",
    "in_equilibrium",
    "interpreted",
    "largest_dual_support",
    "motion_batch",
    "motion_chunk",
    "motion_one",
    "motion_physical",
    "motion_record",
    "motion_single",
    "packed_size",
    "record_scratch",
    "residual_of",
    "uniqueness_cone_is_trivial",
    "velocity_formulation",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

FIRST_ORDER_STABLE = 0
INDETERMINATE = 1
UNSTABLE = 2
INFEASIBLE_MOTION = 3
#: not an answer: the grasp is ill-conditioned (``tolerances.conditioning``), and the layers above
#: decide its motion in exact arithmetic (:mod:`quasigrasp.exact`); never reported
ILL_CONDITIONED = 8
NUMERICAL_TROUBLE = 9
STATUS_NAMES: dict[int, str] = {
    FIRST_ORDER_STABLE: "first_order_stable",
    INDETERMINATE: "indeterminate",
    UNSTABLE: "unstable",
    INFEASIBLE_MOTION: "infeasible",
    NUMERICAL_TROUBLE: "numerical_trouble",
}

# entries of motion_one's ``info`` output
INFO_FACE_FOUND, INFO_FREE_DIMENSION, INFO_COROLLARY_5_2, INFO_INDEPENDENT, INFO_CERTIFICATE = range(5)
INFO_SIZE = 5


@jit
def velocity_formulation(w: FloatArray, g: FloatArray, b: FloatArray) -> tuple[FloatArray, ...]:
    """(13), (3'): ``min -g^T x  s.t.  W^T x >= b``, x free, as ``(c, A, rl, ru, cl, cu)``."""
    n_q, n_c = w.shape
    return (-g, np.ascontiguousarray(w.T), b.copy(), np.full(n_c, np.inf), np.full(n_q, -np.inf),
            np.full(n_q, np.inf))


@jit(inline=True)
def force_formulation_into(w: FloatArray, g: FloatArray, b: FloatArray, c: FloatArray, rl: FloatArray,
                           ru: FloatArray, cl: FloatArray, cu: FloatArray) -> None:
    """(15), (5), (6): ``min -b^T c  s.t.  W c = -g,  c >= 0`` (matrix ``W``), its vectors into
    ``c, rl, ru, cl, cu`` (at least n_c, n_q, n_q, n_c, n_c long)."""
    n_q, n_c = w.shape
    for i in range(n_c):
        c[i] = -b[i]
        cl[i] = 0.0
        cu[i] = np.inf
    for k in range(n_q):
        rl[k] = -g[k]
        ru[k] = -g[k]


@jit
def force_formulation(w: FloatArray, g: FloatArray, b: FloatArray) -> tuple[FloatArray, ...]:
    """:func:`force_formulation_into` as new arrays ``(c, A, rl, ru, cl, cu)``."""
    n_q, n_c = w.shape
    c, rl, ru, cl, cu = np.empty(n_c), np.empty(n_q), np.empty(n_q), np.empty(n_c), np.empty(n_c)
    force_formulation_into(w, g, b, c, rl, ru, cl, cu)
    return c, np.ascontiguousarray(w), rl, ru, cl, cu


@jit(inline=True)
def crushing_lp_into(w: FloatArray, b: FloatArray, c: FloatArray, rl: FloatArray, ru: FloatArray, cl: FloatArray,
                     cu: FloatArray) -> None:
    """Farkas LP of (3'): ``min -b^T c  s.t.  W c = 0,  0 <= c <= 1`` (matrix ``W``), its vectors
    into ``c, rl, ru, cl, cu``; (3') is infeasible iff its optimum is negative (``c`` then
    crushes the object: ``W c = 0``, ``b^T c > 0``)."""
    n_q, n_c = w.shape
    for i in range(n_c):
        c[i] = -b[i]
        cl[i] = 0.0
        cu[i] = 1.0
    for k in range(n_q):
        rl[k] = 0.0
        ru[k] = 0.0


@jit
def crushing_lp(w: FloatArray, b: FloatArray) -> tuple[FloatArray, ...]:
    """:func:`crushing_lp_into` as new arrays ``(c, A, rl, ru, cl, cu)``."""
    n_q, n_c = w.shape
    c, rl, ru, cl, cu = np.empty(n_c), np.empty(n_q), np.empty(n_q), np.empty(n_c), np.empty(n_c)
    crushing_lp_into(w, b, c, rl, ru, cl, cu)
    return c, np.ascontiguousarray(w), rl, ru, cl, cu


@jit
def descent_lp(w: FloatArray, g: FloatArray) -> tuple[FloatArray, ...]:
    """A ray of the unbounded velocity formulation: ``min -g^T d  s.t.  W^T d >= 0,  -1 <= d <= 1``
    (a twist the contacts allow that lowers the potential energy, Theorem 4)."""
    n_q, n_c = w.shape
    return (-g, np.ascontiguousarray(w.T), np.zeros(n_c), np.full(n_c, np.inf), -np.ones(n_q), np.ones(n_q))


@jit(inline=True)
def in_equilibrium(w: FloatArray, g: FloatArray, c: FloatArray, tol_feas: float) -> bool:
    """Does ``c`` (clipped at 0) balance g, ``|(W c + g)_k| <= tol_feas`` on every row (the rule
    the dense simplex applies to its rows, applied to any engine's answer)?"""
    n_q, n_c = w.shape
    for k in range(n_q):
        r = g[k]
        for i in range(n_c):
            r += w[k, i] * max(c[i], 0.0)
        if abs(r) > tol_feas:
            return False
    return True


@jit(inline=True)
def slack_tolerance(w: FloatArray, i: int, x: FloatArray, b_i: float, tol: float) -> float:
    """The slack at which contact i (column i of ``w``) counts as tight at x:
    ``tol * (1 + |W_i|^T |x| + |b_i|)``. (The column by index, not as a view: a view costs an
    atomic reference count per contact.)"""
    s = 0.0
    for k in range(x.size):
        s += abs(w[k, i]) * abs(x[k])
    return tol * (1.0 + s + abs(b_i))


@jit(inline=True)
def tight_contacts(w: FloatArray, x: FloatArray, b: FloatArray, tol_feas: float, tight: BoolArray) -> int:
    """Into ``tight``: contacts whose constraint (3') ``W_i^T x >= b_i`` is tight at x; their count."""
    n_q, n_c = w.shape
    n_t = 0
    for i in range(n_c):
        s = 0.0
        for k in range(n_q):
            s += w[k, i] * x[k]
        tight[i] = s - b[i] <= slack_tolerance(w, i, x, b[i], tol_feas)
        if tight[i]:
            n_t += 1
    return n_t


@jit(inline=True)
def classify_contacts(w: FloatArray, x: FloatArray, c: FloatArray, b: FloatArray, tol_feas: float,
                      tol_pos: float, tight: BoolArray, positive: BoolArray, kept: BoolArray) -> int:
    """Tight (slack within :func:`slack_tolerance` at x) and positive (``c_i > tol_pos``) contacts;
    a positive contact counts as tight (complementary slackness). ``kept``: the contacts tight
    at x by their slack alone (:func:`tight_contacts`). Returns the number of positive ones."""
    tight_contacts(w, x, b, tol_feas, kept)
    n_p = 0
    for i in range(w.shape[1]):
        positive[i] = c[i] > tol_pos
        tight[i] = kept[i] or positive[i]
        if positive[i]:
            n_p += 1
    return n_p


@jit(inline=True)
def cannot_crush(b: FloatArray, tol_pos: float) -> bool:
    """Is the crushing LP's answer known without solving it? Over ``0 <= c <= 1``,
    ``b^T c <= sum_i max(b_i, 0)``: when that is at most ``tol_pos`` no c crushes (a hand at
    rest, ``b = 0``, never does)."""
    s = 0.0
    for i in range(b.size):
        s += max(b[i], 0.0)
    return s <= tol_pos


@jit
def rows_of(w: FloatArray, mask: BoolArray) -> FloatArray:
    """``W[:, mask]^T``: the contacts' wrenches in ``mask`` as rows."""
    n_q, n_c = w.shape
    k = 0
    for i in range(n_c):
        if mask[i]:
            k += 1
    out = np.empty((k, n_q))
    rows_into(w, mask, out)
    return out


@jit
def entries_of(v: FloatArray, mask: BoolArray) -> FloatArray:
    """``v[mask]``."""
    k = 0
    for i in range(v.size):
        if mask[i]:
            k += 1
    out = np.empty(k)
    k = 0
    for i in range(v.size):
        if mask[i]:
            out[k] = v[i]
            k += 1
    return out


#: above this many rows (contacts) the uniqueness LP is solved in its n-row dual form
LARGE_ROWS = 256


@jit
def uniqueness_cone_dual(a_p: FloatArray, a_z: FloatArray, tol_opt: float, ws: tuple[Any, ...]
                         ) -> tuple[int, bool]:
    """:func:`uniqueness_cone_is_trivial` for many contacts, by the dual of its LP (n rows, not
    n_p + n_z): ``max (a_z^T 1)^T d  s.t.  a_p d = 0,  0 <= a_z d <= 1`` has the dual
    ``min 1^T l+  s.t.  a_p^T m + a_z^T (l+ - l-) = a_z^T 1,  l+, l- >= 0`` (m free; feasible at
    ``l+ = 1``), with the same optimum 1^T s."""
    n_p, n = a_p.shape
    n_z = a_z.shape[0]
    nv = n_p + 2 * n_z
    a = np.zeros((n, nv))
    rhs = np.zeros(n)
    for k in range(n):
        for i in range(n_p):
            a[k, i] = a_p[i, k]
        s = 0.0
        for i in range(n_z):
            a[k, n_p + i] = a_z[i, k]
            a[k, n_p + n_z + i] = -a_z[i, k]
            s += a_z[i, k]
        rhs[k] = s
    cost = np.zeros(nv)
    cl = np.zeros(nv)
    cu = np.full(nv, np.inf)
    for i in range(n_p):
        cl[i] = -np.inf
    for i in range(n_z):
        cost[n_p + i] = 1.0
    x = np.empty(nv)
    st = lp_solve(cost, a, rhs, rhs.copy(), cl, cu, x, np.empty(n), np.empty(nv), ws)
    if st != OPTIMAL:
        return st, False
    value = 0.0
    for i in range(n_z):
        value += x[n_p + i]
    return OPTIMAL, not value > tol_opt


@jit
def uniqueness_cone_is_trivial(a_p: FloatArray, a_z: FloatArray, tol_opt: float, ws: tuple[Any, ...]
                               ) -> tuple[int, bool]:
    """Is ``{d : a_p d = 0, a_z d >= 0}`` only {0}, given ``rank [a_p; a_z] = n``? ``(status, trivial)``.

    ``max 1^T s  s.t.  a_p d = 0,  a_z d - s = 0,  0 <= s <= 1`` (variables (d, s)) has optimum 0
    exactly when the cone is {0}.
    """
    n_p, n = a_p.shape
    n_z = a_z.shape[0]
    if n_z == 0:
        return OPTIMAL, True
    if n_p + n_z > LARGE_ROWS:
        return uniqueness_cone_dual(a_p, a_z, tol_opt, ws)
    rows = n_p + n_z
    nv = n + n_z
    ac = np.zeros((rows, nv))
    for i in range(n_p):
        for k in range(n):
            ac[i, k] = a_p[i, k]
    for i in range(n_z):
        for k in range(n):
            ac[n_p + i, k] = a_z[i, k]
        ac[n_p + i, n + i] = -1.0
    cc = np.zeros(nv)
    lo = np.full(nv, -np.inf)
    hi = np.full(nv, np.inf)
    for i in range(n_z):
        cc[n + i] = -1.0
        lo[n + i] = 0.0
        hi[n + i] = 1.0
    zr = np.zeros(rows)
    st, nontrivial = certificate_lp(cc, ac, zr, zr.copy(), lo, hi, tol_opt, ws, np.empty(nv))  # -objective = 1^T s
    return st, st == OPTIMAL and not nontrivial


@jit
def largest_dual_support(w: FloatArray, g: FloatArray, b: FloatArray, value: float, tol_feas: float,
                         ws: tuple[Any, ...], support: BoolArray) -> int:
    """Into ``support``: the contacts positive in *some* optimal c of the force formulation.

    Homogenised so that the optimal set becomes a cone: ``max 1^T t  s.t.  W c = -g lam,
    b^T c = value lam, c - t >= 0, 0 <= t <= 1, lam >= 1`` (``value`` the optimum ``b^T c*``);
    at the optimum t is the indicator of the largest support; the row ``b^T c = value lam`` holds
    to ``tol_feas * (1 + |value|)``. Posed with ``c = t + u``, ``u >= 0`` (variables ``(t, u, lam)``)
    so that it has the n_q + 1 rows of W and b only, not a row ``c_i - t_i >= 0`` per contact.
    Returns the LP's status.
    """
    n_q, n_c = w.shape
    nv = 2 * n_c + 1
    rows = n_q + 1
    a = np.zeros((rows, nv))
    for k in range(n_q):
        for i in range(n_c):
            a[k, i] = w[k, i]
            a[k, n_c + i] = w[k, i]
        a[k, nv - 1] = g[k]
    for i in range(n_c):
        a[n_q, i] = b[i]
        a[n_q, n_c + i] = b[i]
    a[n_q, nv - 1] = -value
    rl = np.zeros(rows)
    ru = np.zeros(rows)
    slack = tol_feas * (1.0 + abs(value))
    rl[n_q] = -slack
    ru[n_q] = slack
    cost = np.zeros(nv)
    cl = np.zeros(nv)
    cu = np.full(nv, np.inf)
    for i in range(n_c):
        cost[i] = -1.0
        cu[i] = 1.0
    cl[nv - 1] = 1.0
    x = np.empty(nv)
    y = np.empty(rows)
    z = np.empty(nv)
    st = lp_solve(cost, a, rl, ru, cl, cu, x, y, z, ws)
    for i in range(n_c):
        support[i] = st == OPTIMAL and x[i] > 0.5
    return st


@jit
def certificate_lp(c: FloatArray, a: FloatArray, rl: FloatArray, ru: FloatArray, cl: FloatArray, cu: FloatArray,
                   tiny: float, ws: tuple[Any, ...], out: FloatArray) -> tuple[int, bool]:
    """Solve a certificate LP into ``out``; ``(status, found)``, found when it is optimal with
    ``-objective > tiny``. Its duals go to the workspace's spare ``WS_Y`` and ``WS_Z`` (the LP's
    own vectors must not be there)."""
    n = a.shape[1]
    st = lp_solve(c, a, rl, ru, cl, cu, out, spare(ws, WS_Y), spare(ws, WS_Z), ws)
    if st != OPTIMAL:
        return st, False
    obj = 0.0
    for j in range(n):
        obj += c[j] * out[j]
    return OPTIMAL, -obj > tiny


@jit(inline=True)
def crushes(w: FloatArray, b: FloatArray, tiny: float, tol_feas: float, ws: tuple[Any, ...], out: FloatArray
            ) -> tuple[int, bool]:
    """:func:`certificate_lp` of the crushing LP (:func:`crushing_lp_into`, in the workspace's
    spare buffers): ``(status, some c crushes the object by more than tiny)``, that c into ``out``.
    The c must balance, ``|W c| <= tol_feas`` row by row: the rule of :func:`in_equilibrium`,
    whatever the engine's own tolerance (HiGHS accepts rows to 1e-7)."""
    cc, crl, cru, ccl, ccu = spare(ws, WS_C), spare(ws, WS_RL), spare(ws, WS_RU), spare(ws, WS_CL), spare(ws, WS_CU)
    crushing_lp_into(w, b, cc, crl, cru, ccl, ccu)
    st, found = certificate_lp(cc, w, crl, cru, ccl, ccu, tiny, ws, out)
    return st, found and in_equilibrium(w, crl, out, tol_feas)  # crl: the zero right-hand side


@jit
def motion_one(w: FloatArray, g: FloatArray, b: FloatArray, r_factor: FloatArray, tols: FloatArray,
               extras: bool, tie_break_lp: bool, ws: tuple[Any, ...], x_out: FloatArray, x_lp: FloatArray,
               c_out: FloatArray, maint: BoolArray, active: BoolArray, free: FloatArray,
               info: NDArray[np.int64], cert: FloatArray, marks: BoolArray) -> int:
    """The motion of one normalised grasp (see the module docstring); its status code.

    Outputs: ``x_out`` the representative q_dot (the unique one, or the least ``||R q||``
    optimal one; the LP's vertex with ``tie_break_lp`` or when that fails), ``x_lp`` the
    vertex, ``c_out`` an optimal c, ``maint`` the contacts tight at ``x_out``. With
    ``extras``: ``active`` (largest dual support when indeterminate, else ``c > positive``),
    ``free[:, :k]`` the free directions (eq 43) with ``k = info[INFO_FREE_DIMENSION]``,
    Corollaries 5.2 / 5.3 in ``info``, and the certificate (``cert[:n_q]`` the falling
    twist of an unstable grasp, ``cert[n_q:]`` the crushing intensities of an infeasible one).
    ``marks`` (2 n_c booleans) is scratch: the tight and the positive contacts.
    """
    n_q, n_c = w.shape
    tol_rank = tols[RANK]
    tol_feas = tols[FEASIBILITY]
    tol_pos = tols[POSITIVE]
    for k in range(info.size):
        info[k] = 0
    for i in range(n_c):
        maint[i] = False
        active[i] = False
    # the force formulation in the workspace's spare buffers (no allocation per grasp)
    fc, frl, fru, fcl, fcu = spare(ws, WS_C), spare(ws, WS_RL), spare(ws, WS_RU), spare(ws, WS_CL), spare(ws, WS_CU)
    c_lp, y_rows, z_cols = spare(ws, WS_X), spare(ws, WS_Y), spare(ws, WS_Z)
    if tols[CONDITIONING] > 0.0:
        kind, w = conditioning_class(w, tols[ROUNDOFF], tol_rank, tols[CONDITIONING])
        if kind == 1:
            return ILL_CONDITIONED  # the layers above decide it in exact arithmetic, whatever the engine
        # kind 2: singular values below the rank tolerance dropped: every engine solves the W the rank rule sees
    force_formulation_into(w, g, b, fc, frl, fru, fcl, fcu)
    st = lp_solve(fc, w, frl, fru, fcl, fcu, c_lp, y_rows, z_cols, ws)
    if st == OPTIMAL and not in_equilibrium(w, g, c_lp, tol_feas):
        st = INFEASIBLE  # one rule for every engine: HiGHS accepts rows to its own 1e-7
    if st == UNBOUNDED:
        if extras:
            info[INFO_CERTIFICATE] = crushes(w, b, tols[ROUNDOFF], tol_feas, ws, cert[n_q:])[1]
        return INFEASIBLE_MOTION
    if st == INFEASIBLE:
        crushing = False
        if not cannot_crush(b, tol_pos):
            st2, crushing = crushes(w, b, tol_pos, tol_feas, ws, cert[n_q:])
            if st2 != OPTIMAL:
                return NUMERICAL_TROUBLE
        if crushing:
            info[INFO_CERTIFICATE] = True
            return INFEASIBLE_MOTION
        if extras:
            dc, da, drl, dru, dcl, dcu = descent_lp(w, g)
            info[INFO_CERTIFICATE] = certificate_lp(dc, da, drl, dru, dcl, dcu, tols[ROUNDOFF], ws, cert[:n_q])[1]
        return UNSTABLE
    if st != OPTIMAL:
        return NUMERICAL_TROUBLE
    x = x_out  # the LP's q_dot, in place (the representative replaces it below when it differs)
    for k in range(n_q):
        x[k] = -y_rows[k]
        x_lp[k] = x[k]
    for i in range(n_c):
        c_out[i] = max(c_lp[i], 0.0)
    tight = marks[:n_c]  # the scratch of the classification (2 n_c), the caller's
    positive = marks[n_c: 2 * n_c]
    n_p = classify_contacts(w, x, c_out, b, tol_feas, tol_pos, tight, positive, maint)  # maint: kept at x
    unique = False
    if n_p == n_q and rows_full_rank_proved(w, positive, n_q, tol_rank):
        unique = True  # W_P square and proved nonsingular (the common vertex): W_P^T d = 0 forces d = 0
    elif n_p >= n_q and numerical_rank(rows_of(w, positive), tol_rank) == n_q:
        unique = True
    elif numerical_rank(rows_of(w, tight), tol_rank) == n_q:
        zmask = np.empty(n_c, dtype=np.bool_)
        for i in range(n_c):
            zmask[i] = tight[i] and not positive[i]
        stc, unique = uniqueness_cone_is_trivial(rows_of(w, positive), rows_of(w, zmask), tols[OPTIMALITY], ws)
        if stc != OPTIMAL:
            return NUMERICAL_TROUBLE
    status = FIRST_ORDER_STABLE if unique else INDETERMINATE  # x_out holds x: the LP's q_dot
    if not unique:
        found = False
        if not tie_break_lp:
            rest = np.empty(n_c, dtype=np.bool_)
            for i in range(n_c):
                rest[i] = not positive[i]
            xr, found = least_norm_on_face(rows_of(w, positive), entries_of(b, positive), rows_of(w, rest),
                                           entries_of(b, rest),
                                           r_factor, tol_rank, tols[EQUILIBRIUM], tols[ROUNDOFF])
            if found:
                for k in range(n_q):
                    x_out[k] = xr[k]
                tight_contacts(w, x_out, b, tol_feas, maint)  # the contacts kept at the representative
        info[INFO_FACE_FOUND] = found
    if extras:
        for i in range(n_c):
            active[i] = positive[i]
        if not unique:
            value = 0.0
            for i in range(n_c):
                value += b[i] * c_out[i]
            support = np.empty(n_c, dtype=np.bool_)
            largest_dual_support(w, g, b, value, tol_feas, ws, support)
            for i in range(n_c):
                active[i] = active[i] or support[i]
        a_ac = rows_of(w, active)
        basis = null_space_basis(a_ac, tol_rank)
        k_free = basis.shape[1]
        for j in range(k_free):
            for k in range(n_q):
                free[k, j] = basis[k, j]
        info[INFO_FREE_DIMENSION] = 0 if unique else k_free  # free directions of an indeterminate q_dot only
        info[INFO_INDEPENDENT] = numerical_rank(a_ac, tol_rank) == a_ac.shape[0]
        worst = 0.0
        for j in range(k_free):
            s = 0.0
            for k in range(n_q):
                s += basis[k, j] * g[k]
            worst = max(worst, abs(s))
        info[INFO_COROLLARY_5_2] = worst <= tols[EQUILIBRIUM]
    return status


@jit
def force_ranges(w: FloatArray, g: FloatArray, b: FloatArray, value: float, tol_feas: float, lower: FloatArray,
                 upper: FloatArray) -> int:
    """Section IV-A: the range of each c_i over the optimal intensities
    ``C* = {c >= 0 : W c = -g,  b^T c = value}`` (the row ``b^T c = value`` to
    ``tol_feas * (1 + |value|)``), into ``lower`` and ``upper`` (inf when unbounded): 2 n_c LPs
    that differ only in their costs, in one workspace. Returns 0, or the first bad status."""
    n_q, n_c = w.shape
    a = np.zeros((n_q + 1, n_c))
    rl = np.empty(n_q + 1)
    for k in range(n_q):
        for j in range(n_c):
            a[k, j] = w[k, j]
        rl[k] = -g[k]
    for j in range(n_c):
        a[n_q, j] = b[j]
    ru = rl.copy()
    slack = tol_feas * (1.0 + abs(value))
    rl[n_q] = value - slack
    ru[n_q] = value + slack
    ws = workspace(n_q + 1, n_c)
    cost = np.zeros(n_c)
    cl = np.zeros(n_c)
    cu = np.full(n_c, np.inf)
    x = np.empty(n_c)
    y = np.empty(n_q + 1)
    z = np.empty(n_c)
    for i in range(n_c):
        for sign in (1.0, -1.0):
            cost[i] = sign
            if i or sign < 0:
                warm_start_same_matrix(ws)  # the last LP's basis: only the cost changed
            st = lp_solve(cost, a, rl, ru, cl, cu, x, y, z, ws)
            if st == OPTIMAL:
                if sign > 0:
                    lower[i] = max(0.0, x[i])
                else:
                    upper[i] = max(0.0, x[i])
            elif st == UNBOUNDED:
                if sign > 0:
                    lower[i] = 0.0
                else:
                    upper[i] = np.inf
            else:
                return st
        cost[i] = 0.0
    return OPTIMAL


#: the scalars at the end of :func:`motion_physical`'s ``fout``: power, hand power, residual
OUT_POWER, OUT_HAND_POWER, OUT_RESIDUAL = range(3)


@jit
def packed_size(n_q: int, n_c: int) -> int:
    """The length of :func:`motion_physical`'s ``fout``: q_dot, q_lp (n_q each), forces (n_c),
    free directions (n_q * n_q, row-major, unit columns), the unit falling twist (n_q), the
    crushing intensities (n_c), power, hand power, residual."""
    return 4 * n_q + n_q * n_q + 2 * n_c + 3


@jit(inline=True)
def residual_of(g: FloatArray, q_dot: FloatArray, b: FloatArray, c: FloatArray) -> tuple[float, float, float]:
    """``(-g^T q_dot, b^T c, residual)``: the powers of the duality theorem and
    ``|(-g^T q_dot) - b^T c| / (1 + |g|^T |q_dot| + |b|^T |c|)`` (physical units)."""
    power = 0.0
    scale = 1.0
    for k in range(g.size):
        power -= g[k] * q_dot[k]
        scale += abs(g[k]) * abs(q_dot[k])
    hand = 0.0
    for i in range(b.size):
        hand += b[i] * c[i]
        scale += abs(b[i]) * abs(c[i])
    return power, hand, abs(power - hand) / scale


@jit
def unit_twist(twist_map: FloatArray, x: FloatArray, rtol: float, out: FloatArray) -> None:
    """Into ``out``: the direction ``S^T D x`` (roundoff dropped) scaled to unit length."""
    twist_to_physical(twist_map, 1.0, x, rtol, out)
    s = 0.0
    for k in range(out.size):
        s += out[k] * out[k]
    s = np.sqrt(s)
    if s > 0.0:
        for k in range(out.size):
            out[k] /= s


@jit
def motion_physical(w: FloatArray, g: FloatArray, b: FloatArray, r_factor: FloatArray, tols: FloatArray,
                    extras: bool, tie_break_lp: bool, twist_map: FloatArray, velocity_scale: float,
                    force_scale: float, g_phys: FloatArray, b_phys: FloatArray, ws: tuple[Any, ...],
                    fout: FloatArray, bout: BoolArray, info: NDArray[np.int64]) -> int:
    """:func:`motion_one` on a normalised grasp, its answers mapped back to physical units
    (``q_dot = V S^T D x``, ``c = F c_n``; ``twist_map = S^T D``), packed into ``fout``
    (:func:`packed_size`: q_dot, q_lp, forces, unit free directions, unit falling twist,
    crushing intensities, power, hand power, residual; NaN where the status has none) and
    ``bout`` (maintained, active). The status code. Every argument is borrowed
    (:func:`quasigrasp.core.jit.borrowed`) for the calls below: no reference counts for them."""
    w, g, b, r_factor, tols, twist_map = borrowed(w), borrowed(g), borrowed(b), borrowed(r_factor), borrowed(tols), \
        borrowed(twist_map)
    g_phys, b_phys, fout, bout, info = borrowed(g_phys), borrowed(b_phys), borrowed(fout), borrowed(bout), \
        borrowed(info)
    ws = (borrowed(ws[0]), borrowed(ws[1]))
    n_q, n_c = w.shape
    rtol = tols[TWIST_ROUNDOFF]
    k = 2 * n_q + n_c
    x = np.empty(n_q)
    x_lp = np.empty(n_q)
    c = np.empty(n_c)
    free = np.empty((n_q, n_q))
    cert = np.empty(n_q + n_c)
    for j in range(fout.size):
        fout[j] = np.nan
    st = motion_one(w, g, b, r_factor, tols, extras, tie_break_lp, ws, x, x_lp, c, bout[:n_c], bout[n_c:], free,
                    info, cert, np.empty(2 * n_c, dtype=np.bool_))
    tail = k + n_q * n_q
    if st <= INDETERMINATE:  # first_order_stable or indeterminate
        q_dot = fout[:n_q]
        twist_to_physical(twist_map, velocity_scale, x, rtol, q_dot)
        twist_to_physical(twist_map, velocity_scale, x_lp, rtol, fout[n_q: 2 * n_q])
        forces = fout[2 * n_q: k]
        for i in range(n_c):
            forces[i] = force_scale * c[i] + 0.0
        for j in range(info[INFO_FREE_DIMENSION]):
            col = np.empty(n_q)
            unit_twist(twist_map, free[:, j].copy(), rtol, col)
            for i in range(n_q):
                fout[k + i * n_q + j] = col[i]
        last = fout.size - 3
        fout[last + OUT_POWER], fout[last + OUT_HAND_POWER], fout[last + OUT_RESIDUAL] = residual_of(
            g_phys, q_dot, b_phys, forces)
    elif info[INFO_CERTIFICATE]:
        if st == UNSTABLE:
            unit_twist(twist_map, cert[:n_q].copy(), rtol, fout[tail: tail + n_q])
        elif st == INFEASIBLE_MOTION:
            for i in range(n_c):
                fout[tail + n_q + i] = cert[n_q + i]
    return st


@jit
def motion_single(w: FloatArray, g: FloatArray, b: FloatArray, r_factor: FloatArray, tols: FloatArray,
                  extras: bool, tie_break_lp: bool, twist_map: FloatArray, velocity_scale: float, force_scale: float,
                  g_phys: FloatArray, b_phys: FloatArray, fout: FloatArray, bout: BoolArray,
                  info: NDArray[np.int64]) -> int:
    """:func:`motion_physical` with its own workspace (one grasp)."""
    n_q, n_c = w.shape
    return motion_physical(w, g, b, r_factor, tols, extras, tie_break_lp, twist_map, velocity_scale, force_scale,
                           g_phys, b_phys, workspace(n_q + 1, n_c + n_q + 1), fout, bout, info)


@jit
def mass_factor_into(root: float, rel: FloatArray, lower_t: FloatArray, out: FloatArray) -> None:
    """Into ``out``: the upper-triangular R with ``R^T R`` the mass matrix about a point r, for
    twists ``(v, w)`` about r, built from the velocity of the centre of mass ``v_c = v + s w``
    (``s w = w x (r - c)``, ``rel = c - r``) as ``[[sqrt(m) 1, sqrt(m) s], [0, L^T]]`` with
    ``root = sqrt(m)`` and ``lower_t = L^T`` (``L L^T`` the inertia about c): no cancellation,
    where factoring M itself fails once ``m |s|^2`` swamps the inertia
    (:meth:`quasigrasp.Gravity.mass_factor`)."""
    d = rel.size
    n = out.shape[0]
    for i in range(n):
        for k in range(n):
            out[i, k] = 0.0
    for i in range(d):
        out[i, i] = root
    if d == 2:
        out[0, 2] = root * -rel[1]
        out[1, 2] = root * rel[0]
        out[2, 2] = lower_t[0, 0]
        return
    x, y, z = rel[0], rel[1], rel[2]
    # s = -[rel]x, entry by entry (its zeros -0.0, as numpy's negation of the cross matrix)
    s = ((-0.0, z, -y), (-z, -0.0, x), (y, -x, -0.0))
    for i in range(3):
        for k in range(3):
            out[i, 3 + k] = root * s[i][k]
            out[3 + i, 3 + k] = lower_t[i, k]


@jit
def tie_break_factor_into(kinetic: bool, mass_root: float, rel: FloatArray, lower_t: FloatArray, vel: float,
                          rows: FloatArray, twist_map: FloatArray, out: FloatArray) -> None:
    """Into ``out``: R with ``||R x||`` the tie-break's norm of a twist x of the normalised problem
    whose moments are about the centre c (``twist_map = S^T D``, ``rows`` the diagonal of D, ``vel``
    the velocity scale V). ``kinetic``: the kinetic energy, ``R = R_c V D`` with R_c the mass
    factor about c (:func:`mass_factor_into`, ``rel`` the centre of mass minus c); else the
    Euclidean norm of the physical q_dot, ``R = V S^T D``."""
    n = out.shape[0]
    if kinetic:
        mass_factor_into(mass_root, rel, lower_t, out)
        for i in range(n):
            for k in range(n):
                out[i, k] = out[i, k] * (vel * rows[k])
        return
    for i in range(n):
        for k in range(n):
            out[i, k] = vel * twist_map[i, k]


@jit
def motion_of_contacts(w: FloatArray, g: FloatArray, b: FloatArray, points: FloatArray, reference: FloatArray,
                       com: FloatArray, mass_root: float, lower_t: FloatArray, kinetic: bool, tols: FloatArray,
                       extras: bool, tie_break_lp: bool, fout: FloatArray, bout: BoolArray,
                       info: NDArray[np.int64]) -> tuple[int, float]:
    """A grasp given by contact points, from its physical W, g_ext and J_n theta_dot to
    :func:`motion_single`'s packed answer in one call: the normalisation of
    :meth:`quasigrasp.grasp.Grasp.normalized` (:func:`quasigrasp.core.scaling.normalize_contacts`),
    the tie-break's R (:func:`tie_break_factor_into`: the kinetic energy when ``kinetic``, else
    the Euclidean norm of q_dot), then :func:`motion_physical`.
    ``(status, F)``, F the force scale."""
    n_q, n_c = w.shape
    dim = points.shape[1]
    wn = np.empty((n_q, n_c))
    gn = np.empty(n_q)
    bn = np.empty(n_c)
    rows = np.empty(n_q)
    twist_map = np.empty((n_q, n_q))
    center = np.empty(dim)
    _, force, vel = normalize_contacts(w, g, b, points, reference, com, tols[NO_LENGTH], wn, gn, bn, rows,
                                       twist_map, center)
    r = np.empty((n_q, n_q))
    rel = com - center if kinetic else com  # (com is empty without gravity)
    tie_break_factor_into(kinetic, mass_root, rel, lower_t, vel, rows, twist_map, r)
    st = motion_physical(wn, gn, bn, r, tols, extras, tie_break_lp, twist_map, vel, force, g, b,
                         workspace(n_q + 1, n_c + n_q + 1), fout, bout, info)
    return st, force


@jit
def record_scratch(n_q: int, n_c: int) -> tuple[Any, ...]:
    """Scratch arrays of :func:`motion_record`, allocated once per batch chunk."""
    return (np.empty((n_q, n_c)), np.empty(n_q), np.empty(n_c), np.empty(n_q), np.empty((n_q, n_q)),
            np.empty((n_q, n_q)), np.empty(n_q), np.empty(n_c, dtype=np.bool_), np.empty((n_q, n_q)),
            np.empty(INFO_SIZE, dtype=np.int64), np.empty(n_q + n_c), np.empty(2 * n_c, dtype=np.bool_))


@jit
def motion_record(w: FloatArray, g: FloatArray, b: FloatArray, length: float, chol: FloatArray, tols: FloatArray,
                  ws: tuple[Any, ...], scratch: tuple[Any, ...], q_dot: FloatArray, q_lp: FloatArray,
                  forces: FloatArray, maintained: BoolArray) -> tuple[int, float]:
    """One grasp of :func:`motion_batch` from its *physical* arrays: normalise
    (:func:`quasigrasp.core.scaling.scale_problem`; ``length <= 0``: matrix form), R for the
    tie-break (``chol`` the Cholesky factor of the mass matrix, or empty: the Euclidean norm),
    :func:`motion_one`, then the answers in physical units (as :func:`motion_physical`) into
    the output rows (NaN, and no contact maintained, unless the status is first_order_stable or
    indeterminate); ``(status, residual)``. ``scratch`` from :func:`record_scratch`."""
    n_q, n_c = w.shape
    wn, gn, bn, rows, twist_map, r_factor, x, active, free, info, cert, marks = scratch
    length, force, vel = scale_problem(w, g, b, length, tols[NO_LENGTH], wn, gn, bn, rows)
    twist_map[:, :] = 0.0
    r_factor[:, :] = 0.0
    for k in range(n_q):
        twist_map[k, k] = rows[k]
    if chol.size:  # R = L^T V D: ||R x|| is the kinetic energy of the physical twist V D x
        for i in range(n_q):
            for j in range(n_q):
                r_factor[i, j] = chol[j, i] * vel * rows[j]
    else:
        for k in range(n_q):
            r_factor[k, k] = vel * rows[k]
    st = motion_one(wn, gn, bn, r_factor, tols, False, False, ws, x, q_lp, forces, maintained, active, free, info,
                    cert, marks)
    if st > INDETERMINATE:
        for k in range(n_q):
            q_dot[k] = np.nan
            q_lp[k] = np.nan
        for i in range(n_c):
            forces[i] = np.nan
            maintained[i] = False
        return st, np.nan
    rtol = tols[TWIST_ROUNDOFF]
    twist_to_physical(twist_map, vel, x, rtol, q_dot)
    x[:] = q_lp
    twist_to_physical(twist_map, vel, x, rtol, q_lp)
    for i in range(n_c):
        forces[i] = force * forces[i] + 0.0
    return st, residual_of(g, q_dot, b, forces)[2]


@jit(parallel=True)
def motion_batch(w: FloatArray, g: FloatArray, b: FloatArray, length: FloatArray, chol: FloatArray,
                 tols: FloatArray, nchunks: int, status: NDArray[np.int8], q_dot: FloatArray, q_lp: FloatArray,
                 forces: FloatArray, maintained: BoolArray, residual: FloatArray) -> None:
    """:func:`motion_record` for a stack of physical grasps, ``prange`` over ``nchunks`` chunks
    (``chol`` (B, n_q, n_q), or (B, 0, 0) without mass matrices)."""
    _, n_q, n_c = w.shape
    for ch in prange(nchunks):
        ws = workspace(n_c + n_q + 1, 2 * n_c + n_q + 1)
        scratch = record_scratch(n_q, n_c)
        motion_chunk(w, g, b, length, chol, tols, ch, nchunks, ws, scratch, status, q_dot, q_lp, forces, maintained,
                     residual)


@jit
def motion_chunk(w: FloatArray, g: FloatArray, b: FloatArray, length: FloatArray, chol: FloatArray,
                 tols: FloatArray, first: int, step: int, ws: tuple[Any, ...], scratch: tuple[Any, ...],
                 status: NDArray[np.int8], q_dot: FloatArray, q_lp: FloatArray, forces: FloatArray,
                 maintained: BoolArray, residual: FloatArray) -> None:
    """The grasps ``first, first + step, ...`` of :func:`motion_batch` by :func:`motion_record`, in
    one workspace and scratch, every array borrowed (:func:`quasigrasp.core.jit.borrowed`: no
    reference counts per grasp; they are this call's arguments, alive until it returns)."""
    nb = w.shape[0]
    w, g, b, length, chol, tols = borrowed(w), borrowed(g), borrowed(b), borrowed(length), borrowed(chol), \
        borrowed(tols)
    status, q_dot, q_lp, forces = borrowed(status), borrowed(q_dot), borrowed(q_lp), borrowed(forces)
    maintained, residual = borrowed(maintained), borrowed(residual)
    ws = (borrowed(ws[0]), borrowed(ws[1]))
    s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11 = scratch
    scratch = (borrowed(s0), borrowed(s1), borrowed(s2), borrowed(s3), borrowed(s4), borrowed(s5), borrowed(s6),
               borrowed(s7), borrowed(s8), borrowed(s9), borrowed(s10), borrowed(s11))
    for i in range(first, nb, step):
        st, res = motion_record(w[i], g[i], b[i], length[i], chol[i], tols, ws, scratch, q_dot[i], q_lp[i],
                                forces[i], maintained[i])
        status[i] = st
        residual[i] = res


def warm_up() -> None:
    """Compile (or load) the motion entry points on a tiny grasp."""
    w = np.array([[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, -0.5]])
    g = np.array([-0.5, -1.0, -0.5])
    b = np.zeros(3)
    r = np.eye(3)
    tols = DEFAULT_TOLERANCES.as_array()
    motion_single(w, g, b, r, tols, True, False, r, 1.0, 1.0, g, b, np.empty(interpreted(packed_size)(3, 3)),
                  np.empty(6, dtype=np.bool_), np.empty(INFO_SIZE, dtype=np.int64))
    force_ranges(w, g, b, 0.0, DEFAULT_TOLERANCES.feasibility, np.empty(3), np.empty(3))
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]])
    for com, kinetic in ((np.zeros(0), False), (np.array([0.0, 0.5]), True)):
        motion_of_contacts(w, g, b, pts, np.zeros(2), com, 1.0, np.ones((1, 1)), kinetic, tols, True, False,
                           np.empty(interpreted(packed_size)(3, 3)), np.empty(6, dtype=np.bool_),
                           np.empty(INFO_SIZE, dtype=np.int64))
    mass_factor_into(1.0, np.zeros(3), np.eye(3), np.empty((6, 6)))
    for kinetic in (False, True):
        tie_break_factor_into(kinetic, 1.0, np.zeros(2), np.ones((1, 1)), 1.0, np.ones(3), np.eye(3), np.empty((3, 3)))
    for chol in (np.zeros((1, 0, 0)), r[None]):
        motion_batch(w[None], g[None], b[None], np.ones(1), chol, tols, 1, np.empty(1, dtype=np.int8),
                     np.empty((1, 3)), np.empty((1, 3)), np.empty((1, 3)), np.empty((1, 3), dtype=np.bool_),
                     np.empty(1))
