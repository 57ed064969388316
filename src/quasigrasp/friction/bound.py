"""How much friction a frictionless prediction survives: the paper's future work (Section V:
"bounds in the coefficients of friction, which if satisfied, would allow the successful execution
of dexterous manipulation plans generated under the frictionless assumption").

The frictionless prediction (:func:`quasigrasp.predict_motion`: the object velocity q_dot, for an
indeterminate grasp the reported least-kinetic-energy one, and each contact's mode) stays a
consistent quasi-static solution with Coulomb friction mu at the chosen contacts when, with that
q_dot and those modes:

* a maintained contact whose relative tangential velocity (object point minus hand point) is not
  zero *slides*: it carries the friction force ``mu c_n`` opposing that velocity;
* a maintained contact that does not slide *sticks*: any force in its friction cone;
* a breaking contact carries nothing; the other contacts stay frictionless;
* and the object is in equilibrium, ``sum (normal + friction) + g_ext = 0``, with every c_n >= 0.

``mu_bar`` is the largest number such that this holds for every mu in [0, mu_bar]: friction up to
mu_bar cannot spoil the prediction (``inf``: no friction can). It is where some contact's normal
force is driven to zero (beyond, the friction at the sliding contacts would have it pull: the
object tips or the contact breaks); ``binding`` names that contact.

For each mu the check is an LP (the wrench of a sliding contact is ``w_n - mu w_t(s)``, a cone edge;
a sticking one any combination of its cone's edges). Feasibility can change only where ``-g_ext``
crosses the boundary of the cone these columns span; for planar grasps those values are the roots
of ``det[a_j(mu), a_k(mu), g_ext]`` over pairs of columns (quadratics), so the answer is exact: the
LP is solved between consecutive roots (with the roots of det[a_j, a_k, a_l], where the cone
itself changes: the forces grow without bound, the contacts jam). Spatial grasps (sticking
cones: the inscribed pyramid) are scanned on a geometric grid of mu and the first change is
found by bisection.

A box of width w pushed across a floor (friction at the floor only) by a frictionless finger at
height h slides as predicted until mu = w / (2 h); beyond, it tips over its front edge:

>>> from quasigrasp import Grasp, Gravity
>>> w, h = 1.0, 0.8
>>> box = Grasp.planar([[-w / 2, 0], [w / 2, 0], [-w / 2, h]], [[0, 1], [0, 1], [1, 0]],
...                    gravity=Gravity(1.0, [0, 0.5], [0, -9.81], inertia=1 / 6),
...                    hand_velocity=[[0, 0], [0, 0], [0.1, 0]], mu=[0.3, 0.3, 0])
>>> b = friction_bound(box, contacts=[0, 1])
>>> round(b.mu_bar, 12), w / (2 * h), b.binding_contact, b.contact_modes
(0.625, 0.625, 0, ('sliding', 'sliding', 'frictionless'))
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..grasp import Grasp, as_grasp
from ..lp import LinearProgram, solve
from ..results import Result, ValidityStatus
from ..tolerances import FRICTION_TOLERANCES
from ..validation import GraspInputError
from . import cones as fc

__all__ = ["FrictionBoundResult", "friction_bound"]

FloatArray = NDArray[np.float64]

#: the spatial scan's grid: mu from GRID_LOW to GRID_HIGH (three decades either side of 1), each
#: point GRID_RATIO times the last; a loss below GRID_LOW is found by bisection from 0; at most
#: MAX_BISECTIONS steps a transition (:class:`quasigrasp.tolerances.FrictionTolerances`)
GRID_HIGH, GRID_RATIO = FRICTION_TOLERANCES.grid_high, FRICTION_TOLERANCES.grid_ratio
GRID_LOW = 1.0 / GRID_HIGH
MAX_BISECTIONS = FRICTION_TOLERANCES.max_bisections


@dataclass(frozen=True)
class FrictionBoundResult(Result):
    """The friction bound of the frictionless prediction (module docstring).

    ``status`` valid (a prediction with equilibrium to test) or not_applicable; ``mu_bar``
    (``inf``: friction never spoils it; null in JSON); ``binding`` what limits it, in words,
    and ``binding_contact`` its index (None when nothing does); ``contacts`` where friction was
    varied; ``contact_modes`` per contact: "sliding", "sticking" or "breaking" ("frictionless"
    for maintained contacts outside ``contacts``); ``sliding_velocity`` the relative tangential
    velocities (object point minus hand point; n_c x d); ``grasp_mu_within`` whether the grasp's
    own mu at those contacts is at most mu_bar.
    """

    status: ValidityStatus
    mu_bar: float | None
    binding: str
    binding_contact: int | None
    contacts: tuple[int, ...]
    contact_modes: tuple[str, ...] | None
    sliding_velocity: FloatArray | None
    grasp_mu_within: bool | None
    message: str


def hand_point_velocities(grasp: Grasp) -> tuple[FloatArray, str]:
    """The hand's velocity at each contact (n_c x d), and where it came from: the grasp's
    ``hand_velocity``, its hand model, or (unknown tangential part) only the normal part."""
    if grasp.hand_velocity is not None:
        return np.asarray(grasp.hand_velocity, dtype=np.float64), "hand_velocity"
    hand = grasp.hand
    normals = grasp.normals
    assert normals is not None and grasp.points is not None
    if hand is not None and hasattr(hand, "contact_links") and hasattr(hand, "model"):
        model, theta, theta_dot = hand.model, hand.joint_angles, hand.joint_velocities
        out = np.zeros((grasp.n_c, 2))
        for i, (finger, link) in enumerate(hand.contact_links):
            p = grasp.points[i]
            if finger is None:
                out[i] = model.palm.point_velocity(p) if model.palm is not None else 0.0
            else:
                out[i] = model.point_jacobian(p, finger, link, theta) @ theta_dot
        return out, "the hand model"
    return normals * grasp.hand_normal_velocity[:, None], "normal part only (the tangential part is not known: 0)"


def _object_point_velocities(grasp: Grasp, q_dot: FloatArray) -> FloatArray:
    assert grasp.points is not None
    ref = grasp.reference_point if grasp.reference_point is not None else np.zeros(grasp.dimension)
    rel = grasp.points - ref
    if grasp.dimension == 2:
        v, w = q_dot[:2], q_dot[2]
        return v[None, :] + w * np.stack([-rel[:, 1], rel[:, 0]], axis=1)
    return q_dot[None, :3] + np.cross(q_dot[3:], rel)


def _not_applicable(why: str, contacts: tuple[int, ...]) -> FrictionBoundResult:
    return FrictionBoundResult(ValidityStatus.NOT_APPLICABLE, None, why, None, contacts, None, None, None, why)


def friction_bound(grasp: Grasp, contacts: Any = None, motion: Any = None,
                   edges: int = fc.DEFAULT_EDGES) -> FrictionBoundResult:
    """The largest mu_bar such that friction mu in [0, mu_bar] at ``contacts`` (default all) keeps
    the frictionless prediction ``motion`` (default :func:`quasigrasp.predict_motion`) a
    consistent Coulomb solution (module docstring). ``edges``: the spatial sticking cones' pyramid."""
    grasp = as_grasp(grasp)
    edges = fc.check_edges(edges)
    fc._require_contacts(grasp)
    n_c = grasp.n_c
    if contacts is None:
        chosen = tuple(range(n_c))
    else:
        try:
            chosen = tuple(sorted({int(i) for i in contacts}))
        except (TypeError, ValueError):
            raise GraspInputError("contacts", "expected contact indices") from None
        if any(not 0 <= i < n_c for i in chosen) or any(isinstance(i, bool) for i in contacts):
            raise GraspInputError("contacts", f"expected indices in 0..{n_c - 1}")
    if motion is None:
        from ..motion import predict_motion

        motion = predict_motion(grasp)
    if motion.object_velocity is None or motion.contact_modes is None:
        return _not_applicable(f"no frictionless prediction to keep: the grasp is {motion.status.value}", chosen)
    q_dot = np.asarray(motion.object_velocity, dtype=np.float64)
    hand_v, source = hand_point_velocities(grasp)
    normals = grasp.normals
    assert normals is not None
    rel = _object_point_velocities(grasp, q_dot) - hand_v
    tangential = rel - np.sum(rel * normals, axis=1)[:, None] * normals
    tol = grasp.tolerances
    speed = max(float(np.max(np.linalg.norm(_object_point_velocities(grasp, q_dot), axis=1))),
                float(np.max(np.linalg.norm(hand_v, axis=1))))
    tangential = np.where(np.abs(tangential) <= tol.feasibility * speed, 0.0, tangential) + 0.0
    modes: list[str] = []
    for i in range(n_c):
        if motion.contact_modes[i] != "maintained":
            modes.append("breaking")
        elif i not in chosen:
            modes.append("frictionless")
        else:
            modes.append("sliding" if np.linalg.norm(tangential[i]) > tol.feasibility * speed else "sticking")
    a0, a1, owner = _columns(grasp, modes, tangential, edges)
    g = grasp.normalized().external_wrench
    problem = _Feasibility(a0, a1, -g)
    if not problem.feasible(0.0):  # pragma: no cover - the frictionless prediction is in equilibrium
        return _not_applicable("the frictionless prediction is not in equilibrium on the normalised problem", chosen)
    if grasp.dimension == 2:
        mu_bar = _first_loss_planar(problem, tol.rank)
    else:
        mu_bar = _first_loss_scan(problem, tol.feasibility)
    note = "" if source == "hand_velocity" else f"; hand velocity at the contacts: {source}"
    own = fc.friction_coefficients(grasp)[list(chosen)] if chosen else np.zeros(0)
    within = bool(np.all(own <= mu_bar)) if chosen else None
    if math.isinf(mu_bar):
        return FrictionBoundResult(ValidityStatus.VALID, math.inf, "nothing: no friction spoils the prediction", None,
                                   chosen, tuple(modes), tangential, within,
                                   "the prediction stays consistent for every mu" + note)
    binding = None if problem.jammed else problem.binding(mu_bar, owner, tol.positive)
    if problem.jammed:
        words = ("the contacts jam: the forces needed grow without bound as mu nears mu_bar (the friction at the "
                 "sliding contacts wedges the object)")
    elif binding is None:
        words = "equilibrium is lost (no single contact force reaches zero)"
    else:
        words = (f"contact {binding}'s normal force falls to zero (beyond, the friction at the sliding contacts "
                 "would have it pull: the object tips or the contact breaks)")
    return FrictionBoundResult(ValidityStatus.VALID, float(mu_bar), words, binding, chosen, tuple(modes), tangential,
                               within, f"friction up to mu_bar = {mu_bar:.6g} keeps the prediction" + note)


def _columns(grasp: Grasp, modes: list[str], tangential: FloatArray,
             edges: int) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
    """``A(mu) = a0 + mu a1`` (normalised wrenches, one column per sliding or frictionless
    contact, one per cone edge of a sticking one) and each column's contact."""
    ng = grasp.normalized()
    wn = ng.wrench_matrix
    points = grasp.points
    assert points is not None
    center = ng.center if ng.center is not None else np.zeros(grasp.dimension)
    bases = fc.tangent_bases(grasp)
    if grasp.dimension == 2:
        dirs = np.array([[1.0], [-1.0]])
    else:
        phi = 2.0 * np.pi * np.arange(edges) / edges
        dirs = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    c0, c1, owner = [], [], []
    for i, mode in enumerate(modes):
        if mode == "breaking":
            continue
        if mode == "frictionless":
            forces = np.zeros((1, grasp.dimension))
        elif mode == "sliding":
            forces = -(tangential[i] / np.linalg.norm(tangential[i]))[None, :]
        else:
            forces = dirs @ bases[i]
        for f in forces:
            c0.append(wn[:, i])
            c1.append(fc.wrenches(points[i:i + 1], f[None, :], center)[:, 0] * ng.row_scale)
            owner.append(i)
    n_q = grasp.n_q
    if not c0:
        return np.zeros((n_q, 0)), np.zeros((n_q, 0)), np.zeros(0, dtype=np.int64)
    return np.array(c0).T, np.array(c1).T, np.array(owner, dtype=np.int64)


class _Feasibility:
    """``exists lam >= 0 : (a0 + mu a1) lam = rhs``, by LP (HiGHS)."""

    def __init__(self, a0: FloatArray, a1: FloatArray, rhs: FloatArray) -> None:
        self.a0, self.a1, self.rhs = a0, a1, rhs
        self.jammed = False  # set when the loss is three columns turning coplanar

    def _lp(self, mu: float, cost: FloatArray | None = None) -> Any:
        a = self.a0 + mu * self.a1
        n = a.shape[1]
        c = np.zeros(n) if cost is None else cost
        return solve(LinearProgram(c, a, self.rhs, self.rhs, np.zeros(n)), "highs")

    def feasible(self, mu: float) -> bool:
        if self.a0.shape[1] == 0:
            return not np.any(self.rhs)
        return self._lp(mu).optimal

    def binding(self, mu: float, owner: NDArray[np.int64], tol: float) -> int | None:
        """The contact whose largest normal force at ``mu`` is smallest, if at most ``tol``."""
        best: tuple[float, int] | None = None
        for i in np.unique(owner):
            cost = -(owner == i).astype(np.float64)
            sol = self._lp(mu, cost)
            top = -sol.objective if sol.optimal else 0.0
            if sol.status.value == "unbounded":
                top = math.inf
            if best is None or top < best[0]:
                best = (top, int(i))
        if best is None or best[0] > tol:
            return None
        return best[1]


def _first_loss_planar(problem: _Feasibility, rtol: float) -> float:
    """Exact for n_q = 3: feasibility changes only where ``rhs`` meets a face of the columns' cone,
    at roots of det[a_j(mu), a_k(mu), rhs] (quadratics), or where three columns turn coplanar (the
    cone itself changes; the forces grow without bound: jamming), at roots of det[a_j, a_k, a_l]."""
    a0, a1, rhs = problem.a0, problem.a1, problem.rhs
    n = a0.shape[1]
    roots: dict[float, str] = {}
    sets = [(j, k, None) for j, k in itertools.combinations(range(n), 2)]
    sets += list(itertools.combinations(range(n), 3))
    for cols in sets:
        degree = 2 if cols[2] is None else 3
        samples = np.arange(degree + 1, dtype=np.float64)
        vals = []
        for s in samples:
            m = [a0[:, c] + s * a1[:, c] for c in cols if c is not None]
            vals.append(np.linalg.det(np.stack(m + ([rhs] if degree == 2 else []), axis=1)))
        coeffs = np.linalg.solve(np.vander(samples, degree + 1), np.array(vals))
        size = max(float(np.max(np.abs(vals))), float(np.max(np.abs(coeffs))))
        if size == 0.0 or np.all(np.abs(coeffs) <= rtol * size):
            continue
        coeffs = np.where(np.abs(coeffs) <= rtol * size, 0.0, coeffs)
        for r in np.roots(np.trim_zeros(coeffs, "f")):
            if abs(r.imag) <= rtol * max(1.0, abs(r.real)) and r.real > 0:
                kind = "face" if degree == 2 else "jam"
                roots[float(r.real)] = "face" if roots.get(float(r.real)) == "face" else kind
    mu_bar = _walk(problem, sorted(roots))
    problem.jammed = roots.get(mu_bar) == "jam"
    return mu_bar


def _first_loss_scan(problem: _Feasibility, rtol: float) -> float:
    """The first mu of a geometric grid where the LP is infeasible, refined by bisection."""
    n = int(math.log(GRID_HIGH / GRID_LOW) / math.log(GRID_RATIO)) + 1
    previous = 0.0
    for x in [GRID_LOW * GRID_RATIO ** k for k in range(n)]:
        if problem.feasible(x):
            previous = x
            continue
        lo, hi = previous, x
        for _ in range(MAX_BISECTIONS):
            if hi - lo <= rtol * max(hi, 1.0):
                break
            mid = 0.5 * (lo + hi)
            if problem.feasible(mid):
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)
    return math.inf


def _walk(problem: _Feasibility, roots: list[float]) -> float:
    """Feasibility is constant between consecutive roots: test one point inside each interval
    (never a root itself, where the LP is degenerate), in order; the answer is the root before the
    first infeasible interval."""
    edges = [0.0, *roots]
    beyond = [edges[-1] + 1.0]
    for left, right in zip(edges, roots + beyond, strict=True):
        if not problem.feasible(0.5 * (left + right)):
            return left
    return math.inf
