"""Triangle meshes (via ``trimesh``): loading, boxes and the contact of a point fingertip.

``trimesh`` is an optional dependency (``pip install quasigrasp[geometry]``); it is imported
inside the functions, so :mod:`quasigrasp.geometry` imports without it.

The nearest surface point is found over every triangle with
``trimesh.triangles.closest_point`` (the vectorised kernel behind
``trimesh.proximity.closest_point``, which additionally needs the optional ``rtree``
package for its spatial index). That is linear in the number of triangles: fine for the
small object meshes of grasp analysis.

The triangles whose closest point to the fingertip is (to rounding) the nearest point tell
the feature: their distinct face normals are one (a face: also when the point lies on the
diagonal between two coplanar triangles), two (an edge) or more (a vertex). Poses are
``None`` or 4 x 4 homogeneous transforms, as in :mod:`quasigrasp.geometry.polyhedron`.

>>> box = box_mesh([2.0, 2.0, 2.0])
>>> c = mesh_contact(box, [0.2, 0.1, 3.0])
>>> c.kind, c.point, c.normal, c.gap
('face', array([0.2, 0.1, 1. ]), array([ 0.,  0., -1.]), 2.0)
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import GEOMETRY_TOLERANCES
from ..validation import GraspInputError, as_positive_number, as_vector
from .contact import DEFAULT_CONTACT_TOLERANCE, Contact
from .polyhedron import as_pose_matrix

__all__ = ["box_mesh", "load_mesh", "mesh_contact"]

FloatArray = NDArray[np.float64]

_SAME_NORMAL = GEOMETRY_TOLERANCES.same_normal  # face normals closer than this (1 - cos) are one plane


def _trimesh() -> Any:
    try:
        import trimesh
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "quasigrasp.geometry.mesh needs trimesh: pip install 'quasigrasp[geometry]'"
        ) from exc
    return trimesh


def load_mesh(path: str | Path) -> Any:
    """Load a triangle mesh (STL, OBJ, PLY, ...) as a ``trimesh.Trimesh``.

    A missing file, an unreadable one or one without triangles raises
    :class:`GraspInputError` naming ``path``.
    """
    trimesh = _trimesh()
    p = Path(path)
    if not p.is_file():
        raise GraspInputError("path", f"no such file: {p}")
    try:
        mesh = trimesh.load(str(p), force="mesh")
    except Exception as exc:  # trimesh raises many types for malformed files
        raise GraspInputError("path", f"cannot read a mesh from {p} ({exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise GraspInputError("path", f"{p} holds no triangles")
    return mesh


def box_mesh(extents: Any) -> Any:
    """An axis-aligned box centred on the origin (``trimesh.creation.box``), 12 triangles.

    >>> box_mesh([1, 2, 3]).bounds
    array([[-0.5, -1. , -1.5],
           [ 0.5,  1. ,  1.5]])
    """
    e = as_vector(extents, "extents", length=3)
    if np.any(e <= 0.0):
        raise GraspInputError("extents", "every extent must be positive")
    return _trimesh().creation.box(extents=e)


def mesh_contact(
    mesh: Any,
    fingertip_point: Any,
    pose: Any = None,
    tol: float = DEFAULT_CONTACT_TOLERANCE,
) -> Contact:
    """The point of ``mesh`` (at ``pose``) nearest a point fingertip, with its inward normal.

    ``feature`` is the index of the nearest triangle. ``gap`` is the distance, negative
    when the fingertip is inside (the side is taken from the mean of the touching faces'
    normals, exact for faces and edges). Normals: on a face, minus the face normal; at an
    edge or vertex with the fingertip farther than ``tol``, the fingertip-to-surface
    direction (reversed inside); within ``tol`` of an edge or vertex, ambiguous with
    ``normal_cone`` the inward normals of the faces there.
    """
    trimesh = _trimesh()
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise GraspInputError("mesh", "expected a trimesh.Trimesh with triangles")
    tol = as_positive_number(tol, "tol")
    m = as_pose_matrix(pose)
    r, t = m[:3, :3], m[:3, 3]
    x = r.T @ (as_vector(fingertip_point, "fingertip_point", length=3) - t)
    tris = np.asarray(mesh.triangles, dtype=float)
    closest = trimesh.triangles.closest_point(tris, np.repeat(x[None, :], len(tris), axis=0))
    dist = np.linalg.norm(closest - x, axis=1)
    k = int(np.argmin(dist))
    d = float(dist[k])
    q = closest[k]
    scale = float(np.abs(tris).max()) + 1.0
    near = np.flatnonzero(np.linalg.norm(closest - q, axis=1) <= GEOMETRY_TOLERANCES.coincident * scale)
    normals: list[FloatArray] = []
    for f in near:
        n = np.asarray(mesh.face_normals[f], dtype=float)
        if not any(1.0 - float(np.dot(n, u)) <= _SAME_NORMAL for u in normals):
            normals.append(n)
    mean = np.sum(normals, axis=0)
    outside = d == 0.0 or float(np.dot(x - q, mean)) >= 0.0
    gap = d if outside else -d

    def world(v: FloatArray) -> FloatArray:
        return r @ v

    if len(normals) == 1:
        return Contact(world(q) + t, -world(normals[0]), "face", k, gap, tolerance=tol)
    kind = "edge" if len(normals) == 2 else "vertex"
    if abs(gap) > tol:
        direction = (q - x) / d if outside else (x - q) / d
        return Contact(world(q) + t, world(direction), kind, k, gap, tolerance=tol)
    cone = -np.array([world(n) for n in normals])
    return Contact(world(q) + t, None, kind, k, gap, ambiguous=True, normal_cone=cone,
                   tolerance=tol)
