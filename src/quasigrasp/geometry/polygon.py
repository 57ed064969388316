"""Planar convex polygons, the paper's C-functions (Fig. 1) and contact detection.

Conventions. A pose is ``(x, y, theta)``: a body point ``p`` is at
``R(theta) p + (x, y)`` in the world. Vertices are stored counter-clockwise; edge ``i``
runs from vertex ``i`` to vertex ``i + 1`` (indices mod n) and its outward unit normal is
the edge direction turned clockwise, ``(d_y, -d_x) / |d|``.

C-functions (Lozano-Perez; Trinkle 1992, Section II, Fig. 1). The C-function of an edge
``e`` and a vertex ``v`` is the signed distance from the line of ``e`` to ``v`` along
``e``'s outward normal: ``C(e, v) = n_e . (v - s_e)``. For an edge ``e_11`` of polygon 1
and a vertex ``v_21`` of polygon 2 the contact is valid when

* ``C(e_11, v_21) = 0`` (touching; ``> 0`` separated);
* ``C(e_10, v_21) <= 0`` and ``C(e_12, v_21) <= 0``: ``v_21`` lies between the ends of
  ``e_11`` (``e_10``, ``e_12`` are the edges before and after ``e_11``);
* ``C(e_22, v_11) >= 0`` and ``C(e_21, v_12) >= 0``: the polygons do not interpenetrate
  (the two edges of polygon 2 at ``v_21`` keep the ends of ``e_11`` outside). With CCW
  order the edge of polygon 2 *leaving* ``v_21`` is paired with the *start* vertex of
  ``e_11`` and the edge *entering* ``v_21`` with its *end* vertex.

:func:`edge_vertex_c_functions` returns the five values; :func:`c_function_edge_vertex`
the first one for any edge and vertex.

Contacts (:class:`~quasigrasp.geometry.contact.Contact`) have their normal pointing INTO
the polygon (the object): the direction of the force the finger applies on it. A gap of at
most ``tol`` counts as contact; a penetration deeper than ``tol`` is still reported, with
``Contact.penetrating`` true.

>>> square = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> square.area, square.centroid
(1.0, array([0.5, 0.5]))
>>> c = contact_with_disk(square, (0, 0, 0), center=[0.5, -0.25], radius=0.25)
>>> c.kind, c.feature, c.point, c.normal
('edge', 0, array([0.5, 0. ]), array([0., 1.]))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import GEOMETRY_TOLERANCES
from ..validation import GraspInputError, as_matrix, as_positive_number, as_vector
from .contact import DEFAULT_CONTACT_TOLERANCE, Contact

__all__ = [
    "ConvexPolygon",
    "Edge",
    "EdgeVertexCFunctions",
    "as_pose",
    "c_function_edge_vertex",
    "contact_with_disk",
    "contact_with_point",
    "edge_vertex_c_functions",
    "polygon_polygon_contacts",
    "random_convex_polygon",
    "rotation_2d",
    "transform_points",
]

FloatArray = NDArray[np.float64]

_CONVEXITY_RTOL = GEOMETRY_TOLERANCES.degenerate  # turn cross products below this * (size)^2 count as collinear


# ---------------------------------------------------------------------------------- poses
def as_pose(pose: Any, field: str = "pose") -> FloatArray:
    """A planar pose ``(x, y, theta)`` as a float array (validated)."""
    return as_vector(pose, field, length=3)


def rotation_2d(theta: float) -> FloatArray:
    """The rotation matrix ``R(theta)``.

    >>> rotation_2d(math.pi / 2).round(12)
    array([[ 0., -1.],
           [ 1.,  0.]])
    """
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def transform_points(points: Any, pose: Any) -> FloatArray:
    """World coordinates ``R(theta) p + (x, y)`` of body points (rows) at ``pose``.

    >>> transform_points([[1.0, 0.0]], (1.0, 2.0, math.pi / 2)).round(12)
    array([[1., 3.]])
    """
    pts = np.asarray(points, dtype=float)
    q = as_pose(pose)
    return pts @ rotation_2d(q[2]).T + q[:2]


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


# ---------------------------------------------------------------------------------- edges
@dataclass(frozen=True, eq=False)
class Edge:
    """Edge ``index`` of a CCW polygon: from ``start`` to ``end``, outward unit ``normal``."""

    index: int
    start: FloatArray
    end: FloatArray
    normal: FloatArray

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    @property
    def direction(self) -> FloatArray:
        """The unit vector from ``start`` to ``end``."""
        return (self.end - self.start) / self.length


def c_function_edge_vertex(edge: Edge | Any, vertex: Any) -> float:
    """The C-function ``C(e, v) = n_e . (v - s_e)`` of Fig. 1.

    The signed distance from the line of edge ``e`` to vertex ``v``, measured along the
    edge's outward normal: positive when ``v`` is outside, zero on the line. ``edge`` is an
    :class:`Edge` or a pair of points ``[start, end]`` of a CCW polygon (outward normal on
    the right of the direction of travel).

    >>> c_function_edge_vertex([[1, 0], [0, 0]], [0.5, 2.0])   # top edge of a CCW shape
    2.0
    >>> c_function_edge_vertex([[1, 0], [0, 0]], [0.5, -1.0])
    -1.0
    """
    if isinstance(edge, Edge):
        start, normal = edge.start, edge.normal
    else:
        seg = as_matrix(edge, "edge", rows=2, cols=2)
        d = seg[1] - seg[0]
        length = float(np.linalg.norm(d))
        if length == 0.0:
            raise GraspInputError("edge", "has zero length")
        start, normal = seg[0], np.array([d[1], -d[0]]) / length
    v = as_vector(vertex, "vertex", length=2)
    return float(np.dot(normal, v - start))


# ---------------------------------------------------------------------------------- polygon
@dataclass(frozen=True, eq=False)
class ConvexPolygon:
    """A strictly convex polygon in its body frame, vertices counter-clockwise.

    Clockwise input is reordered; fewer than 3 vertices, repeated or collinear vertices and
    non-convex or self-intersecting outlines raise :class:`GraspInputError` naming
    ``vertices``. ``center_of_mass`` defaults to the area centroid.

    >>> ConvexPolygon([[0, 0], [0, 1], [1, 0]]).vertices   # clockwise in, CCW out
    array([[0., 0.],
           [1., 0.],
           [0., 1.]])
    >>> ConvexPolygon([[0, 0], [1, 0], [0.2, 0.2], [0, 1]])
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: vertices: not convex (turns the wrong way at vertex 2)
    """

    vertices: FloatArray
    center_of_mass: FloatArray | None = None

    def __post_init__(self) -> None:
        v = as_matrix(self.vertices, "vertices", cols=2)
        n = v.shape[0]
        if n < 3:
            raise GraspInputError("vertices", f"a polygon needs at least 3 vertices, got {n}")
        scale = float(np.abs(v - v.mean(axis=0)).max())
        if scale == 0.0:
            raise GraspInputError("vertices", "all vertices coincide")
        edges = np.roll(v, -1, axis=0) - v
        if np.any(np.linalg.norm(edges, axis=1) <= _CONVEXITY_RTOL * scale):
            i = int(np.argmin(np.linalg.norm(edges, axis=1)))
            raise GraspInputError("vertices", f"vertices {i} and {(i + 1) % n} coincide")
        area2 = float(np.sum(_cross(v, np.roll(v, -1, axis=0))))
        if area2 < 0.0:
            v = np.roll(v[::-1], 1, axis=0)  # keep vertex 0 first
            edges = np.roll(v, -1, axis=0) - v
        turns = _cross(np.roll(edges, 1, axis=0), edges)  # turn at vertex i
        eps = _CONVEXITY_RTOL * scale * scale
        for i in range(n):
            if abs(turns[i]) <= eps:
                raise GraspInputError("vertices", f"degenerate: collinear edges at vertex {i}")
            if turns[i] < 0.0:
                raise GraspInputError("vertices", f"not convex (turns the wrong way at vertex {i})")
        dots = np.einsum("ij,ij->i", np.roll(edges, 1, axis=0), edges)
        total_turning = float(np.sum(np.arctan2(turns, dots)))
        if abs(total_turning - 2.0 * math.pi) > GEOMETRY_TOLERANCES.winding:
            raise GraspInputError("vertices", "self-intersecting outline (winds more than once)")
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        if self.center_of_mass is None:
            com = self.centroid
        else:
            com = as_vector(self.center_of_mass, "center_of_mass", length=2)
        com.setflags(write=False)
        object.__setattr__(self, "center_of_mass", com)

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def area(self) -> float:
        """Area by the shoelace formula ``1/2 sum p_i x p_{i+1}``."""
        v = self.vertices
        return float(0.5 * np.sum(_cross(v, np.roll(v, -1, axis=0))))

    @property
    def centroid(self) -> FloatArray:
        """Area centroid ``sum (p_i + p_{i+1}) (p_i x p_{i+1}) / (6 A)``."""
        v = self.vertices
        w = np.roll(v, -1, axis=0)
        cr = _cross(v, w)
        return np.sum((v + w) * cr[:, None], axis=0) / (3.0 * np.sum(cr))

    @property
    def normals(self) -> FloatArray:
        """Outward unit normals of the edges (row i for edge i)."""
        d = np.roll(self.vertices, -1, axis=0) - self.vertices
        n = np.column_stack([d[:, 1], -d[:, 0]])
        return n / np.linalg.norm(n, axis=1)[:, None]

    @property
    def edges(self) -> tuple[Edge, ...]:
        """The edges in the body frame, with outward normals."""
        v = self.vertices
        nrm = self.normals
        return tuple(
            Edge(i, v[i].copy(), v[(i + 1) % len(v)].copy(), nrm[i].copy()) for i in range(len(v))
        )

    def transformed(self, pose: Any) -> ConvexPolygon:
        """The polygon in world coordinates at ``pose`` (same vertex and edge numbering).

        >>> ConvexPolygon([[0, 0], [1, 0], [0, 1]]).transformed((1, 0, 0)).vertices
        array([[1., 0.],
               [2., 0.],
               [1., 1.]])
        """
        assert self.center_of_mass is not None
        return ConvexPolygon(
            transform_points(self.vertices, pose),
            center_of_mass=transform_points(self.center_of_mass[None, :], pose)[0],
        )

    def world_vertices(self, pose: Any) -> FloatArray:
        """The vertices in world coordinates at ``pose``."""
        return transform_points(self.vertices, pose)

    def c_functions(self, point: Any) -> FloatArray:
        """``C(e_i, point)`` for every edge i (body frame): all <= 0 inside."""
        p = as_vector(point, "point", length=2)
        return np.einsum("ij,ij->i", self.normals, p - self.vertices)

    def contains(self, point: Any, tol: float = 0.0) -> bool:
        """Whether ``point`` (body frame) is inside or within ``tol`` of the polygon.

        >>> ConvexPolygon([[0, 0], [1, 0], [0, 1]]).contains([0.2, 0.2])
        True
        """
        return bool(np.max(self.c_functions(point)) <= tol)


# ---------------------------------------------------------------------------------- Fig. 1
@dataclass(frozen=True)
class EdgeVertexCFunctions:
    """The five C-functions of Fig. 1 for edge ``e`` of polygon a and vertex ``v`` of b.

    ``distance = C(e, v)``; ``previous_edge = C(e_prev, v)`` and ``next_edge = C(e_next, v)``
    (both <= 0 when ``v`` lies between the ends of ``e``); ``leaving_edge_start =
    C(b's edge leaving v, start of e)`` and ``entering_edge_end = C(b's edge entering v, end
    of e)`` (both >= 0 when the polygons do not interpenetrate).
    """

    distance: float
    previous_edge: float
    next_edge: float
    leaving_edge_start: float
    entering_edge_end: float

    def in_contact(self, tol: float = DEFAULT_CONTACT_TOLERANCE) -> bool:
        """A valid edge-vertex contact: ``|f| <= tol`` and the four side conditions hold."""
        return abs(self.distance) <= tol and self.side_conditions(tol)

    def side_conditions(self, tol: float = DEFAULT_CONTACT_TOLERANCE) -> bool:
        """The four conditions other than ``f = 0`` (meaningless once ``f > 0``)."""
        return (
            self.previous_edge <= tol
            and self.next_edge <= tol
            and self.leaving_edge_start >= -tol
            and self.entering_edge_end >= -tol
        )

    def separated(self, tol: float = DEFAULT_CONTACT_TOLERANCE) -> bool:
        """The vertex has left the edge's line: ``f > tol``."""
        return self.distance > tol


def _ev_c_functions(a: ConvexPolygon, i: int, b: ConvexPolygon, m: int) -> EdgeVertexCFunctions:
    va, na = a.vertices, a.normals
    vb, nb = b.vertices, b.normals
    n_a, n_b = len(va), len(vb)
    v = vb[m]
    start, end = va[i], va[(i + 1) % n_a]

    def c(normal: FloatArray, origin: FloatArray, point: FloatArray) -> float:
        return float(np.dot(normal, point - origin))

    return EdgeVertexCFunctions(
        distance=c(na[i], start, v),
        previous_edge=c(na[(i - 1) % n_a], va[(i - 1) % n_a], v),
        next_edge=c(na[(i + 1) % n_a], end, v),
        leaving_edge_start=c(nb[m], v, start),
        entering_edge_end=c(nb[(m - 1) % n_b], vb[(m - 1) % n_b], end),
    )


def edge_vertex_c_functions(
    a: ConvexPolygon, pose_a: Any, edge: int, b: ConvexPolygon, pose_b: Any, vertex: int
) -> EdgeVertexCFunctions:
    """The five C-functions of Fig. 1 for edge ``edge`` of ``a`` and vertex ``vertex`` of ``b``.

    >>> lower = ConvexPolygon([[-1, -1], [1, -1], [1, 0], [-1, 0]])
    >>> upper = ConvexPolygon([[0, 0], [1, 1], [-1, 1]])
    >>> cf = edge_vertex_c_functions(lower, (0, 0, 0), 2, upper, (0, 0, 0), 0)
    >>> cf.distance, cf.previous_edge, cf.next_edge, cf.in_contact()
    (0.0, -1.0, -1.0, True)
    """
    wa, wb = a.transformed(pose_a), b.transformed(pose_b)
    if not isinstance(edge, int | np.integer) or not 0 <= edge < wa.n_vertices:
        raise GraspInputError("edge", f"must be an edge index 0..{wa.n_vertices - 1}")
    if not isinstance(vertex, int | np.integer) or not 0 <= vertex < wb.n_vertices:
        raise GraspInputError("vertex", f"must be a vertex index 0..{wb.n_vertices - 1}")
    return _ev_c_functions(wa, int(edge), wb, int(vertex))


# ---------------------------------------------------------------------------------- contacts
def _check_tol(tol: Any) -> float:
    return as_positive_number(tol, "tol")


def _closest_on_boundary(
    poly: ConvexPolygon, p: FloatArray
) -> tuple[float, int, float, FloatArray]:
    """(signed distance, nearest edge, its clamped parameter t, closest boundary point)."""
    v = poly.vertices
    d = np.roll(v, -1, axis=0) - v
    t = np.einsum("ij,ij->i", p - v, d) / np.einsum("ij,ij->i", d, d)
    t = np.clip(t, 0.0, 1.0)
    q = v + t[:, None] * d
    dist = np.linalg.norm(q - p, axis=1)
    c = np.einsum("ij,ij->i", poly.normals, p - v)
    if np.max(c) > 0.0:  # outside
        k = int(np.argmin(dist))
        return float(dist[k]), k, float(t[k]), q[k]
    k = int(np.argmax(c))  # inside or on the boundary: the least-deep edge
    foot = p - c[k] * poly.normals[k]
    tk = float(np.dot(foot - v[k], d[k]) / np.dot(d[k], d[k]))
    return float(c[k]), k, tk, foot


def _vertex_cone(poly: ConvexPolygon, j: int) -> FloatArray:
    """Inward normals of the two edges at vertex j: they span the admissible normals."""
    nrm = poly.normals
    return np.array([-nrm[(j - 1) % poly.n_vertices], -nrm[j]])


def contact_with_point(
    polygon: ConvexPolygon, pose: Any, point: Any, tol: float = DEFAULT_CONTACT_TOLERANCE
) -> Contact | None:
    """The contact of a sharp (point) fingertip at ``point`` with ``polygon`` at ``pose``.

    ``None`` when the point is farther than ``tol`` from the polygon. On an edge the normal
    is the edge's inward normal; within ``tol`` of a vertex the contact is the paper's
    ambiguous vertex-point case: ``kind="vertex"``, ``ambiguous=True``, ``normal=None`` and
    ``normal_cone`` holds the inward normals of the two adjacent edges (every admissible
    normal is a non-negative combination of them).

    >>> sq = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> contact_with_point(sq, (0, 0, 0), [1.0, 0.5]).normal
    array([-1.,  0.])
    >>> c = contact_with_point(sq, (0, 0, 0), [1.0, 1.0])
    >>> c.kind, c.ambiguous, c.normal, c.normal_cone
    ('vertex', True, None, array([[-1.,  0.],
           [ 0., -1.]]))
    """
    tol = _check_tol(tol)
    world = polygon.transformed(pose)
    p = as_vector(point, "point", length=2)
    sd, k, _t, q = _closest_on_boundary(world, p)
    if sd > tol:
        return None
    vdist = np.linalg.norm(world.vertices - p, axis=1)
    j = int(np.argmin(vdist))
    if vdist[j] <= tol:
        return Contact(world.vertices[j].copy(), None, "vertex", j, sd, ambiguous=True,
                       normal_cone=_vertex_cone(world, j), tolerance=tol)
    return Contact(q.copy(), -world.normals[k], "edge", k, sd, tolerance=tol)


def contact_with_disk(
    polygon: ConvexPolygon,
    pose: Any,
    center: Any,
    radius: float,
    tol: float = DEFAULT_CONTACT_TOLERANCE,
) -> Contact | None:
    """The contact of a disk fingertip (``center``, ``radius``) with ``polygon`` at ``pose``.

    ``gap`` is the distance from the disk to the polygon (negative: overlap); ``None`` when
    it exceeds ``tol``. The contact point is the polygon's boundary point nearest the centre
    and the inward normal points from the centre to it: on an edge it is the edge's inward
    normal, at a vertex (``kind="vertex"``) it is the centre-to-vertex direction, which is
    unambiguous for a round fingertip.

    >>> sq = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> c = contact_with_disk(sq, (0, 0, 0), [1.3, 1.4], 0.5)
    >>> c.kind, c.feature, c.normal, abs(c.gap) < 1e-12
    ('vertex', 2, array([-0.6, -0.8]), True)
    """
    tol = _check_tol(tol)
    r = as_positive_number(radius, "radius")
    world = polygon.transformed(pose)
    c = as_vector(center, "center", length=2)
    sd, k, t, q = _closest_on_boundary(world, c)
    gap = sd - r
    if gap > tol:
        return None
    if sd > 0.0:
        normal = (q - c) / np.linalg.norm(q - c)
        if t <= 0.0 or t >= 1.0:
            j = k if t <= 0.0 else (k + 1) % world.n_vertices
            return Contact(world.vertices[j].copy(), normal, "vertex", j, gap, tolerance=tol)
        return Contact(q.copy(), normal, "edge", k, gap, tolerance=tol)
    return Contact(q.copy(), -world.normals[k], "edge", k, gap, tolerance=tol)


def _arc(first: FloatArray, second: FloatArray) -> tuple[float, float]:
    """The CCW arc from ``first`` to ``second`` as (start angle, width < pi)."""
    a0 = math.atan2(first[1], first[0])
    w = (math.atan2(second[1], second[0]) - a0) % (2.0 * math.pi)
    return a0, w


def _intersect_cones(c1: FloatArray, c2: FloatArray) -> FloatArray:
    """Intersection of two planar cones (rows: first and last ray CCW); (0, 2) if empty."""
    a0, wa = _arc(c1[0], c1[1])
    b0, wb = _arc(c2[0], c2[1])
    two_pi = 2.0 * math.pi
    d = (b0 - a0) % two_pi
    slack = GEOMETRY_TOLERANCES.angle
    if d <= wa + slack:
        lo, hi = d, min(wa, d + wb)
    elif d + wb >= two_pi - slack:
        lo, hi = 0.0, min(wa, d + wb - two_pi)
    else:
        return np.zeros((0, 2))
    hi = max(hi, lo)
    return np.array(
        [[math.cos(a0 + lo), math.sin(a0 + lo)], [math.cos(a0 + hi), math.sin(a0 + hi)]]
    )


def polygon_polygon_contacts(
    a: ConvexPolygon,
    pose_a: Any,
    b: ConvexPolygon,
    pose_b: Any,
    tol: float = DEFAULT_CONTACT_TOLERANCE,
) -> tuple[Contact, ...]:
    """Contacts between convex polygons ``a`` (the object) and ``b``; normals point into ``a``.

    * edge-edge (antiparallel edges within ``tol`` of each other, overlapping by more than
      ``tol``): the two ends of the overlap, ``kind="edge"``, ``other_kind="edge"``;
    * vertex-vertex (vertices within ``tol``): ``ambiguous=True`` with ``normal_cone`` the
      normals admissible for both polygons (inward for ``a``, outward for ``b``), an empty
      (0, 2) array when there is none (the corners interlock);
    * edge of ``a`` - vertex of ``b``: the five C-functions of Fig. 1 hold within ``tol``
      (``kind="edge"``, normal the edge's inward normal, point on ``a``'s edge);
    * vertex of ``a`` - edge of ``b``: likewise (``kind="vertex"``, normal ``b``'s outward
      edge normal, point ``a``'s vertex);
    * a vertex deeper than ``tol`` inside the other polygon: a penetrating contact with the
      least-deep edge (``Contact.penetrating`` is true).

    >>> box = ConvexPolygon([[-1, 0], [1, 0], [1, 1], [-1, 1]])
    >>> floor = ConvexPolygon([[-3, -1], [3, -1], [3, 0], [-3, 0]])
    >>> [(c.kind, c.point.tolist(), c.normal.tolist())
    ...  for c in polygon_polygon_contacts(box, (0, 0, 0), floor, (0, 0, 0))]
    [('edge', [1.0, 0.0], [0.0, 1.0]), ('edge', [-1.0, 0.0], [0.0, 1.0])]
    """
    tol = _check_tol(tol)
    wa, wb = a.transformed(pose_a), b.transformed(pose_b)
    va, na, vb, nb = wa.vertices, wa.normals, wb.vertices, wb.normals
    n_a, n_b = len(va), len(vb)
    contacts: list[Contact] = []
    used_a: set[int] = set()
    used_b: set[int] = set()

    # edge-edge
    for i in range(n_a):
        s, e = va[i], va[(i + 1) % n_a]
        length = float(np.linalg.norm(e - s))
        u = (e - s) / length
        for j in range(n_b):
            if np.dot(na[i], nb[j]) >= 0.0:
                continue
            sb, eb = vb[j], vb[(j + 1) % n_b]
            cs, ce = float(np.dot(na[i], sb - s)), float(np.dot(na[i], eb - s))
            if abs(cs) > tol or abs(ce) > tol:
                continue
            ts, te = float(np.dot(sb - s, u)), float(np.dot(eb - s, u))
            lo, hi = max(0.0, min(ts, te)), min(length, max(ts, te))
            if hi - lo <= tol:
                continue
            # the two ends of the overlap; the gap there interpolates C(e_a, .) along b's edge
            for t_end in (hi, lo):
                gap = cs + (ce - cs) * (t_end - ts) / (te - ts)
                contacts.append(Contact(s + t_end * u, -na[i], "edge", i, float(gap),
                                        other_kind="edge", other_feature=j, tolerance=tol))
            ub = (eb - sb) / float(np.linalg.norm(eb - sb))
            length_b = float(np.linalg.norm(eb - sb))
            for k in (i, (i + 1) % n_a):
                if -tol <= float(np.dot(va[k] - sb, ub)) <= length_b + tol:
                    used_a.add(k)
            for k in (j, (j + 1) % n_b):
                if -tol <= float(np.dot(vb[k] - s, u)) <= length + tol:
                    used_b.add(k)

    # vertex-vertex
    vv_a: set[int] = set()
    vv_b: set[int] = set()
    for k in range(n_a):
        if k in used_a:
            continue
        for m in range(n_b):
            if m in used_b or np.linalg.norm(va[k] - vb[m]) > tol:
                continue
            cone = _intersect_cones(
                np.array([-na[(k - 1) % n_a], -na[k]]), np.array([nb[(m - 1) % n_b], nb[m]])
            )
            contacts.append(Contact(va[k].copy(), None, "vertex", k,
                                    float(np.linalg.norm(va[k] - vb[m])), ambiguous=True,
                                    normal_cone=cone, other_kind="vertex", other_feature=m,
                                    tolerance=tol))
            vv_a.add(k)
            vv_b.add(m)
    used_a |= vv_a
    used_b |= vv_b

    touched_a: set[int] = set()
    touched_b: set[int] = set()
    # edge of a - vertex of b
    for m in range(n_b):
        if m in used_b:
            continue
        for i in range(n_a):
            cf = _ev_c_functions(wa, i, wb, m)
            if cf.in_contact(tol):
                point = vb[m] - cf.distance * na[i]
                contacts.append(Contact(point, -na[i], "edge", i, cf.distance, other_kind="vertex",
                                        other_feature=m, tolerance=tol))
                touched_b.add(m)
    # vertex of a - edge of b
    for k in range(n_a):
        if k in used_a:
            continue
        for j in range(n_b):
            cf = _ev_c_functions(wb, j, wa, k)
            if cf.in_contact(tol):
                contacts.append(Contact(va[k].copy(), nb[j].copy(), "vertex", k, cf.distance,
                                        other_kind="edge", other_feature=j, tolerance=tol))
                touched_a.add(k)

    # penetration deeper than tol
    for m in range(n_b):
        if m in used_b or m in touched_b:
            continue
        c = np.einsum("ij,ij->i", na, vb[m] - va)
        i = int(np.argmax(c))
        if c[i] < -tol:
            contacts.append(Contact(vb[m] - c[i] * na[i], -na[i], "edge", i, float(c[i]),
                                    other_kind="vertex", other_feature=m, tolerance=tol))
    for k in range(n_a):
        if k in used_a or k in touched_a:
            continue
        c = np.einsum("ij,ij->i", nb, va[k] - vb)
        j = int(np.argmax(c))
        if c[j] < -tol:
            contacts.append(Contact(va[k].copy(), nb[j].copy(), "vertex", k, float(c[j]),
                                    other_kind="edge", other_feature=j, tolerance=tol))
    return tuple(contacts)


# ---------------------------------------------------------------------------------- random
def random_convex_polygon(
    rng: np.random.Generator,
    n_vertices: int,
    radius: float = 1.0,
    jitter: float = 0.2,
    max_draws: int = 100,
) -> ConvexPolygon:
    """A random convex polygon around the origin (the simulation study's draw).

    The draw: ``n_vertices`` angles uniform on [0, 2 pi), sorted; radii
    ``radius * (1 - jitter * U)`` with U uniform on [0, 1); the convex hull of the points
    (scipy ``ConvexHull``) ensures convexity. Jitter can push a point inside the hull; the
    draw is then repeated, up to ``max_draws`` times, and the hull with the most vertices
    is returned (so the result has ``n_vertices`` vertices unless every draw lost one).

    >>> p = random_convex_polygon(np.random.default_rng(0), 6, radius=2.0)
    >>> p.n_vertices, bool(np.all(np.linalg.norm(p.vertices, axis=1) <= 2.0))
    (6, True)
    """
    from scipy.spatial import ConvexHull, QhullError

    if not isinstance(n_vertices, int | np.integer) or n_vertices < 3:
        raise GraspInputError("n_vertices", f"must be an integer >= 3, got {n_vertices!r}")
    r = as_positive_number(radius, "radius")
    if not isinstance(jitter, int | float) or not 0.0 <= jitter < 1.0:
        raise GraspInputError("jitter", f"must be a number in [0, 1), got {jitter!r}")
    best: FloatArray | None = None
    for _ in range(max(1, int(max_draws))):
        angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, size=int(n_vertices)))
        radii = r * (1.0 - jitter * rng.uniform(0.0, 1.0, size=int(n_vertices)))
        pts = np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
        try:
            hull = ConvexHull(pts)
        except QhullError:  # a degenerate draw: draw again
            continue
        candidate = pts[hull.vertices]
        try:
            ConvexPolygon(candidate)
        except GraspInputError:
            continue
        if best is None or len(candidate) > len(best):
            best = candidate
        if len(best) == n_vertices:
            break
    if best is None:
        raise GraspInputError("n_vertices", "could not draw a non-degenerate polygon")
    return ConvexPolygon(best)
