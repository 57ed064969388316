"""Coulomb friction cones and their wrenches.

A contact i with friction coefficient mu_i >= 0 can push on the object with any force
``f = a n_i + t`` with ``a >= 0`` and ``|t| <= mu_i a`` (t tangent to the surface): its friction
cone. Contacts without friction (mu_i = 0) keep the paper's model, a force along n_i.

* Planar cones are exact: two edges ``n_i +- mu_i t_i`` with ``t_i`` the normal turned by +90°.
* Spatial cones are approximated by the **inscribed** pyramid of ``edges`` edges (default 8):
  ``n_i + mu_i (cos phi_k t1 + sin phi_k t2)``, ``phi_k = 2 pi k / edges``. Every force of the
  pyramid is in the cone, so an answer of force closure, a quality or a friction coefficient
  found with it is conservative (the exact cone is at least as good); its inradius is
  ``mu cos(pi / edges)``. The pyramid is turned by the grasp's own geometry, not by the world
  axes: its first edge leans from the contact towards the centroid of the contacts (projected
  on the tangent plane; failing that, towards the farthest other contact), so that a rigid
  motion of the grasp moves the pyramids with it.

Every edge has unit normal component: a combination ``sum lambda_k e_k`` of contact i's edges
presses with normal intensity ``sum lambda_k``.

>>> import quasigrasp as qg
>>> g = qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, -1, 0], mu=0.5)
>>> contact_cones(g).forces.tolist()
[[-0.5, 1.0], [0.5, 1.0]]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..grasp import Grasp
from ..validation import GraspInputError

__all__ = ["ContactCones", "contact_cones", "friction_coefficients", "tangent_bases", "wrenches"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: the pyramid's default number of edges (GraspIt!'s and Dex-Net's default too)
DEFAULT_EDGES = 8


def friction_coefficients(grasp: Grasp) -> FloatArray:
    """The grasp's friction coefficients, one per contact (zeros when it has none)."""
    return np.zeros(grasp.n_c) if grasp.mu is None else np.asarray(grasp.mu, dtype=np.float64)


def has_friction(grasp: Grasp) -> bool:
    """Whether some contact of ``grasp`` has mu > 0."""
    return grasp.mu is not None and bool(np.any(grasp.mu > 0))


def _require_contacts(grasp: Grasp) -> tuple[FloatArray, FloatArray]:
    if grasp.points is None or grasp.normals is None:
        raise GraspInputError("grasp", "friction needs contact points and normals (not the matrix form)")
    return grasp.points, grasp.normals


def check_edges(edges: int) -> int:
    """``edges`` as the number of edges of a spatial pyramid (an integer >= 3)."""
    if isinstance(edges, bool) or not isinstance(edges, int | np.integer) or int(edges) < 3:
        raise GraspInputError("edges", f"expected an integer >= 3, got {edges!r}")
    return int(edges)


def tangent_bases(grasp: Grasp) -> FloatArray:
    """Unit tangents of each contact: planar ``(n_c, 1, 2)`` (the normal turned by +90°), spatial
    ``(n_c, 2, 3)`` (``t1`` towards the contacts' centroid in the tangent plane, ``t2 = n x t1``)."""
    points, normals = _require_contacts(grasp)
    n_c = grasp.n_c
    if grasp.dimension == 2:
        return np.stack([-normals[:, 1], normals[:, 0]], axis=1)[:, None, :]
    tol = grasp.tolerances.rank
    center = points.mean(axis=0)
    size = float(np.max(np.linalg.norm(points - center, axis=1)))
    out = np.empty((n_c, 2, 3))
    for i in range(n_c):
        n = normals[i]
        d = center - points[i]
        t = d - (d @ n) * n
        if not (size > 0 and np.linalg.norm(t) > tol * size):
            # the centroid is on the normal's line: towards the farthest other contact
            rel = points - points[i]
            proj = rel - np.outer(rel @ n, n)
            lengths = np.linalg.norm(proj, axis=1)
            # the farthest; among ties (symmetric grasps) the lexicographically largest, so that
            # the choice does not depend on the order of the contacts
            ties = np.flatnonzero(lengths >= lengths.max() * (1.0 - tol))
            j = int(ties[np.lexsort(np.round(proj[ties] / max(size, 1.0) / tol).T[::-1])[-1]]) \
                if ties.size > 1 else int(ties[0])
            t = proj[j]
            if not (size > 0 and lengths[j] > tol * size):  # all on one line along n: a world axis
                axis = np.zeros(3)
                axis[int(np.argmin(np.abs(n)))] = 1.0
                t = axis - (axis @ n) * n
        t1 = t / np.linalg.norm(t)
        out[i, 0] = t1
        out[i, 1] = np.cross(n, t1)
    return out


@dataclass(frozen=True)
class ContactCones:
    """The edges of every contact's friction cone: ``forces`` (N x d, unit normal component),
    ``contact`` (N: whose edge), ``per_contact`` (edges of each contact: 1 without friction)."""

    forces: FloatArray
    contact: IntArray
    per_contact: IntArray


def contact_cones(grasp: Grasp, mu: FloatArray | float | None = None, edges: int = DEFAULT_EDGES) -> ContactCones:
    """The cone edges of every contact, for the grasp's friction (or ``mu``: a number for every
    contact, or one per contact). A frictionless contact has one edge, its normal."""
    _, normals = _require_contacts(grasp)
    coeffs = friction_coefficients(grasp) if mu is None else np.broadcast_to(
        np.asarray(mu, dtype=np.float64), (grasp.n_c,))
    edges = check_edges(edges)
    bases = tangent_bases(grasp)
    if grasp.dimension == 2:
        dirs = np.array([[1.0], [-1.0]])
    else:
        phi = 2.0 * np.pi * np.arange(edges) / edges
        dirs = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    forces, owner, count = [], [], []
    for i in range(grasp.n_c):
        if coeffs[i] > 0:
            f = normals[i][None, :] + coeffs[i] * (dirs @ bases[i])
        else:
            f = normals[i][None, :]
        forces.append(f)
        owner += [i] * f.shape[0]
        count.append(f.shape[0])
    return ContactCones(np.vstack(forces) + 0.0, np.array(owner, dtype=np.int64), np.array(count, dtype=np.int64))


def wrenches(points: FloatArray, forces: FloatArray, reference: FloatArray) -> FloatArray:
    """Columns ``(f_k, (p_k - r) x f_k)`` for forces ``f_k`` at points ``p_k`` (rows)."""
    rel = points - reference
    if points.shape[1] == 2:
        moment = rel[:, 0] * forces[:, 1] - rel[:, 1] * forces[:, 0]
        return np.vstack([forces.T, moment[None, :]]) + 0.0
    return np.vstack([forces.T, np.cross(rel, forces).T]) + 0.0


def edge_wrenches(grasp: Grasp, cones: ContactCones, normalized: bool = True) -> FloatArray:
    """The wrenches of the cone edges: about the reference point (physical), or (``normalized``)
    on the normalised problem of :meth:`quasigrasp.grasp.Grasp.normalized` (moments about the
    contacts' centroid, divided by the length scale), where the tolerances apply."""
    points, _ = _require_contacts(grasp)
    pts = points[cones.contact]
    if normalized:
        ng = grasp.normalized()
        center = ng.center if ng.center is not None else np.zeros(grasp.dimension)
        return wrenches(pts, cones.forces, center) * ng.row_scale[:, None]
    ref = grasp.reference_point if grasp.reference_point is not None else np.zeros(grasp.dimension)
    return wrenches(pts, cones.forces, ref)


def tangent_wrenches(grasp: Grasp, normalized: bool = True) -> FloatArray:
    """``(n_c, k, n_q)``: the wrench of a unit tangential force along each tangent of
    :func:`tangent_bases` at each contact (normalised like :func:`edge_wrenches`)."""
    points, _ = _require_contacts(grasp)
    bases = tangent_bases(grasp)
    k = bases.shape[1]
    pts = np.repeat(points, k, axis=0)
    if normalized:
        ng = grasp.normalized()
        ref = ng.center if ng.center is not None else np.zeros(grasp.dimension)
        w = wrenches(pts, bases.reshape(-1, grasp.dimension), ref) * ng.row_scale[:, None]
    else:
        ref = grasp.reference_point if grasp.reference_point is not None else np.zeros(grasp.dimension)
        w = wrenches(pts, bases.reshape(-1, grasp.dimension), ref)
    return w.T.reshape(grasp.n_c, k, grasp.n_q)
