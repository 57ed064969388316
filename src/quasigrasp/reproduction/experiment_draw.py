"""The random grasps of the paper's timing experiment (end of Section II).

"10 000 frictionless planar grasps with from 3 to 18 contacts per grasp" — the paper does not
say how they were drawn beyond its simulations of "random convex polygons". This draw:

1. the object: a random convex polygon (:func:`quasigrasp.geometry.random_convex_polygon`,
   3 to 8 vertices, radius 1 m, jitter 0.2) at a uniformly random orientation, mass 1 kg,
   centre of mass at its area centroid, gravity (0, -9.81) m/s^2;
2. the contacts: n_c points uniform on its boundary (by arc length), each with the inward
   normal of its edge (an edge may carry several contacts, as palms and fingers do);
3. the hand's motion: a random object twist ``q0`` (linear speeds ~ N(0, 0.1) m/s, angular
   ~ N(0, 0.1) rad/s) that the hand "wants"; contact i's hand normal velocity is
   ``b_i = W_i^T q0 - s_i`` with ``s_i = 0`` (the hand keeps contact i) with probability 1/2
   and ``s_i ~ Exp(0.05 m/s)`` (the hand retreats from it) otherwise. So (3') is always
   feasible at ``q0``; in 10 % of the grasps one random contact then pushes 0.05 m/s further in
   (which may make the motion kinematically infeasible: the hand would crush the object).

The mix of outcomes this gives (unstable, first-order stable, indeterminate, infeasible) is
printed by the benchmark.

>>> d = draw_grasps(np.random.default_rng(0), 4, 10)
>>> d.wrench.shape, d.external.shape, d.hand.shape
((10, 3, 4), (10, 3), (10, 4))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import random_convex_polygon
from ..grasp import Grasp, Gravity, unit_wrenches

__all__ = ["GraspDraw", "draw_grasps"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class GraspDraw:
    """B random grasps with n_c contacts each, as stacked arrays (physical units)."""

    wrench: FloatArray  # (B, 3, n_c)
    external: FloatArray  # (B, 3)
    hand: FloatArray  # (B, n_c)  J_n theta_dot
    points: FloatArray  # (B, n_c, 2)
    normals: FloatArray  # (B, n_c, 2)

    def grasp(self, i: int) -> Grasp:
        """Grasp i as a :class:`~quasigrasp.grasp.Grasp` (reference point: the origin)."""
        g = self.external[i]
        return Grasp.planar(self.points[i], self.normals[i], external_wrench=g,
                            hand_normal_velocity=self.hand[i])

    def __len__(self) -> int:
        return int(self.wrench.shape[0])


def _one(rng: np.random.Generator, n_c: int) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    poly = random_convex_polygon(rng, int(rng.integers(3, 9)), radius=1.0, jitter=0.2)
    angle = rng.uniform(0.0, 2.0 * math.pi)
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    verts = poly.vertices @ rot.T
    centroid = poly.centroid @ rot.T
    edges = np.roll(verts, -1, axis=0) - verts
    lengths = np.linalg.norm(edges, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    u = rng.uniform(0.0, cum[-1], size=n_c)
    k = np.searchsorted(cum, u, side="right") - 1
    k = np.clip(k, 0, len(lengths) - 1)
    t = (u - cum[k]) / lengths[k]
    pts = verts[k] + t[:, None] * edges[k]
    inward = np.column_stack([-edges[k, 1], edges[k, 0]]) / lengths[k, None]  # CCW: left is inside
    w = unit_wrenches(pts, inward, np.zeros(2))
    g = Gravity(1.0, centroid, np.array([0.0, -9.81])).wrench(np.zeros(2))
    q0 = rng.normal(0.0, 0.1, size=3)
    slack = np.where(rng.uniform(size=n_c) < 0.5, 0.0, rng.exponential(0.05, size=n_c))
    b = w.T @ q0 - slack
    if rng.uniform() < 0.1:
        b[rng.integers(n_c)] += 0.05
    return w, g, b, pts, inward


def draw_grasps(rng: np.random.Generator, n_c: int, count: int) -> GraspDraw:
    """``count`` random planar grasps with ``n_c`` contacts (the module's draw)."""
    parts = [_one(rng, n_c) for _ in range(count)]
    return GraspDraw(*(np.stack([p[i] for p in parts]) for i in range(5)))
