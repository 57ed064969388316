"""The Ferrari-Canny L1 grasp quality epsilon (as GraspIt!'s and Dex-Net's ``ferrari_canny_L1``).

Every contact pushes with at most a unit normal force in total (the L1 bound on the normal
forces); the wrenches it can then apply are the convex hull of its cone edges (:mod:`.cones`: the
two exact planar edges, or the spatial pyramid's ``edges``; a frictionless contact its normal),
each edge ``(f, torque_scale * tau)`` with ``tau = (p - r) x f`` about the grasp's reference
point r. Over all contacts, the grasp wrench space is the convex hull of every edge wrench, and

* ``epsilon``: the radius of the largest ball about the origin inside that hull (0 when the
  origin is not strictly inside: no force closure), the smallest wrench, in those scaled units,
  that the worst-placed unit push can resist in every direction;
* ``worst_direction``: the unit wrench direction (scaled coordinates ``(f, torque_scale tau)``)
  of the hull facet nearest the origin, the direction the grasp resists least;
* ``volume``: the hull's volume (in the same scaled coordinates).

The hull is qhull's (:class:`scipy.spatial.ConvexHull`). Its degenerate inputs are answers, not
errors: edge wrenches that span fewer than n_q dimensions (too few contacts, coplanar wrenches)
give epsilon = 0 and volume 0, with the reason in ``message``.

Torque scale: by default ``1 / rho`` with rho the largest distance from the reference point to a
contact, so that forces and scaled torques are of one size and epsilon does not depend on the
length unit. GraspIt! divides torques by the object's largest radius about its centre of mass
(a property of the object's shape, which a grasp of contacts does not know), Dex-Net by a
``torque_scaling`` parameter (by default one over the median of its mesh's bounding-box corner):
pass ``torque_scale`` explicitly (and put the reference point at the centre of mass) to compare
with either.

Four fingers at the middles of a unit square's sides (torque scale 1/0.5): without friction they
cannot resist a torque; with mu = 0.5 the worst wrench is a pure torque, resisted to epsilon = mu:

>>> import quasigrasp as qg
>>> g = qg.Grasp.planar([[0.5, 0], [0, 0.5], [-0.5, 0], [0, -0.5]],
...                     [[-1, 0], [0, -1], [1, 0], [0, 1]], external_wrench=[0, 0, 0])
>>> ferrari_canny(g).epsilon
0.0
>>> r = ferrari_canny(g.with_changes(mu=[0.5] * 4))
>>> round(r.epsilon, 12), r.worst_direction.tolist()
(0.5, [0.0, 0.0, -1.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..grasp import Grasp, as_grasp, numerical_rank
from ..results import ClosureStatus, Result
from ..validation import as_positive_number
from . import cones as fc

__all__ = ["FerrariCannyResult", "ferrari_canny"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FerrariCannyResult(Result):
    """The L1 quality (module docstring): ``status`` closed (epsilon > 0) or open."""

    status: ClosureStatus
    epsilon: float
    volume: float
    worst_direction: FloatArray | None
    torque_scale: float
    edges: int | None
    n_wrenches: int
    message: str


def ferrari_canny(grasp: Grasp, edges: int = fc.DEFAULT_EDGES, torque_scale: float | None = None) -> FerrariCannyResult:
    """Ferrari and Canny's L1 quality epsilon of ``grasp`` with its friction (module docstring).

    ``edges``: the spatial pyramid's edges; ``torque_scale``: the factor of the torques (default
    one over the largest distance from the reference point to a contact).
    """
    grasp = as_grasp(grasp)
    edges = fc.check_edges(edges)
    cones = fc.contact_cones(grasp, None, edges)
    points = grasp.points
    assert points is not None
    ref = grasp.reference_point if grasp.reference_point is not None else np.zeros(grasp.dimension)
    if torque_scale is None:
        rho = float(np.max(np.linalg.norm(points - ref, axis=1)))
        scale = 1.0 / rho if rho > 0 else 1.0
    else:
        scale = as_positive_number(torque_scale, "torque_scale")
    w = fc.wrenches(points[cones.contact], cones.forces, ref)
    dim = grasp.dimension
    w[dim:] *= scale
    pts = w.T
    n_q = grasp.n_q
    n_w = pts.shape[0]
    spatial_edges = edges if dim == 3 and np.any(fc.friction_coefficients(grasp) > 0) else None

    def answer(eps: float, volume: float, worst: FloatArray | None, why: str) -> FerrariCannyResult:
        return FerrariCannyResult(ClosureStatus.CLOSED if eps > 0 else ClosureStatus.OPEN, eps, volume, worst,
                                  scale, spatial_edges, n_w, why)

    tol = grasp.tolerances
    # the rank on wrenches of order one (forces are, the scaled torques about rho * scale)
    size = max(1.0, float(np.max(np.abs(pts))))
    rank = numerical_rank(pts / size, tol.rank)
    if n_w < n_q + 1:
        return answer(0.0, 0.0, None, f"{n_w} edge wrenches, fewer than n_q + 1 = {n_q + 1}: the hull has no "
                                      "interior (no force closure)")
    if rank < n_q:
        return answer(0.0, 0.0, None, f"the edge wrenches span {rank} < n_q = {n_q} dimensions (coplanar): the "
                                      "hull has no interior (no force closure)")
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(pts)
    except QhullError as exc:  # a flat or nearly flat hull that passed the rank test
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "qhull error"
        return answer(0.0, 0.0, None, f"qhull found no full-dimensional hull ({first}): no force closure")
    normals, offsets = hull.equations[:, :-1], hull.equations[:, -1]
    distance = -offsets  # of the origin from each facet's plane, positive inside
    k = int(np.argmin(distance))
    eps = float(distance[k])
    worst = normals[k] / np.linalg.norm(normals[k])
    worst = np.where(np.abs(worst) < tol.roundoff, 0.0, worst) + 0.0
    volume = float(hull.volume)
    if eps <= tol.positive * size:
        return answer(0.0, volume, worst, "the origin is not strictly inside the hull of the edge wrenches: "
                                          "no force closure (worst_direction: a wrench the grasp cannot resist)")
    return answer(eps, volume, worst, f"largest ball about the origin in the hull of {n_w} edge wrenches "
                                      f"(torque scale {scale:.6g})")

