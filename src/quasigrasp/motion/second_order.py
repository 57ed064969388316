"""Higher-order resolution of first-order indeterminate velocities (Section IV-B, Fig. 5).

When the velocity formulation (13), (3') is degenerate (Theorem 5), every twist of the
optimal face leaves the objective ``-g_ext^T q_dot`` unchanged: to first order the potential
energy does not change along the free directions ``d`` (the null space of ``W_ac^T``, eq 43;
Corollary 5.2 makes ``g_ext`` orthogonal to them). Whether the object is in a stable
equilibrium is then a second-order question (the paper: "a small finite rotation in either
direction does [raise the centre of gravity]", Fig. 5).

:func:`resolve_indeterminate` answers it numerically. For a basis ``d_1 .. d_k`` of the free
directions it displaces the object by finite twists ``x_1 d_1 + .. + x_k d_k`` (``|x| = eps``
times the object size), re-projects the pose onto the *active* contacts (a few Gauss-Newton
iterations keep their gaps at 0, the nonlinear version of eq 42), and measures the potential
energy ``U = -m a . r_com``. Central second differences give the Hessian of U on the
constraint manifold (chart-independent at this critical point), made dimensionless by
``m |a| / L``. Its eigenvalues decide:

* all above ``flat_tol``: a strict local minimum of the potential, ``"higher_order_stable"``
  (Fig. 5: an object with flat faces on two supports, the centre of gravity below the
  normals' intersection);
* one below ``-flat_tol``: ``"higher_order_unstable"``, the potential falls along
  ``falling_direction`` (the object moves that way);
* otherwise ``"unresolved"``: flat to second order (Fig. 4: a box translating along a level
  palm; only an auxiliary rule such as least kinetic energy can pick the velocity).

Input is a :class:`ContactState` (the simulator's geometry: polygon, pose, hand, contacts) or
a :class:`~quasigrasp.Grasp` with gravity. A grasp has no shapes, so a surface model is
assumed: ``"object_faces"`` (default, Fig. 5: the object is flat at each contact, a line
through ``p_i`` normal to ``n_i`` moving with the object, and the hand touches it at the
fixed point ``p_i``) or ``"hand_faces"`` (the object touches fixed hand lines with a vertex).

>>> import math
>>> from quasigrasp import Grasp, Gravity
>>> s = 1 / math.sqrt(2)
>>> v = Grasp.planar([[-1, 0], [1, 0]], [[s, s], [-s, s]], gravity=Gravity(1.0, [0, 0.5], [0, -9.81]))
>>> resolve_indeterminate(v).resolution                       # Fig. 5
'higher_order_stable'
>>> resolve_indeterminate(v, model="hand_faces").resolution   # vertices sliding on a fixed V
'higher_order_unstable'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon, as_pose, rotation_2d
from ..grasp import Grasp, Gravity
from ..hand.chain import PlanarHand
from ..hand.contacts import HandContact, grasp_from_contacts
from ..hand.kinematics import GapFunction, gap_functions, integrate_twist, project_pose
from ..results import Result, SecondOrderStatus, json_meta
from ..tolerances import SIMULATION_TOLERANCES
from ..validation import GraspInputError, as_vector
from .velocity import MotionResult, MotionStatus, predict_motion

__all__ = ["RESOLUTIONS", "ContactState", "HigherOrderResult", "resolve_indeterminate"]

FloatArray = NDArray[np.float64]

#: The possible answers of :func:`resolve_indeterminate`.
RESOLUTIONS = tuple(s.value for s in SecondOrderStatus)


@dataclass(frozen=True, eq=False)
class ContactState:
    """The object held by a hand: ``polygon`` (body frame) at ``pose``, the ``hand`` at joint
    angles ``theta``, the ``contacts`` (from :func:`~quasigrasp.hand.find_contacts`, ambiguous
    ones resolved), and the load: ``mass`` under ``acceleration`` (gravity), ``inertia``
    about the centre of mass (for the least-kinetic-energy tie-break)."""

    polygon: ConvexPolygon
    pose: FloatArray
    hand: PlanarHand
    theta: FloatArray
    contacts: tuple[HandContact, ...]
    mass: float
    acceleration: FloatArray
    inertia: float | None = None

    def gravity(self) -> Gravity:
        assert self.polygon.center_of_mass is not None
        com = rotation_2d(float(self.pose[2])) @ self.polygon.center_of_mass + np.asarray(self.pose)[:2]
        return Gravity(self.mass, com, self.acceleration, inertia=self.inertia)

    def grasp(self, theta_dot: Any = None) -> Grasp:
        """The grasp (eq 2, 3) of these contacts: reference point the object frame's origin."""
        return grasp_from_contacts(self.polygon, self.pose, self.contacts, self.hand, self.theta, theta_dot,
                                   gravity=self.gravity())


@dataclass(frozen=True)
class HigherOrderResult(Result):
    """The verdict of :func:`resolve_indeterminate`.

    ``status`` (and ``resolution``, the same value): higher_order_stable,
    higher_order_unstable or unresolved. ``directions`` (3 x k; rows in JSON): the free twists
    used (about the reference point, unit in the metric ``vx^2 + vy^2 + (L w)^2``);
    ``hessian`` (k x k) and ``eigenvalues``: the second-order change of the potential along
    them, in units of ``m |a| / L``; ``energy_changes`` (k x 2): ``U(+eps d_i) - U_0`` and
    ``U(-eps d_i) - U_0`` in units of ``m |a| L eps^2``; ``falling_direction``: a twist along
    which U falls (unstable only).
    """

    status: SecondOrderStatus = field(init=False)
    resolution: str
    directions: FloatArray = field(metadata=json_meta(encode=np.transpose))
    hessian: FloatArray
    eigenvalues: FloatArray
    energy_changes: FloatArray
    falling_direction: FloatArray | None = None
    message: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", SecondOrderStatus(self.resolution))


def _grasp_model(grasp: Grasp, model: str) -> tuple[FloatArray, list[GapFunction], FloatArray, float, FloatArray,
                                                    float]:
    """Pose, gap functions, body COM, mass, acceleration and size for a bare grasp."""
    if grasp.points is None or grasp.normals is None or grasp.n_q != 3:
        raise GraspInputError("grasp", "higher-order resolution needs a planar grasp given by contact points")
    if grasp.gravity is None:
        raise GraspInputError("grasp.gravity", "higher-order resolution needs gravity (mass, centre of mass)")
    ref = np.zeros(2) if grasp.reference_point is None else np.asarray(grasp.reference_point, dtype=float)
    pose = np.array([ref[0], ref[1], 0.0])
    body = np.asarray(grasp.points, dtype=float) - ref
    normals = np.asarray(grasp.normals, dtype=float)
    fixed = np.asarray(grasp.points, dtype=float)
    gaps: list[GapFunction] = []
    for b, n, h in zip(body, normals, fixed, strict=True):
        if model == "object_faces":
            def gap(q: FloatArray, _h: Any, _t: Any, b: FloatArray = b, n: FloatArray = n, h: FloatArray = h) -> float:
                r = rotation_2d(float(q[2]))
                return float(-(r @ n) @ (h - (r @ b + q[:2])))
        else:
            def gap(q: FloatArray, _h: Any, _t: Any, b: FloatArray = b, n: FloatArray = n, h: FloatArray = h) -> float:
                r = rotation_2d(float(q[2]))
                return float(n @ (r @ b + q[:2] - h))
        gaps.append(gap)
    com_body = np.asarray(grasp.gravity.center_of_mass, dtype=float) - ref
    size = float(max(np.max(np.linalg.norm(body, axis=1)), np.linalg.norm(com_body),
                     SIMULATION_TOLERANCES.min_size))
    return pose, gaps, com_body, grasp.gravity.mass, np.asarray(grasp.gravity.acceleration, dtype=float), size


def resolve_indeterminate(
    state: ContactState | Grasp,
    motion: MotionResult | None = None,
    *,
    eps: float = SIMULATION_TOLERANCES.displacement,
    flat_tol: float = SIMULATION_TOLERANCES.flat,
    model: str = "object_faces",
) -> HigherOrderResult:
    """Settle a first-order indeterminate velocity by the potential energy to second order.

    ``motion`` is the :func:`~quasigrasp.predict_motion` result of the state's grasp (computed
    when omitted); its ``free_directions`` (eq 43) and ``active_contacts`` (positive
    intensities, eq 42) are used. ``eps``: the finite displacement relative to the object's
    size; ``flat_tol``: eigenvalues of the dimensionless Hessian within it count as zero;
    ``model`` (bare grasps only): ``"object_faces"`` or ``"hand_faces"`` (module docstring).

    >>> from quasigrasp.reproduction.paper import figure_four
    >>> resolve_indeterminate(figure_four()).resolution   # box on a level palm: neutral
    'unresolved'
    """
    if model not in ("object_faces", "hand_faces"):
        raise GraspInputError("model", f"expected object_faces or hand_faces, got {model!r}")
    if not (isinstance(eps, int | float) and 0.0 < eps < 0.1):
        raise GraspInputError("eps", f"must be a number in (0, 0.1), got {eps!r}")
    if isinstance(state, Grasp):
        grasp = state
        pose, all_gaps, com_body, mass, acc, size = _grasp_model(grasp, model)
        hand: Any = None
        theta: Any = None
    elif isinstance(state, ContactState):
        grasp = state.grasp()
        pose = as_pose(state.pose)
        hand, theta = state.hand, state.theta
        all_gaps = gap_functions(state.polygon, pose, state.contacts, state.hand, state.theta)
        assert state.polygon.center_of_mass is not None
        com_body = np.asarray(state.polygon.center_of_mass, dtype=float)
        mass = state.mass
        acc = as_vector(state.acceleration, "acceleration", length=2)
        size = float(np.max(np.linalg.norm(state.polygon.vertices, axis=1)))
    else:
        raise GraspInputError("state", "expected a quasigrasp.Grasp or a ContactState")
    if motion is None:
        motion = predict_motion(grasp)
    if motion.status is not MotionStatus.INDETERMINATE:
        raise GraspInputError("motion", f"status is {motion.status.value}: nothing to resolve")
    free = motion.free_directions
    weight = mass * float(np.linalg.norm(acc))
    if free is None or free.shape[1] == 0 or weight == 0.0:
        k = 0 if free is None else free.shape[1]
        return HigherOrderResult("unresolved", np.zeros((3, k)), np.zeros((k, k)), np.zeros(k), np.zeros((k, 2)),
                                 message="no potential energy (zero gravity)" if weight == 0.0 else "no free direction")
    metric = np.array([1.0, 1.0, size])
    basis, _ = np.linalg.qr(metric[:, None] * free)
    directions = basis / metric[:, None]
    k = directions.shape[1]
    gaps = [all_gaps[i] for i in motion.active_contacts]
    tol = SIMULATION_TOLERANCES.second_order_projection * size
    iterations = SIMULATION_TOLERANCES.second_order_iterations

    def potential(q: FloatArray) -> float:
        com = rotation_2d(float(q[2])) @ com_body + q[:2]
        return float(-mass * acc @ com)

    base, ok, _ = project_pose(pose, gaps, hand, theta, size, tol, max_iterations=iterations)
    if not ok:
        return HigherOrderResult("unresolved", directions, np.zeros((k, k)), np.zeros(k), np.zeros((k, 2)),
                                 message="could not project the pose onto the active contacts")
    u0 = potential(base)
    h = eps * size
    failed = False

    def change(x: FloatArray) -> float:
        nonlocal failed
        q = integrate_twist(base, directions @ x, 1.0)
        q, ok, _ = project_pose(q, gaps, hand, theta, size, tol, max_iterations=iterations)
        failed = failed or not ok
        return potential(q) - u0

    e = np.eye(k)
    changes = np.array([[change(h * e[i]), change(-h * e[i])] for i in range(k)])
    hess = np.zeros((k, k))
    for i in range(k):
        hess[i, i] = (changes[i, 0] + changes[i, 1]) / h**2
        for j in range(i + 1, k):
            value = (change(h * (e[i] + e[j])) + change(-h * (e[i] + e[j]))
                     - change(h * (e[i] - e[j])) - change(h * (e[j] - e[i]))) / (4.0 * h**2)
            hess[i, j] = hess[j, i] = value
    hess_hat = hess * size / weight
    values, vectors = np.linalg.eigh(hess_hat)
    changes_hat = changes / (weight * size * eps**2)
    if failed:
        return HigherOrderResult("unresolved", directions, hess_hat, values, changes_hat,
                                 message="a displaced pose could not be re-projected onto the active contacts")
    if values[0] < -flat_tol:
        fall = directions @ vectors[:, 0]
        return HigherOrderResult("higher_order_unstable", directions, hess_hat, values, changes_hat, fall,
                                 message=f"the potential energy falls along a free twist (curvature {values[0]:.3g})")
    if values[0] > flat_tol:
        return HigherOrderResult("higher_order_stable", directions, hess_hat, values, changes_hat,
                                 message="strict local minimum of the potential energy on the active contacts")
    return HigherOrderResult("unresolved", directions, hess_hat, values, changes_hat,
                             message="the potential energy is flat along a free twist (neutral, as in Fig. 4)")
