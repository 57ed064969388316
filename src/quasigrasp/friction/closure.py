"""Force closure with Coulomb friction, its LP measure, and the least friction that gives it.

A grasp with friction has **force closure** when the contacts' friction cones positively span
the wrench space: every wrench can be resisted. As for form closure (:mod:`quasigrasp.closure.form`)
that is decided by a linear program *and* a rank check: the cones' edge wrenches ``W_f`` must have
rank n_q, and

    max d   s.t.   W_f lam = 0                      (a self-balanced squeeze)
                   lam_e >= d / m_i                 (every edge e of contact i, m_i its edges)
                   sum_{e of i} lam_e <= 1          (normal intensity at most 1: the box (28))
                   lam >= 0

must have d > 0. Every edge has unit normal component, so contact i presses with normal
intensity ``sum lam_e >= d`` and its force minus the normal push ``d n_i`` stays in its cone: d
is how hard the grasp can squeeze while keeping every force inside its cone by a margin. Without
friction (one edge per contact) this is the paper's LP (25)-(28), and d is form closure's measure.
With ``cone="exact"`` the spatial cones are the exact second-order cones
``|f_t| <= mu f_n`` (clarabel), else the inscribed pyramid (:mod:`.cones`, conservative).

``min_friction`` is the least common mu (every contact the same) above which the grasp has force
closure: the set of such mu is open and upward closed, so this is its infimum; ``inf`` where no
mu gives force closure (a single contact, or contacts that cannot resist some wrench even with
unbounded friction). It is found by bisection on the closure test above, bracketed by the
friction a squeeze with free tangential forces needs; for planar grasps the bisection's answer
is then snapped to the root of the determinant of the three cone edges that close last (exact to
roundoff). Spatial answers are the pyramid's (at least the exact cone's) unless ``cone="exact"``.

Two fingers pinching a disk across a chord at angle alpha to their normals need mu > tan alpha:

>>> import math, quasigrasp as qg
>>> a = 0.3
>>> g = qg.Grasp.planar([[math.cos(a), math.sin(a)], [-math.cos(a), math.sin(a)]],
...                     [[-math.cos(a), -math.sin(a)], [math.cos(a), -math.sin(a)]],
...                     external_wrench=[0, 0, 0], mu=0.5)
>>> r = frictional_closure(g)
>>> r.force_closure, round(r.min_friction, 12) == round(math.tan(a), 12)
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..closure.form import unprevented_twist
from ..grasp import Grasp, as_grasp, numerical_rank
from ..results import ClosureStatus, Result
from ..tolerances import FRICTION_TOLERANCES
from ..validation import GraspInputError
from . import cones as fc
from ._programs import conic_solver_available, squeeze_lp, squeeze_socp

__all__ = ["FrictionalClosureResult", "frictional_closure", "min_friction"]

FloatArray = NDArray[np.float64]

#: bisection steps of min_friction at most (:class:`quasigrasp.tolerances.FrictionTolerances`)
MAX_BISECTIONS = FRICTION_TOLERANCES.max_bisections


@dataclass(frozen=True)
class FrictionalClosureResult(Result):
    """Force closure with friction (see the module docstring).

    ``force_closure`` and ``status`` (closed/open); ``measure`` d (0 without force closure) and
    ``lp_measure`` the program's optimum as solved; ``normal_intensities`` each contact's normal
    intensity in that squeeze; ``rank`` of the cones' wrenches (``full_rank``: n_q);
    ``min_friction`` the least common mu giving force closure (``inf``: none does; null in
    JSON); ``cone`` "planar" (exact), "pyramid" (``edges`` edges) or "exact" (second-order);
    ``certificate`` (no force closure) a unit twist no cone edge opposes (``W_f^T q_dot >= 0``;
    not given for the exact cone).
    """

    status: ClosureStatus
    force_closure: bool
    measure: float
    lp_measure: float
    normal_intensities: FloatArray
    rank: int
    full_rank: bool
    min_friction: float
    cone: str
    edges: int | None
    certificate: FloatArray | None
    message: str


def _cone_model(grasp: Grasp, cone: str) -> str:
    if cone not in ("pyramid", "exact"):
        raise GraspInputError("cone", f"expected pyramid or exact, got {cone!r}")
    if grasp.dimension == 2:
        return "planar"
    if cone == "exact" and not conic_solver_available():
        raise GraspInputError("cone", "the exact cone needs the clarabel package (pip install clarabel)")
    return cone


def _tangent_limit(grasp: Grasp) -> tuple[FloatArray, FloatArray]:
    """(W_n, W_t) on the normalised problem: normal wrenches (n_q x n_c) and every tangent's
    wrench, contact by contact (n_q x k n_c)."""
    wt = fc.tangent_wrenches(grasp)
    return grasp.normalized().wrench_matrix, wt.reshape(-1, grasp.n_q).T


def _squeeze(grasp: Grasp, mu: FloatArray, model: str, edges: int) -> tuple[float, FloatArray, FloatArray, int]:
    """(d, normal intensities, the wrench columns whose rank counts, rank) at friction ``mu``."""
    tol = grasp.tolerances
    if model == "exact" and np.any(mu > 0):
        wn = grasp.normalized().wrench_matrix
        wt = fc.tangent_wrenches(grasp)
        d, a, _ = squeeze_socp(wn, wt, mu)
        cols = np.hstack([wn] + [wt[i].T for i in np.flatnonzero(mu > 0)])
        return d, a, cols, numerical_rank(cols, tol.rank)
    cones = fc.contact_cones(grasp, mu, edges)
    w = fc.edge_wrenches(grasp, cones)
    d, lam, _ = squeeze_lp(w, cones.contact, cones.per_contact)
    normal = np.bincount(cones.contact, weights=lam, minlength=grasp.n_c)
    return d, normal, w, numerical_rank(w, tol.rank)


def _closed(grasp: Grasp, mu: float, model: str, edges: int) -> bool:
    d, _, _, rank = _squeeze(grasp, np.full(grasp.n_c, mu), model, edges)
    return rank == grasp.n_q and d > _threshold(grasp, model)


def _threshold(grasp: Grasp, model: str) -> float:
    # an interior-point optimum of 0 comes back as a small positive number
    return grasp.tolerances.equilibrium if model == "exact" else grasp.tolerances.positive


def min_friction(grasp: Grasp, edges: int = fc.DEFAULT_EDGES, cone: str = "pyramid") -> float:
    """The least common friction coefficient above which ``grasp`` has force closure (module
    docstring); ``inf`` when none gives it. Planar answers are exact; spatial ones are the
    pyramid's (``edges`` edges, conservative) or, with ``cone="exact"``, the second-order cone's."""
    grasp = as_grasp(grasp)
    model = _cone_model(grasp, cone)
    edges = fc.check_edges(edges)
    return _min_friction(grasp, model, edges)[0]


def _min_friction(grasp: Grasp, model: str, edges: int) -> tuple[float, str]:
    tol = grasp.tolerances
    n_q = grasp.n_q
    wn, wt = _tangent_limit(grasp)
    k = 1 if grasp.dimension == 2 else 2
    if numerical_rank(np.hstack([wn, wt]), tol.rank) < n_q:
        return math.inf, "the normals and tangents span fewer than n_q wrench directions: no friction gives closure"
    if _closed(grasp, 0.0, model, edges):
        return 0.0, "form closure without friction"
    owner = np.arange(grasp.n_c, dtype=np.int64)
    d, a, b = squeeze_lp(wn, owner, np.ones(grasp.n_c, dtype=np.int64), wt)
    if d <= tol.positive:
        return math.inf, "no squeeze presses on every contact, even with unbounded friction"
    ratio = np.linalg.norm(b.reshape(grasp.n_c, k), axis=1) / np.maximum(a, d)
    if model == "pyramid":
        ratio = ratio / math.cos(math.pi / edges)
    hi = float(np.max(ratio)) * (1.0 + math.sqrt(tol.feasibility)) + tol.positive
    for _ in range(MAX_BISECTIONS):  # the bound is closed up to roundoff: widen if it is not yet
        if _closed(grasp, hi, model, edges):
            break
        hi *= 2.0
    else:  # pragma: no cover - the squeeze above closes at any mu above its ratios
        return math.inf, "no friction coefficient found that gives closure"
    lo = 0.0
    for _ in range(MAX_BISECTIONS):
        if hi - lo <= tol.feasibility * max(hi, 1.0):
            break
        mid = 0.5 * (lo + hi)
        if _closed(grasp, mid, model, edges):
            hi = mid
        else:
            lo = mid
    value = 0.5 * (lo + hi)
    if grasp.dimension == 2:
        value = _snap_planar(grasp, lo, hi, value)
    if lo == 0.0:  # every mu tried above 0 closes: the infimum is 0 (to the bracket's width)
        return 0.0, "force closure with any friction (none at all: the normals alone are rank deficient)"
    return value, "by bisection on the closure test" + (", snapped to the closing edges' determinant"
                                                        if grasp.dimension == 2 else "")


def _snap_planar(grasp: Grasp, lo: float, hi: float, estimate: float) -> float:
    """The root of det[v_a(mu), v_b(mu), v_c(mu)] nearest ``estimate`` (within a few brackets),
    for the three cone-edge constraints ``v(mu) = w_n +- mu w_t`` a twist unprevented at ``lo``
    loads least: the edges that close the grasp at the threshold."""
    wn, wt = _tangent_limit(grasp)
    v0 = np.repeat(wn, 2, axis=1)
    v1 = np.repeat(wt, 2, axis=1) * np.tile([1.0, -1.0], grasp.n_c)
    z = unprevented_twist(v0 + lo * v1, "highs", grasp.tolerances.rank)
    if z is None:
        return estimate
    vlo = v0 + lo * v1
    slack = (vlo.T @ z) / np.linalg.norm(vlo, axis=0)
    triple = np.argsort(slack, kind="stable")[:3]
    samples = np.array([0.0, 1.0, -1.0, 2.0])
    dets = [np.linalg.det(v0[:, triple] + s * v1[:, triple]) for s in samples]
    coeffs = np.linalg.solve(np.vander(samples, 4), np.array(dets))
    if not np.any(coeffs):
        return estimate
    roots = np.roots(np.trim_zeros(coeffs, "f"))
    roots = roots[np.abs(roots.imag) <= grasp.tolerances.rank * max(1.0, abs(estimate))].real
    # the bisection decides closure by d > tolerance, so its bracket may sit a little above the
    # threshold (by the tolerance over the slope of d): look that far for the root
    window = 4.0 * (hi - lo) + math.sqrt(grasp.tolerances.feasibility) * max(1.0, estimate)
    near = roots[np.abs(roots - estimate) <= window]
    if near.size == 0:
        return estimate
    return float(max(near[np.argmin(np.abs(near - estimate))], 0.0))


def frictional_closure(grasp: Grasp, edges: int = fc.DEFAULT_EDGES, cone: str = "pyramid") -> FrictionalClosureResult:
    """Force closure with the grasp's friction, its measure d and ``min_friction`` (module
    docstring). ``edges``: the spatial pyramid's edges; ``cone``: "pyramid" or "exact" (spatial
    second-order cones, needs clarabel)."""
    grasp = as_grasp(grasp)
    model = _cone_model(grasp, cone)
    edges = fc.check_edges(edges)
    mu = fc.friction_coefficients(grasp)
    fc._require_contacts(grasp)
    tol = grasp.tolerances
    d, normal, cols, rank = _squeeze(grasp, mu, model, edges)
    n_q = grasp.n_q
    full_rank = rank == n_q
    closed = full_rank and d > _threshold(grasp, model)
    least, how = _min_friction(grasp, model, edges)
    if closed:
        reason = "the friction cones positively span the wrench space"
        certificate = None
    else:
        if not full_rank:
            reason = f"the cones' wrenches have rank {rank} < n_q = {n_q}: some wrench cannot be resisted"
        else:
            reason = "no squeeze keeps every contact force strictly inside its cone (d = 0)"
        z = None if model == "exact" else unprevented_twist(cols, "highs", tol.rank)
        if z is None and model == "exact":
            certificate = None
        elif z is None:
            certificate = None
            reason += " (on the boundary: no unprevented twist above tolerance either)"
        else:
            phys = grasp.normalized().twist_direction_to_physical(z)
            certificate = phys / np.linalg.norm(phys)
    reason += f"; min_friction {least:.6g}: {how}"
    return FrictionalClosureResult(
        status=ClosureStatus.CLOSED if closed else ClosureStatus.OPEN,
        force_closure=bool(closed),
        measure=float(d) if closed else 0.0,
        lp_measure=float(d) + 0.0,
        normal_intensities=np.where(normal < tol.roundoff, 0.0, normal) + 0.0,
        rank=int(rank),
        full_rank=bool(full_rank),
        min_friction=float(least),
        cone=model,
        edges=edges if model == "pyramid" else None,
        certificate=certificate,
        message=reason,
    )
