"""Spatial convex polyhedra and the contact of a point fingertip with one.

A :class:`ConvexPolyhedron` is the convex hull of its vertices (scipy ``ConvexHull``),
or the intersection of half-spaces ``A x <= b`` (:meth:`ConvexPolyhedron.from_halfspaces`).
Coplanar hull facets are merged, so a cube has 6 faces, 12 edges and 8 vertices.

The spatial C-function of face f and a point x is ``C_f(x) = n_f . x - b_f`` (outward unit
normal ``n_f``): positive outside, zero on the face's plane, all <= 0 inside.

A pose is ``None`` (identity) or a 4 x 4 homogeneous transform ``[[R, t], [0, 1]]``: a body
point ``x`` is at ``R x + t`` in the world.

>>> cube = ConvexPolyhedron(np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]))
>>> cube.n_faces, len(cube.edges), cube.n_vertices
(6, 12, 8)
>>> c = nearest_surface_contact(cube, None, [0.5, 0.5, 1.25])
>>> c.kind, c.point, c.normal, c.gap
('face', array([0.5, 0.5, 1. ]), array([ 0.,  0., -1.]), 0.25)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import GEOMETRY_TOLERANCES
from ..validation import GraspInputError, as_matrix, as_positive_number, as_vector
from .contact import DEFAULT_CONTACT_TOLERANCE, Contact

__all__ = ["ConvexPolyhedron", "as_pose_matrix", "nearest_surface_contact", "pose_matrix"]

FloatArray = NDArray[np.float64]

_PLANE_RTOL = GEOMETRY_TOLERANCES.plane  # facets whose planes agree to this (relative to the size) are merged


def pose_matrix(position: Any = (0.0, 0.0, 0.0), rotation: Any = None) -> FloatArray:
    """The 4 x 4 homogeneous transform ``[[R, t], [0, 1]]`` (``R`` defaults to the identity).

    >>> pose_matrix([1, 2, 3])[:3, 3]
    array([1., 2., 3.])
    """
    t = as_vector(position, "pose.position", length=3)
    r = np.eye(3) if rotation is None else as_matrix(rotation, "pose.rotation", 3, 3)
    if not np.allclose(r.T @ r, np.eye(3), atol=GEOMETRY_TOLERANCES.rotation) or np.linalg.det(r) <= 0:
        raise GraspInputError("pose.rotation", "must be a rotation matrix (orthonormal, det +1)")
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = t
    return m


def as_pose_matrix(pose: Any) -> FloatArray:
    """A validated 4 x 4 pose (``None`` is the identity)."""
    if pose is None:
        return np.eye(4)
    m = as_matrix(pose, "pose", 4, 4)
    if not np.allclose(m[3], [0, 0, 0, 1]):
        raise GraspInputError("pose", "last row must be (0, 0, 0, 1)")
    return pose_matrix(m[:3, 3], m[:3, :3])


@dataclass(frozen=True, eq=False)
class ConvexPolyhedron:
    """The convex hull of ``vertices`` (points; interior ones are dropped).

    Derived: ``face_normals`` (outward unit), ``face_offsets`` (``n_f . x = b_f`` on face f),
    ``faces`` (vertex indices, counter-clockwise seen from outside), ``edges`` (pairs of
    vertex indices) and ``edge_faces`` (the two faces at each edge). Fewer than 4 points or
    coplanar points raise :class:`GraspInputError` naming ``vertices``.
    """

    vertices: FloatArray
    center_of_mass: FloatArray | None = None
    face_normals: FloatArray = field(init=False)
    face_offsets: FloatArray = field(init=False)
    faces: tuple[tuple[int, ...], ...] = field(init=False)
    edges: tuple[tuple[int, int], ...] = field(init=False)
    edge_faces: tuple[tuple[int, int], ...] = field(init=False)

    def __post_init__(self) -> None:
        from scipy.spatial import ConvexHull, QhullError

        pts = as_matrix(self.vertices, "vertices", cols=3)
        if pts.shape[0] < 4:
            raise GraspInputError("vertices", f"a polyhedron needs at least 4 points, got {pts.shape[0]}")
        try:
            hull = ConvexHull(pts)
        except QhullError:
            raise GraspInputError("vertices", "degenerate (all points coplanar or coincident)") from None
        v = pts[hull.vertices]
        hull = ConvexHull(v)
        scale = float(np.abs(v - v.mean(axis=0)).max())
        eq = hull.equations  # n . x + d <= 0 inside
        normals: list[FloatArray] = []
        offsets: list[float] = []
        for row in eq:
            n, b = row[:3] / np.linalg.norm(row[:3]), -row[3] / np.linalg.norm(row[:3])
            if not any(np.allclose(n, m, atol=_PLANE_RTOL) and abs(b - c) <= _PLANE_RTOL * scale
                       for m, c in zip(normals, offsets, strict=True)):
                normals.append(n)
                offsets.append(float(b))
        nrm = np.array(normals)
        off = np.array(offsets)
        faces: list[tuple[int, ...]] = []
        for n, b in zip(nrm, off, strict=True):
            on = np.flatnonzero(np.abs(v @ n - b) <= GEOMETRY_TOLERANCES.on_facet * scale)
            center = v[on].mean(axis=0)
            e1 = v[on[0]] - center
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(n, e1)
            rel = v[on] - center
            order = np.argsort(np.arctan2(rel @ e2, rel @ e1))
            faces.append(tuple(int(i) for i in on[order]))
        edge_map: dict[tuple[int, int], list[int]] = {}
        for f, face in enumerate(faces):
            for a, b2 in zip(face, face[1:] + face[:1], strict=True):
                edge_map.setdefault((min(a, b2), max(a, b2)), []).append(f)
        edges = tuple(sorted(edge_map))
        for name, value in (("face_normals", nrm), ("face_offsets", off)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", tuple(faces))
        object.__setattr__(self, "edges", edges)
        object.__setattr__(self, "edge_faces", tuple(tuple(edge_map[e][:2]) for e in edges))
        com = v.mean(axis=0) if self.center_of_mass is None else as_vector(
            self.center_of_mass, "center_of_mass", length=3
        )
        object.__setattr__(self, "center_of_mass", com)

    @classmethod
    def from_vertices(cls, points: Any, center_of_mass: Any = None) -> ConvexPolyhedron:
        """The convex hull of ``points``."""
        return cls(points, center_of_mass)

    @classmethod
    def from_halfspaces(cls, a: Any, b: Any, center_of_mass: Any = None) -> ConvexPolyhedron:
        """The bounded polyhedron ``{x : A x <= b}`` (scipy ``HalfspaceIntersection``).

        The interior point is the Chebyshev centre (an LP); an empty, flat or unbounded set
        raises :class:`GraspInputError` naming ``halfspaces``.

        >>> box = ConvexPolyhedron.from_halfspaces(np.vstack([np.eye(3), -np.eye(3)]), np.ones(6))
        >>> box.n_vertices, box.n_faces
        (8, 6)
        """
        from scipy.optimize import linprog
        from scipy.spatial import HalfspaceIntersection, QhullError

        am = as_matrix(a, "halfspaces.A", cols=3)
        bv = as_vector(b, "halfspaces.b", length=am.shape[0])
        norms = np.linalg.norm(am, axis=1)
        if np.any(norms == 0.0):
            raise GraspInputError("halfspaces.A", "has a zero row")
        # Chebyshev centre: max r s.t. A x + r |a_i| <= b
        res = linprog(
            [0, 0, 0, -1], A_ub=np.column_stack([am, norms]), b_ub=bv,
            bounds=[(None, None)] * 3 + [(0, None)], method="highs",
        )
        if res.status == 3:
            raise GraspInputError("halfspaces", "the set is unbounded")
        if res.status != 0 or res.x[3] <= GEOMETRY_TOLERANCES.interior:
            raise GraspInputError("halfspaces", "the set is empty or flat (no interior)")
        for axis in np.vstack([np.eye(3), -np.eye(3)]):
            r = linprog(-axis, A_ub=am, b_ub=bv, bounds=[(None, None)] * 3, method="highs")
            if r.status == 3:
                raise GraspInputError("halfspaces", "the set is unbounded")
        try:
            hs = HalfspaceIntersection(np.column_stack([am, -bv]), res.x[:3])
        except QhullError as exc:
            raise GraspInputError("halfspaces", f"qhull failed ({exc})") from None
        return cls(hs.intersections, center_of_mass)

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def n_faces(self) -> int:
        return int(self.face_normals.shape[0])

    def c_functions(self, point: Any) -> FloatArray:
        """``C_f(x) = n_f . x - b_f`` for every face (body frame): all <= 0 inside."""
        x = as_vector(point, "point", length=3)
        return self.face_normals @ x - self.face_offsets

    def contains(self, point: Any, tol: float = 0.0) -> bool:
        """Whether the body-frame ``point`` is inside or within ``tol`` of the polyhedron."""
        return bool(np.max(self.c_functions(point)) <= tol)


def _closest_on_segment(x: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    d = b - a
    t = float(np.clip(np.dot(x - a, d) / np.dot(d, d), 0.0, 1.0))
    return a + t * d


def _closest_on_face(poly: ConvexPolyhedron, f: int, x: FloatArray) -> FloatArray:
    n = poly.face_normals[f]
    y = x - (np.dot(n, x) - poly.face_offsets[f]) * n
    idx = poly.faces[f]
    v = poly.vertices
    inside = all(
        np.dot(np.cross(v[b] - v[a], y - v[a]), n) >= 0.0
        for a, b in zip(idx, idx[1:] + idx[:1], strict=True)
    )
    if inside:
        return y
    cands = [_closest_on_segment(x, v[a], v[b]) for a, b in zip(idx, idx[1:] + idx[:1], strict=True)]
    return min(cands, key=lambda q: float(np.linalg.norm(q - x)))


def nearest_surface_contact(
    poly: ConvexPolyhedron,
    pose: Any,
    fingertip_point: Any,
    tol: float = DEFAULT_CONTACT_TOLERANCE,
) -> Contact:
    """The surface point of ``poly`` at ``pose`` nearest a point fingertip, with inward normal.

    ``gap`` is the signed distance of the fingertip (negative inside). The feature is the
    face, edge (index into ``poly.edges``) or vertex holding the nearest point:

    * a face: the normal is the face's inward normal;
    * an edge or vertex with the fingertip farther than ``tol``: the normal is the direction
      from the fingertip to the surface point (the only direction it can push along);
    * the fingertip within ``tol`` of an edge or vertex (every face with ``C_f >= -tol`` at
      the fingertip counts): ambiguous, ``normal=None``, ``normal_cone`` the inward normals
      of those faces;
    * deeper inside than ``tol``: the least-deep face, flagged ``penetrating``.

    Point and normal are returned in world coordinates.

    >>> cube = ConvexPolyhedron.from_halfspaces(np.vstack([np.eye(3), -np.eye(3)]), np.ones(6))
    >>> c = nearest_surface_contact(cube, None, [1.0, 1.0, 0.0])
    >>> c.kind, c.ambiguous, c.normal_cone.shape
    ('edge', True, (2, 3))
    """
    tol = as_positive_number(tol, "tol")
    if not isinstance(poly, ConvexPolyhedron):
        raise GraspInputError("poly", "expected a quasigrasp.geometry.ConvexPolyhedron")
    m = as_pose_matrix(pose)
    r, t = m[:3, :3], m[:3, 3]
    x = r.T @ (as_vector(fingertip_point, "fingertip_point", length=3) - t)
    c = poly.c_functions(x)
    nrm = poly.face_normals
    if np.max(c) > 0.0:
        cands = [_closest_on_face(poly, int(f), x) for f in np.flatnonzero(c > 0.0)]
        q = min(cands, key=lambda p: float(np.linalg.norm(p - x)))
        gap = float(np.linalg.norm(q - x))
    else:
        f = int(np.argmax(c))
        q = x - c[f] * nrm[f]
        gap = float(c[f])

    if gap > tol:  # clear of the surface: the feature holding q
        scale = float(np.abs(poly.vertices).max()) + 1.0
        active = np.flatnonzero(poly.c_functions(q) >= -GEOMETRY_TOLERANCES.coincident * scale)
    else:
        active = np.flatnonzero(c >= -tol)
    if active.size == 0:  # deep inside
        active = np.array([int(np.argmax(c))])

    def to_world(p: FloatArray) -> FloatArray:
        return r @ p + t

    if active.size == 1:
        f = int(active[0])
        return Contact(to_world(q), -(r @ nrm[f]), "face", f, gap, tolerance=tol)
    kind = "edge" if active.size == 2 else "vertex"
    if kind == "edge":
        pair = tuple(sorted(int(a) for a in active))
        feature = next(
            (i for i, fs in enumerate(poly.edge_faces) if tuple(sorted(fs)) == pair), -1
        )
    else:
        feature = int(np.argmin(np.linalg.norm(poly.vertices - q, axis=1)))
    if gap > tol:
        return Contact(to_world(q), r @ ((q - x) / gap), kind, feature, gap, tolerance=tol)
    cone = -(nrm[active] @ r.T)
    return Contact(to_world(q), None, kind, feature, gap, ambiguous=True, normal_cone=cone,
                   tolerance=tol)
