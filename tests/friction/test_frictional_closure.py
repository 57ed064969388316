"""Force closure with friction, its measure and min_friction (issue 10, item 2): known answers,
the frictionless limit, the pyramid against the exact cone, and invariances."""

from __future__ import annotations

import math

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.friction import frictional_closure, min_friction
from quasigrasp.friction._programs import conic_solver_available

needs_conic = pytest.mark.skipif(not conic_solver_available(), reason="the exact cone needs clarabel")


def pinch(alpha: float, mu: float = 0.5, radius: float = 1.0) -> qg.Grasp:
    """Two fingers on a circle, the chord between them at ``alpha`` to both normals."""
    c, s = math.cos(alpha), math.sin(alpha)
    return qg.Grasp.planar([[radius * c, radius * s], [-radius * c, radius * s]], [[-c, -s], [c, -s]],
                           external_wrench=[0, 0, 0], mu=mu)


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.5, 0.7853981633974483, 1.0, 1.3])
def test_two_finger_min_friction_is_tan_of_the_chord_angle(alpha: float) -> None:
    r = frictional_closure(pinch(alpha))
    assert r.min_friction == pytest.approx(math.tan(alpha), rel=1e-13)
    assert r.force_closure is (math.tan(alpha) < 0.5)
    assert r.status.value == ("closed" if r.force_closure else "open")
    # just above the threshold the grasp closes, just below it does not
    assert frictional_closure(pinch(alpha, math.tan(alpha) * 1.001)).force_closure
    assert not frictional_closure(pinch(alpha, math.tan(alpha) * 0.999)).force_closure


def test_aligned_fingers_close_with_any_friction_but_not_without() -> None:
    r = frictional_closure(pinch(0.0, 0.01))
    assert r.force_closure and r.min_friction == 0.0
    bare = frictional_closure(pinch(0.0, 0.0))
    assert not bare.force_closure and not bare.full_rank and bare.rank == 1
    assert bare.min_friction == 0.0  # the infimum: every mu > 0 closes


def test_single_contact_never_closes() -> None:
    g = qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, 0, 0], mu=2.0)
    r = frictional_closure(g)
    assert not r.force_closure and r.measure == 0.0 and math.isinf(r.min_friction)
    assert r.rank == 2 and r.certificate is not None
    assert "rank 2 < n_q = 3" in r.message
    d = r.to_dict()
    assert d["min_friction"] is None  # inf reads null in JSON
    g3 = qg.Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], external_wrench=np.zeros(6), mu=1.0)
    assert math.isinf(min_friction(g3))


def test_certificate_is_an_unopposed_twist() -> None:
    g = pinch(0.6, 0.3)
    r = frictional_closure(g)
    assert not r.force_closure and r.full_rank
    from quasigrasp.friction import cones as fc

    w = fc.edge_wrenches(g, fc.contact_cones(g), normalized=False)
    assert np.linalg.norm(r.certificate) == pytest.approx(1.0)
    assert np.all(w.T @ r.certificate >= -1e-9)


def _random_frictionless(rng: np.random.Generator, dim: int) -> qg.Grasp:
    n = int(rng.integers(dim + 2, 9))
    pts = rng.uniform(-1, 1, size=(n, dim))
    nrm = -pts + rng.normal(scale=0.6, size=(n, dim))
    make = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
    return make(pts, nrm, external_wrench=np.zeros(3 * (dim - 1)))


@pytest.mark.parametrize("dim", [2, 3])
def test_without_friction_it_is_form_closure(dim: int) -> None:
    rng = np.random.default_rng(dim)
    closed = 0
    for _ in range(25):
        g = _random_frictionless(rng, dim)
        form, fr = qg.form_closure(g), frictional_closure(g)
        assert fr.force_closure is form.form_closure
        assert fr.measure == pytest.approx(form.measure, abs=1e-9)
        assert fr.rank == form.rank
        assert (fr.min_friction == 0.0) is form.form_closure
        closed += form.form_closure
    assert 0 < closed < 25


@pytest.mark.parametrize("beta", [0.2, 0.5, 0.9])
def test_spatial_tripod_needs_tan_of_its_latitude(beta: float) -> None:
    """Three fingers on a sphere at latitude beta, normals through the centre: their normal forces
    have a net vertical part that only friction along the meridians can cancel, mu > tan beta."""
    phi = 2 * np.pi * np.arange(3) / 3
    p = np.stack([np.cos(beta) * np.cos(phi), np.cos(beta) * np.sin(phi), np.full(3, np.sin(beta))], axis=1)
    g = qg.Grasp.spatial(p, -p, external_wrench=np.zeros(6), mu=1.5)
    # the pyramid's first edge leans up the meridian, where the friction is needed: every pyramid
    # holds tan beta exactly (a face there would need tan beta / cos(pi / edges))
    for edges in (3, 4, 8):
        assert min_friction(g, edges=edges) == pytest.approx(math.tan(beta), rel=1e-7)
    if conic_solver_available():
        assert min_friction(g, cone="exact") == pytest.approx(math.tan(beta), rel=1e-6)
    assert frictional_closure(g).force_closure is (math.tan(beta) < 1.5)


@needs_conic
def test_exact_cone_against_the_pyramid() -> None:
    rng = np.random.default_rng(7)
    for _ in range(4):
        n = int(rng.integers(3, 5))
        p = rng.normal(size=(n, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        g = qg.Grasp.spatial(p, -p + rng.normal(scale=0.3, size=(n, 3)), external_wrench=np.zeros(6), mu=0.4)
        exact = frictional_closure(g, cone="exact")
        pyr = frictional_closure(g, edges=8)
        fine = frictional_closure(g, edges=32)
        assert exact.cone == "exact" and pyr.cone == "pyramid" and pyr.edges == 8
        # the inscribed pyramid is conservative and converges to the cone
        assert pyr.measure <= exact.measure + 1e-7 and fine.measure <= exact.measure + 1e-7
        assert exact.min_friction <= fine.min_friction + 1e-7 <= pyr.min_friction + 2e-7
        assert fine.min_friction == pytest.approx(exact.min_friction, rel=1e-2, abs=1e-6)
        assert pyr.min_friction <= exact.min_friction / math.cos(math.pi / 8) * (1 + 1e-6) + 1e-7
        if pyr.force_closure:
            assert exact.force_closure


def _moved(g: qg.Grasp, rng: np.random.Generator, scale: float = 1.0) -> qg.Grasp:
    dim = g.dimension
    if dim == 2:
        a = rng.uniform(0, 2 * np.pi)
        q = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    else:
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        q *= np.sign(np.linalg.det(q))
    t = rng.uniform(-50, 50, size=dim)
    make = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
    return make(scale * g.points @ q.T + t, g.normals @ q.T, external_wrench=np.zeros(g.n_q), mu=g.mu)


@pytest.mark.parametrize("dim", [2, 3])
def test_invariant_under_contact_order_rigid_motion_and_units(dim: int) -> None:
    rng = np.random.default_rng(11 + dim)
    for _ in range(5):
        g = _random_frictionless(rng, dim).with_changes(mu=rng.uniform(0.1, 0.8))
        base = frictional_closure(g)
        others = [g.permuted(rng.permutation(g.n_c)), _moved(g, rng), _moved(g, rng, scale=1000.0)]
        for h in others:
            r = frictional_closure(h)
            assert r.force_closure is base.force_closure and r.rank == base.rank
            assert r.measure == pytest.approx(base.measure, abs=1e-8)
            assert r.min_friction == pytest.approx(base.min_friction, rel=1e-7, abs=1e-9)


def test_bad_options_are_named() -> None:
    g = pinch(0.3)
    with pytest.raises(qg.GraspInputError, match=r"^edges: "):
        frictional_closure(g, edges=2)
    with pytest.raises(qg.GraspInputError, match=r"^cone: "):
        frictional_closure(g, cone="round")
    with pytest.raises(qg.GraspInputError, match=r"^grasp: friction needs contact points"):
        frictional_closure(qg.Grasp.from_matrices([[0, 0, 1], [1, 1, 0], [-1, 0, 1.75]], [0, -1, 0]))
