"""The Ferrari-Canny L1 quality (issue 10, item 2): epsilon of symmetric grasps by hand, qhull's
degenerate cases as answers, the support function, and invariances."""

from __future__ import annotations

import math

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.friction import cones as fc
from quasigrasp.friction import ferrari_canny

SQUARE = dict(points=[[0.5, 0], [0, 0.5], [-0.5, 0], [0, -0.5]], normals=[[-1, 0], [0, -1], [1, 0], [0, 1]],
              external_wrench=[0, 0, 0])


@pytest.mark.parametrize("mu", [0.2, 0.5, 0.8, 1.0])
def test_square_with_friction_resists_torque_to_mu(mu: float) -> None:
    """Fingers at the middles of a unit square's sides, torque scale 1/0.5: the edge wrenches are
    (+-1, +-mu, -+mu)-like; the torque facet is at mu, the force facets at 1/sqrt(1 + 2 b^2) >= mu
    with b = (1 - mu)/(1 + mu) (worked out in the test's docstring)."""
    r = ferrari_canny(qg.Grasp.planar(**SQUARE, mu=mu))
    b = (1 - mu) / (1 + mu)
    assert r.epsilon == pytest.approx(min(mu, 1 / math.sqrt(1 + 2 * b * b)), abs=1e-12)
    assert r.torque_scale == 2.0 and r.n_wrenches == 8 and r.status.value == "closed"
    if mu < 1:
        assert abs(r.worst_direction[2]) == pytest.approx(1.0)  # a pure torque


def test_frictionless_square_cannot_resist_torque() -> None:
    r = ferrari_canny(qg.Grasp.planar(**SQUARE))
    assert r.epsilon == 0.0 and r.volume == 0.0 and r.worst_direction is None
    assert "span 2 < n_q = 3" in r.message and r.status.value == "open"


@pytest.mark.parametrize("a", [0.25, 0.1, 0.4])
def test_frictionless_pinwheel(a: float) -> None:
    """Four frictionless fingers, alternating torques +-t with t = a / rho: a tetrahedron whose facets
    are at t / sqrt(1 + 4 t^2) (a = 0.25: exactly 1/3)."""
    g = qg.Grasp.planar([[0.5, a], [a, 0.5], [-0.5, -a], [-a, -0.5]], [[-1, 0], [0, -1], [1, 0], [0, 1]],
                        external_wrench=[0, 0, 0])
    t = a / math.hypot(0.5, a)
    r = ferrari_canny(g)
    assert r.epsilon == pytest.approx(t / math.sqrt(1 + 4 * t * t), abs=1e-12)
    if a == 0.25:
        assert r.epsilon == pytest.approx(1 / 3, abs=1e-12)


def test_tetrahedron_volume_by_hand() -> None:
    g = qg.Grasp.planar([[0.5, 0.25], [0.25, 0.5], [-0.5, -0.25], [-0.25, -0.5]],
                        [[-1, 0], [0, -1], [1, 0], [0, 1]], external_wrench=[0, 0, 0])
    r = ferrari_canny(g)
    t = 0.25 / math.hypot(0.5, 0.25)
    v = np.array([[-1, 0, t], [0, -1, -t], [1, 0, t], [0, 1, -t]])
    assert r.volume == pytest.approx(abs(np.linalg.det(v[1:] - v[0])) / 6, rel=1e-12)


@pytest.mark.parametrize(("points", "normals", "why"), [
    ([[0, 0]], [[0, 1]], "fewer than n_q + 1"),
    ([[0, 0], [1, 0]], [[0, 1], [0, 1]], "fewer than n_q + 1"),
    ([[-1, 0], [1, 0], [0, 0], [2, 0]], [[0, 1], [0, 1], [0, -1], [0, -1]], "span 2 < n_q = 3"),
])
def test_degenerate_hulls_are_zero_with_a_reason(points: list, normals: list, why: str) -> None:
    r = ferrari_canny(qg.Grasp.planar(points, normals, external_wrench=[0, 0, 0]))
    assert r.epsilon == 0.0 and r.volume == 0.0 and why in r.message


def test_spatial_degenerate_and_outside() -> None:
    # six frictionless fingers on a cube's faces, normals through the centre: no torque at all
    p = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
    r = ferrari_canny(qg.Grasp.spatial(p, -p, external_wrench=np.zeros(6)))
    assert r.epsilon == 0.0 and "6 edge wrenches, fewer than n_q + 1 = 7" in r.message
    # one frictional finger: a full-dimensional hull cannot hold the origin
    one = qg.Grasp.spatial([[0, 0, 0], [1, 0, 0]], [[0, 0, 1], [0, 0, 1]], external_wrench=np.zeros(6), mu=0.5)
    r1 = ferrari_canny(one)
    assert r1.epsilon == 0.0 and r1.status.value == "open"
    closed = ferrari_canny(qg.Grasp.spatial(p, -p, external_wrench=np.zeros(6), mu=0.5))
    assert closed.epsilon > 0 and closed.edges == 8 and closed.n_wrenches == 48


def test_epsilon_is_the_least_support_and_worst_direction_attains_it() -> None:
    rng = np.random.default_rng(5)
    for dim in (2, 3):
        for _ in range(4):
            n = 4 if dim == 2 else 5
            pts = rng.uniform(-1, 1, size=(n, dim))
            make = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
            g = make(pts, -pts + rng.normal(scale=0.3, size=(n, dim)), external_wrench=np.zeros(3 * (dim - 1)),
                     mu=0.6)
            r = ferrari_canny(g)
            if r.epsilon == 0:
                continue
            w = fc.edge_wrenches(g, fc.contact_cones(g), normalized=False)
            w[dim:] *= r.torque_scale
            u = rng.normal(size=(2000, g.n_q))
            u /= np.linalg.norm(u, axis=1, keepdims=True)
            support = (u @ w).max(axis=1)
            assert support.min() >= r.epsilon - 1e-12
            assert (r.worst_direction @ w).max() == pytest.approx(r.epsilon, abs=1e-12)


def test_invariances_and_torque_scale() -> None:
    rng = np.random.default_rng(9)
    pts = rng.uniform(-1, 1, size=(5, 3))
    g = qg.Grasp.spatial(pts, -pts, external_wrench=np.zeros(6), mu=0.5, reference_point=[0.1, 0.2, 0.3])
    base = ferrari_canny(g)
    assert base.epsilon > 0
    # contact order
    assert ferrari_canny(g.permuted([4, 2, 0, 1, 3])).epsilon == pytest.approx(base.epsilon, abs=1e-12)
    # a rigid motion of the grasp with its reference point
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    t = np.array([5.0, -3.0, 40.0])
    moved = qg.Grasp.spatial(pts @ q.T + t, -pts @ q.T, external_wrench=np.zeros(6), mu=0.5,
                             reference_point=q @ [0.1, 0.2, 0.3] + t)
    assert ferrari_canny(moved).epsilon == pytest.approx(base.epsilon, abs=1e-10)
    # units: lengths x 1000 leave epsilon alone with the default scale; an explicit scale is used as given
    big = qg.Grasp.spatial(1000 * pts, -pts, external_wrench=np.zeros(6), mu=0.5, reference_point=[100, 200, 300])
    assert ferrari_canny(big).epsilon == pytest.approx(base.epsilon, abs=1e-10)
    explicit = ferrari_canny(g, torque_scale=base.torque_scale)
    assert explicit.epsilon == base.epsilon
    assert ferrari_canny(big, torque_scale=base.torque_scale / 1000).epsilon == pytest.approx(base.epsilon, abs=1e-10)
    with pytest.raises(qg.GraspInputError, match=r"^torque_scale: "):
        ferrari_canny(g, torque_scale=0)
