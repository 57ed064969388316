"""Private kinematics of the simulator: exact twist integration, contact gap functions and
the Gauss-Newton projection that keeps maintained contacts closed.

A *gap function* ``gap(pose, hand, theta)`` is the signed distance of one contact pair
(positive apart, zero touching, negative penetrating) as a function of the object's pose
with the hand at ``(hand, theta)``. It is built from a
:class:`~quasigrasp.hand.HandContact` by naming the features that touch (object vertex on a
palm edge, object edge on a palm vertex, object vertex on a link, fingertip on the object),
so it can be evaluated at any other pose: the nonlinear counterpart of a row of eq (3).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon, rotation_2d
from ..tolerances import SIMULATION_TOLERANCES
from .chain import PlanarHand
from .contacts import HandContact, _link_vertex_contacts

FloatArray = NDArray[np.float64]
GapFunction = Callable[[FloatArray, Any, Any], float]


def integrate_twist(pose: Any, twist: Any, dt: float) -> FloatArray:
    """The pose reached by holding the world-frame twist ``(vx, vy, w)`` of the pose's origin
    for ``dt``: a rotation by ``w dt`` about the instantaneous centre
    ``c = p + (-vy, vx) / w`` (a translation when ``w = 0``), not an Euler step.

    >>> integrate_twist([1.0, 0.0, 0.0], [0.0, 1.0, 1.0], math.pi).round(9).tolist()
    [-1.0, 0.0, 3.141592654]
    """
    q = np.asarray(pose, dtype=float)
    v = np.asarray(twist, dtype=float)
    angle = float(v[2]) * dt
    if abs(angle) < SIMULATION_TOLERANCES.small_angle:
        return np.array([q[0] + v[0] * dt, q[1] + v[1] * dt, q[2] + angle])
    c = q[:2] + np.array([-v[1], v[0]]) / v[2]
    p = c + rotation_2d(angle) @ (q[:2] - c)
    return np.array([p[0], p[1], q[2] + angle])



def signed_distance(vertices: FloatArray, normals: FloatArray, p: FloatArray) -> float:
    """Signed distance from ``p`` to a convex polygon (world vertices CCW, outward normals)."""
    c = np.einsum("ij,ij->i", normals, p - vertices)
    if np.max(c) <= 0.0:
        return float(np.max(c))
    w = np.roll(vertices, -1, axis=0)
    d = w - vertices
    t = np.clip(np.einsum("ij,ij->i", p - vertices, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
    nearest = vertices + t[:, None] * d
    return float(np.min(np.linalg.norm(p - nearest, axis=1)))


def _world_polygon(polygon: ConvexPolygon, pose: FloatArray) -> tuple[FloatArray, FloatArray]:
    r = rotation_2d(float(pose[2]))
    return polygon.vertices @ r.T + pose[:2], polygon.normals @ r.T


_PALM_CACHE: dict[int, tuple[Any, FloatArray, FloatArray]] = {}


def palm_geometry(palm: Any) -> tuple[FloatArray, FloatArray]:
    """World vertices and outward normals of a palm (cached per palm object)."""
    hit = _PALM_CACHE.get(id(palm))
    if hit is not None and hit[0] is palm:
        return hit[1], hit[2]
    if len(_PALM_CACHE) > 256:
        _PALM_CACHE.clear()
    r = rotation_2d(float(palm.pose[2]))
    verts = palm.shape.vertices @ r.T + palm.pose[:2]
    normals = palm.shape.normals @ r.T
    _PALM_CACHE[id(palm)] = (palm, verts, normals)
    return verts, normals


def penetration_depth(polygon: ConvexPolygon, pose: FloatArray, hand: PlanarHand, theta: Any) -> float:
    """How deep the hand and the object interpenetrate (0 when they do not): object vertices in
    the palm, palm vertices in the object, fingertip disks and (sampled) links in the object."""
    verts, normals = _world_polygon(polygon, pose)
    offsets = np.einsum("ij,ij->i", normals, verts)
    depth = 0.0

    def inside(points: FloatArray, v: FloatArray, n: FloatArray) -> float:
        c = points @ n.T - np.einsum("ij,ij->i", n, v)[None, :]
        return float(max(0.0, -np.max(c, axis=1).min())) if len(points) else 0.0

    if hand.palm is not None:
        pv, pn = palm_geometry(hand.palm)
        depth = max(depth, inside(verts, pv, pn), inside(pv, verts, normals))
    th = np.asarray(theta, dtype=float)
    world = None
    for i, f in enumerate(hand.fingers):
        joints = f.joint_positions(th[hand.joint_slice(i)])
        tip = joints[-1]
        depth = max(depth, f.fingertip_radius - signed_distance(verts, normals, tip))
        for k, (a, b) in enumerate(itertools.pairwise(joints)):
            depth = max(depth, segment_depth(normals, offsets, a, b))
            # and by the measure find_contacts uses for a vertex on a link (the vertex's distance
            # past the link's line, the C-function of Fig. 1): near a sharp vertex it exceeds the
            # segment's depth, and a step accepted by one measure must not be refused by the other
            if world is None:
                world = polygon.transformed(pose)
            keep_out = f.fingertip_radius if k == f.n_joints - 1 else 0.0
            for _, c in _link_vertex_contacts(world, np.array([a, b]), keep_out, 0.0):
                depth = max(depth, -c.gap)
    return depth


def segment_depth(normals: FloatArray, offsets: FloatArray, a: FloatArray, b: FloatArray) -> float:
    """Exact depth ``max_s min_i (o_i - n_i . p(s))`` of the segment ``a-b`` inside the polygon
    ``{x : n_i . x <= o_i}`` (0 when outside): the maximum of a concave piecewise-linear
    function, found at an end or where two of its lines cross."""
    lo = offsets - normals @ a
    slope = -(normals @ (b - a))
    cand = [0.0, 1.0]
    n = len(lo)
    for i in range(n):
        for j in range(i + 1, n):
            den = slope[i] - slope[j]
            if den != 0.0:
                s = (lo[j] - lo[i]) / den
                if 0.0 < s < 1.0:
                    cand.append(float(s))
    ss = np.array(cand)
    values = np.min(lo[None, :] + ss[:, None] * slope[None, :], axis=1)
    return float(max(0.0, values.max()))


def _vertex_on_palm_edge(polygon: ConvexPolygon, k: int, j: int) -> GapFunction:
    body = polygon.vertices[k]

    def gap(q: FloatArray, hand: PlanarHand, theta: Any) -> float:
        pv, pn = palm_geometry(hand.palm)
        v = rotation_2d(float(q[2])) @ body + q[:2]
        return float(pn[j] @ (v - pv[j]))

    return gap


def _edge_on_hand_point(polygon: ConvexPolygon, i: int, point: Callable[[PlanarHand, Any], FloatArray],
                        radius: float = 0.0) -> GapFunction:
    start, normal = polygon.vertices[i], polygon.normals[i]

    def gap(q: FloatArray, hand: PlanarHand, theta: Any) -> float:
        r = rotation_2d(float(q[2]))
        return float((r @ normal) @ (point(hand, theta) - (r @ start + q[:2])) - radius)

    return gap


def _palm_vertex(m: int) -> Callable[[PlanarHand, Any], FloatArray]:
    return lambda hand, theta: palm_geometry(hand.palm)[0][m]


def _vertex_on_link(polygon: ConvexPolygon, k: int, finger: int, link: int, side: float) -> GapFunction:
    body = polygon.vertices[k]

    def gap(q: FloatArray, hand: PlanarHand, theta: Any) -> float:
        seg = hand.fingers[finger].link_segments(np.asarray(theta)[hand.joint_slice(finger)])[link]
        u = (seg[1] - seg[0]) / np.linalg.norm(seg[1] - seg[0])
        m = side * np.array([-u[1], u[0]])
        v = rotation_2d(float(q[2])) @ body + q[:2]
        return float(m @ (v - seg[0]))

    return gap


def _fingertip(polygon: ConvexPolygon, finger: int) -> GapFunction:
    def gap(q: FloatArray, hand: PlanarHand, theta: Any) -> float:
        f = hand.fingers[finger]
        tip = f.fingertip(np.asarray(theta)[hand.joint_slice(finger)])
        verts, normals = _world_polygon(polygon, q)
        return signed_distance(verts, normals, tip) - f.fingertip_radius

    return gap


def _fixed_normal_vertex(polygon: ConvexPolygon, k: int, point: FloatArray, normal: FloatArray) -> GapFunction:
    body = polygon.vertices[k]
    n = np.asarray(normal, dtype=float)

    def gap(q: FloatArray, hand: PlanarHand, theta: Any) -> float:
        v = rotation_2d(float(q[2])) @ body + q[:2]
        return float(n @ (v - point))

    return gap


def gap_function(polygon: ConvexPolygon, pose: Any, hc: HandContact, hand: PlanarHand, theta: Any) -> GapFunction:
    """The gap function of the contact ``hc`` found with the object at ``pose``."""
    c = hc.contact
    if hc.body == "fingertip":
        return _fingertip(polygon, int(hc.finger))  # type: ignore[arg-type]
    if hc.body == "link":
        finger, link = int(hc.finger), int(hc.link)  # type: ignore[arg-type]
        seg = hand.fingers[finger].link_segments(np.asarray(theta)[hand.joint_slice(finger)])[link]
        u = seg[1] - seg[0]
        left = np.array([-u[1], u[0]])
        side = 1.0 if float(left @ np.asarray(c.normal)) >= 0.0 else -1.0
        return _vertex_on_link(polygon, c.feature, finger, link, side)
    # palm
    assert hand.palm is not None
    palm = hand.palm.world_shape()
    other = int(c.other_feature)  # type: ignore[arg-type]
    if c.other_kind == "vertex" and c.kind == "vertex":  # vertex-vertex (ambiguous): fixed normal
        normal = c.normal if c.normal is not None else np.array([0.0, 1.0])
        return _fixed_normal_vertex(polygon, c.feature, palm.vertices[other], -np.asarray(normal))
    if c.kind == "vertex":
        return _vertex_on_palm_edge(polygon, c.feature, other)
    if c.other_kind == "vertex":
        return _edge_on_hand_point(polygon, c.feature, _palm_vertex(other))
    # edge-edge end: a palm vertex on the object's edge, or an object vertex on the palm's edge
    p = np.asarray(c.point)
    n_b = palm.n_vertices
    ends_b = (other, (other + 1) % n_b)
    dist_b = [float(np.linalg.norm(palm.vertices[m] - p)) for m in ends_b]
    verts, _ = _world_polygon(polygon, np.asarray(pose, dtype=float))
    ends_a = (c.feature, (c.feature + 1) % polygon.n_vertices)
    dist_a = [float(np.linalg.norm(verts[k] - p)) for k in ends_a]
    if min(dist_b) < min(dist_a):
        return _edge_on_hand_point(polygon, c.feature, _palm_vertex(ends_b[int(np.argmin(dist_b))]))
    return _vertex_on_palm_edge(polygon, ends_a[int(np.argmin(dist_a))], other)


def gap_functions(polygon: ConvexPolygon, pose: Any, contacts: Sequence[HandContact], hand: PlanarHand,
                  theta: Any) -> list[GapFunction]:
    """Gap functions of ``contacts`` (found with the object at ``pose``)."""
    return [gap_function(polygon, pose, c, hand, theta) for c in contacts]


def project_pose(
    pose: FloatArray,
    gaps: Sequence[GapFunction],
    hand: Any,
    theta: Any,
    length: float,
    tol: float,
    max_iterations: int = SIMULATION_TOLERANCES.projection_iterations,
    unilateral: Sequence[GapFunction] = (),
) -> tuple[FloatArray, bool, float]:
    """Gauss-Newton on the gaps: the pose near ``pose`` where every gap in ``gaps`` is ~0 and
    every gap in ``unilateral`` is >= -tol (those that would penetrate are closed to 0 too).

    Each iteration takes the least-norm correction (rotation scaled by the object size
    ``length``) of the linearised gaps, with a finite-difference Jacobian. Returns the pose,
    whether ``max |gap| <= tol`` was reached, and that residual.
    """
    equal = list(gaps)
    others = list(unilateral)
    q = np.asarray(pose, dtype=float)
    for _ in range(len(others) + 1):
        q, ok, worst = _gauss_newton(q, equal, hand, theta, length, tol, max_iterations)
        if not ok:
            return q, False, worst
        bad = [g for g in others if g(q, hand, theta) < -tol]
        if not bad:
            return q, True, worst
        equal += bad
        others = [g for g in others if g not in bad]
    return q, False, worst


def _gauss_newton(pose: FloatArray, gaps: Sequence[GapFunction], hand: Any, theta: Any, length: float, tol: float,
                  max_iterations: int) -> tuple[FloatArray, bool, float]:
    q = np.asarray(pose, dtype=float).copy()
    if not gaps:
        return q, True, 0.0
    scale = np.array([1.0, 1.0, 1.0 / length])
    h = SIMULATION_TOLERANCES.jacobian_step * length

    def residual(x: FloatArray) -> FloatArray:
        return np.array([g(x, hand, theta) for g in gaps])

    r = residual(q)
    worst = float(np.max(np.abs(r)))
    for _ in range(max_iterations):
        if worst <= tol:
            return q, True, worst
        jac = np.empty((len(gaps), 3))
        for k in range(3):
            dq = np.zeros(3)
            dq[k] = h * scale[k]
            jac[:, k] = (residual(q + dq) - residual(q - dq)) / (2.0 * h)
        step, *_ = np.linalg.lstsq(jac, -r, rcond=SIMULATION_TOLERANCES.rcond)
        q_new = q + step * scale
        r_new = residual(q_new)
        worst_new = float(np.max(np.abs(r_new)))
        if not math.isfinite(worst_new) or worst_new > SIMULATION_TOLERANCES.divergence * worst + tol:
            return q, False, worst
        q, r, worst = q_new, r_new, worst_new
    return q, worst <= tol, worst
