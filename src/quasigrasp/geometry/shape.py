"""The grasped object's shape: a convex polygon, a convex polyhedron or a triangle mesh.

A :class:`GraspObject` is what a grasp file's ``object`` section describes
(:mod:`quasigrasp.files.object_section`), in the grasp's frame (no pose: the vertices are where
the object is). It answers what a grasp built around it needs:

* the contact of a fingertip (a point, or a disk / sphere of some radius) with it, by the
  geometry functions of this package (:func:`~quasigrasp.geometry.polygon.contact_with_point`,
  :func:`~quasigrasp.geometry.polygon.contact_with_disk`,
  :func:`~quasigrasp.geometry.polyhedron.nearest_surface_contact`,
  :func:`~quasigrasp.geometry.mesh.mesh_contact`): :meth:`GraspObject.fingertip_contact`;
* the signed distance of a point from its surface, and the contact there, to check that a
  contact given by point and normal lies on the object: :meth:`GraspObject.surface_contact`;
* its mass properties at uniform density (:meth:`GraspObject.mass_properties`): mass, centre
  of mass and rotational inertia about it (a number in the plane, a 3 x 3 matrix in space).

The uniform-density integrals: a polygon's area, centroid and polar moment by the shoelace
sums; a closed triangulated surface's volume, centroid and second moment by the signed
tetrahedra each triangle makes with an interior point (``det/6``, ``det/24 (a + b + c)``,
``det/120 (a a^T + b b^T + c c^T + s s^T)`` with ``s = a + b + c``).

>>> square = GraspObject(ConvexPolygon([[0, 0], [2, 0], [2, 2], [0, 2]]), density=3.0)
>>> m, com, inertia = square.mass_properties()
>>> m, com.tolist(), round(inertia, 12)          # 3 * 4, the centre, m (a^2 + b^2) / 12
(12.0, [1.0, 1.0], 8.0)
>>> square.fingertip_contact([1.0, -0.5], radius=0.5).normal
array([0., 1.])
>>> square.fingertip_contact([1.0, -0.6], radius=0.5) is None      # 0.1 away: no contact
True
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import GEOMETRY_TOLERANCES
from ..validation import GraspInputError, as_number, as_positive_number, as_vector
from .contact import Contact
from .polygon import ConvexPolygon, contact_with_disk, contact_with_point
from .polyhedron import ConvexPolyhedron, nearest_surface_contact

__all__ = ["GraspObject", "polygon_mass_properties", "surface_mass_properties"]

FloatArray = NDArray[np.float64]

_NO_POSE = (0.0, 0.0, 0.0)
#: a mesh edge between triangles meeting at more than this angle (radians) is drawn
_SHARP_EDGE = 0.01


def polygon_mass_properties(polygon: ConvexPolygon) -> tuple[float, FloatArray, float]:
    """``(area, centroid, J)`` of a polygon of unit density: J is the polar moment about the centroid.

    >>> a, c, j = polygon_mass_properties(ConvexPolygon([[0, 0], [3, 0], [3, 1], [0, 1]]))
    >>> a, c.tolist(), round(j, 12)               # A (a^2 + b^2) / 12
    (3.0, [1.5, 0.5], 2.5)
    """
    v = np.asarray(polygon.vertices, float)
    o = v.mean(axis=0)  # sums about a point inside keep the cancellation small
    p = v - o
    q = np.roll(p, -1, axis=0)
    cr = p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]
    area = 0.5 * float(np.sum(cr))
    first = np.sum((p + q) * cr[:, None], axis=0) / 6.0
    c = first / area
    terms = p[:, 0] ** 2 + p[:, 0] * q[:, 0] + q[:, 0] ** 2 + p[:, 1] ** 2 + p[:, 1] * q[:, 1] + q[:, 1] ** 2
    j_o = float(np.sum(cr * terms)) / 12.0
    return area, c + o, j_o - area * float(c @ c)


def surface_mass_properties(triangles: Any) -> tuple[float, FloatArray, FloatArray]:
    """``(volume, centroid, inertia)`` of the solid bounded by closed, outward-oriented
    ``triangles`` (n x 3 x 3) at unit density; the inertia tensor is about the centroid.

    An inward-oriented surface (negative volume) is taken as the same solid.

    >>> import itertools
    >>> box = ConvexPolyhedron([p for p in itertools.product((0, 2), (0, 1), (0, 1))])
    >>> v, c, i = surface_mass_properties(_face_triangles(box))
    >>> round(v, 12), c.round(12).tolist(), np.diag(i).round(12).tolist()   # V (b^2 + c^2) / 12, ...
    (2.0, [1.0, 0.5, 0.5], [0.333333333333, 0.833333333333, 0.833333333333])
    """
    t = np.asarray(triangles, float).reshape(-1, 3, 3)
    o = t.reshape(-1, 3).mean(axis=0)
    a, b, c = t[:, 0] - o, t[:, 1] - o, t[:, 2] - o
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    volume = float(np.sum(det)) / 6.0
    if volume == 0.0:
        raise GraspInputError("object", "encloses no volume")
    s = a + b + c
    first = np.sum(det[:, None] * s, axis=0) / 24.0
    outer = (np.einsum("i,ij,ik->jk", det, a, a) + np.einsum("i,ij,ik->jk", det, b, b)
             + np.einsum("i,ij,ik->jk", det, c, c) + np.einsum("i,ij,ik->jk", det, s, s)) / 120.0
    if volume < 0.0:  # inward normals: the same solid
        volume, first, outer = -volume, -first, -outer
    centroid = first / volume
    second = outer - volume * np.outer(centroid, centroid)  # about the centroid
    inertia = np.trace(second) * np.eye(3) - second
    return volume, centroid + o, 0.5 * (inertia + inertia.T) + 0.0


def _face_triangles(poly: ConvexPolyhedron) -> FloatArray:
    """The faces of a polyhedron as a fan of triangles each (outward, counter-clockwise)."""
    v = np.asarray(poly.vertices, float)
    tris = [(v[f[0]], v[f[k]], v[f[k + 1]]) for f in poly.faces for k in range(1, len(f) - 1)]
    return np.array(tris, float)


def _segment_distance(p: FloatArray, v: FloatArray) -> float:
    """Distance from ``p`` to the closed polygon boundary through the rows ``v``."""
    w = np.roll(v, -1, axis=0)
    d = w - v
    t = np.clip(np.einsum("ij,ij->i", p - v, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
    return float(np.min(np.linalg.norm(v + t[:, None] * d - p, axis=1)))


@dataclass(frozen=True, eq=False)
class GraspObject:
    """The object of a grasp: ``shape`` (a :class:`ConvexPolygon`, a :class:`ConvexPolyhedron`
    or a ``trimesh.Trimesh``) in the grasp's frame, its ``density`` (None: not given),
    the contact ``tolerance`` (a length; None: :meth:`default_tolerance`), for a mesh the file
    it was read from (``source`` as written, ``path`` resolved), and the ``fingertips`` that
    placed contacts on it: ``(contact number, centre, radius)`` each (for drawing them)."""

    shape: Any
    density: float | None = None
    tolerance: float | None = None
    source: str | None = None
    path: Path | None = None
    fingertips: tuple[tuple[int, FloatArray, float], ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.shape, ConvexPolygon | ConvexPolyhedron) and not _is_mesh(self.shape):
            raise GraspInputError("object", "expected a ConvexPolygon, a ConvexPolyhedron or a trimesh.Trimesh")
        if self.density is not None:
            object.__setattr__(self, "density", as_positive_number(self.density, "object.density"))
        if self.tolerance is not None:
            object.__setattr__(self, "tolerance", as_positive_number(self.tolerance, "object.tolerance"))

    # ------------------------------------------------------------------ what it is
    @property
    def kind(self) -> str:
        """"polygon", "polyhedron" or "mesh"."""
        if isinstance(self.shape, ConvexPolygon):
            return "polygon"
        return "polyhedron" if isinstance(self.shape, ConvexPolyhedron) else "mesh"

    @property
    def dimension(self) -> int:
        return 2 if self.kind == "polygon" else 3

    @property
    def vertices(self) -> FloatArray:
        """The vertices (rows; counter-clockwise for a polygon)."""
        return np.asarray(self.shape.vertices, float)

    @property
    def size(self) -> float:
        """The diagonal of the bounding box (a length)."""
        v = self.vertices
        return float(np.linalg.norm(v.max(axis=0) - v.min(axis=0)))

    @property
    def triangles(self) -> FloatArray:
        """The surface as triangles (n x 3 x 3; spatial objects only)."""
        if self.kind == "polygon":
            raise GraspInputError("object", "a polygon has no triangles")
        if self.kind == "polyhedron":
            return _face_triangles(self.shape)
        return np.asarray(self.shape.triangles, float)

    @property
    def faces(self) -> tuple[FloatArray, ...]:
        """The faces to draw, each a polygon of vertex rows: a polyhedron's faces, a mesh's
        triangles (spatial objects only)."""
        if self.kind == "polyhedron":
            v = self.vertices
            return tuple(v[list(f)] for f in self.shape.faces)
        return tuple(self.triangles)

    @property
    def edges(self) -> FloatArray:
        """The edges to draw (n x 2 x d segments): a polygon's sides, a polyhedron's edges, a
        mesh's sharp edges (between triangles at an angle) and open borders."""
        v = self.vertices
        if self.kind == "polygon":
            return np.stack([v, np.roll(v, -1, axis=0)], axis=1)
        if self.kind == "polyhedron":
            return np.array([[v[a], v[b]] for a, b in self.shape.edges], float).reshape(-1, 2, 3)
        mesh = self.shape
        sharp = np.asarray(mesh.face_adjacency_edges)[np.asarray(mesh.face_adjacency_angles) > _SHARP_EDGE]
        border = np.zeros((0, 2), int)
        if not bool(getattr(mesh, "is_watertight", True)):
            unique, counts = np.unique(np.asarray(mesh.edges_sorted), axis=0, return_counts=True)
            border = unique[counts == 1]
        pairs = np.vstack([sharp.reshape(-1, 2), border.reshape(-1, 2)]).astype(int)
        return v[pairs].reshape(-1, 2, 3)

    def default_tolerance(self) -> float:
        """The contact tolerance when none is given: :attr:`GeometryTolerances.contact` times
        the object's size (at least 1); for a mesh whose coordinates are single precision (as
        STL stores them), at least the single-precision resolution of its coordinates."""
        tol = GEOMETRY_TOLERANCES.contact * max(1.0, self.size)
        if self.kind == "mesh":
            v = self.vertices
            if np.array_equal(v, v.astype(np.float32).astype(float)):
                tol = max(tol, float(np.finfo(np.float32).eps) * float(np.abs(v).max()))
        return tol

    @property
    def contact_tolerance(self) -> float:
        """The tolerance contacts are found and checked with."""
        return self.default_tolerance() if self.tolerance is None else float(self.tolerance)

    # ------------------------------------------------------------------ mass
    def unit_mass_properties(self) -> tuple[float, FloatArray, Any]:
        """``(area or volume, centroid, inertia about the centroid)`` at unit density."""
        if self.kind == "polygon":
            return polygon_mass_properties(self.shape)
        if self.kind == "mesh" and not bool(getattr(self.shape, "is_watertight", True)):
            raise GraspInputError("object.mesh", "is not closed (watertight): it bounds no volume, so its mass "
                                  "properties are unknown (give gravity.mass, center_of_mass and inertia)")
        return surface_mass_properties(self.triangles)

    def mass_properties(self, mass: float | None = None, center_of_mass: Any = None) -> tuple[float, FloatArray, Any]:
        """``(mass, centre of mass, inertia about it)`` of the object at uniform density.

        ``mass`` default ``density * volume`` (a density is then needed); ``center_of_mass``
        default the centroid: given, the uniform-density inertia is moved to it by the
        parallel-axis theorem.
        """
        volume, centroid, unit = self.unit_mass_properties()
        if mass is None:
            if self.density is None:
                raise GraspInputError("object.density", "is needed for the object's mass")
            m = self.density * volume
        else:
            m = as_positive_number(mass, "mass")
        com = centroid if center_of_mass is None else as_vector(center_of_mass, "center_of_mass", self.dimension)
        d = com - centroid
        if self.dimension == 2:
            return m, com, m / volume * float(unit) + m * float(d @ d)
        return m, com, m / volume * np.asarray(unit) + m * (float(d @ d) * np.eye(3) - np.outer(d, d))

    def contains(self, point: Any, tol: float | None = None) -> bool:
        """Whether ``point`` is inside the object or within ``tol`` (default the contact
        tolerance) of it; a mesh: by its signed distance."""
        p = as_vector(point, "point", length=self.dimension)
        t = self.contact_tolerance if tol is None else float(tol)
        if self.kind == "mesh":
            return self.signed_distance(p) <= t
        return bool(self.shape.contains(p, tol=t))

    # ------------------------------------------------------------------ contacts
    def signed_distance(self, point: Any) -> float:
        """The distance of ``point`` from the surface: positive outside, negative inside."""
        p = as_vector(point, "point", length=self.dimension)
        if self.kind == "polygon":
            c = self.shape.c_functions(p)
            return _segment_distance(p, self.vertices) if float(np.max(c)) > 0.0 else float(np.max(c))
        return float(self._nearest(p, self.contact_tolerance).gap)

    def _nearest(self, p: FloatArray, tol: float) -> Contact:
        if self.kind == "polyhedron":
            return nearest_surface_contact(self.shape, None, p, tol)
        from .mesh import mesh_contact

        return mesh_contact(self.shape, p, None, tol)

    def surface_contact(self, point: Any, tol: float | None = None) -> tuple[float, Contact | None]:
        """``(signed distance, contact)`` of ``point`` with the surface; the contact (its
        inward normal, or the cone of them at a vertex or edge) when ``|distance| <= tol``
        (default the contact tolerance), else None."""
        p = as_vector(point, "point", length=self.dimension)
        t = self.contact_tolerance if tol is None else as_positive_number(tol, "tol")
        if self.kind == "polygon":
            d = self.signed_distance(p)
            return d, (contact_with_point(self.shape, _NO_POSE, p, t) if abs(d) <= t else None)
        c = self._nearest(p, t)
        return float(c.gap), (c if abs(c.gap) <= t else None)

    def fingertip_contact(self, center: Any, radius: float = 0.0, tol: float | None = None) -> Contact | None:
        """The contact of a fingertip (a point, or a disk / sphere of ``radius`` about
        ``center``) with the object, None when they are farther apart than ``tol`` (default the
        contact tolerance): point on the surface, inward normal, ``gap`` the distance between
        fingertip and object (negative: they overlap, :attr:`Contact.penetrating` beyond
        ``tol``). A point fingertip on a vertex (or, in space, an edge) makes an ambiguous
        contact: ``normal=None`` and the ``normal_cone`` of the admissible normals.

        Planar: :func:`contact_with_point` / :func:`contact_with_disk`; spatial:
        :func:`nearest_surface_contact` / :func:`mesh_contact` of the centre, the gap less
        the radius.
        """
        x = as_vector(center, "center", length=self.dimension)
        r = as_number(radius, "radius")
        if r < 0.0:
            raise GraspInputError("radius", f"must be >= 0, got {r:g}")
        t = self.contact_tolerance if tol is None else as_positive_number(tol, "tol")
        if self.kind == "polygon":
            if r > 0.0:
                return contact_with_disk(self.shape, _NO_POSE, x, r, t)
            return contact_with_point(self.shape, _NO_POSE, x, t)
        c = self._nearest(x, t)
        if c.gap - r > t:
            return None
        if r == 0.0:
            return c
        return Contact(c.point, c.normal, c.kind, c.feature, c.gap - r, c.ambiguous, c.normal_cone, tolerance=t)


def _is_mesh(shape: Any) -> bool:
    return type(shape).__name__ == "Trimesh" and hasattr(shape, "triangles")
