"""The hand-written NNLS and least-distance programs against scipy and brute force."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.optimize as so

from quasigrasp.motion.least_norm import least_distance_point, least_norm_on_face, nnls


def test_nnls_matches_scipy_on_random_and_rank_deficient() -> None:
    rng = np.random.default_rng(1)
    for t in range(3000):
        m, n = (int(v) for v in rng.integers(1, 12, 2))
        a = rng.normal(size=(m, n))
        if t % 3 == 0 and n > 1:
            a[:, 0] = a[:, 1]
        b = rng.normal(size=m)
        x, r = nnls(a, b)
        _, r_ref = so.nnls(a, b)
        assert np.all(x >= 0)
        assert r <= r_ref + 1e-9 * (1 + r_ref)
        assert abs(r - np.linalg.norm(a @ x - b)) < 1e-12


def test_least_distance_point_is_feasible_and_minimal() -> None:
    rng = np.random.default_rng(2)
    infeasible = 0
    for _ in range(500):
        m, k = int(rng.integers(1, 8)), int(rng.integers(1, 5))
        e = rng.normal(size=(m, k))
        f = rng.normal(size=m)
        w = least_distance_point(e, f)
        ref = so.linprog(np.zeros(k), A_ub=-e, b_ub=-f, bounds=[(None, None)] * k, method="highs")
        if w is None:
            assert ref.status == 2  # infeasible
            infeasible += 1
            continue
        assert ref.status == 0  # a point is returned exactly when {E w >= f} is not empty
        assert np.all(e @ w >= f - 1e-8)
        cons = [{"type": "ineq", "fun": lambda v, e=e, f=f: e @ v - f, "jac": lambda v, e=e: e}]
        qp = so.minimize(lambda v: v @ v, ref.x, jac=lambda v: 2 * v, method="SLSQP", constraints=cons)
        assert w @ w <= qp.fun * (1 + 1e-6) + 1e-6
    assert 50 <= infeasible <= 450, infeasible  # both answers occur often


def test_least_norm_on_face_with_equalities_and_metric() -> None:
    a_eq = np.array([[1.0, 1.0, 0.0]])
    a_in = np.array([[0.0, 0.0, 1.0]])
    x = least_norm_on_face(a_eq, np.array([2.0]), a_in, np.array([1.0]))
    assert np.allclose(x, [1.0, 1.0, 1.0])
    metric = np.diag([4.0, 1.0, 1.0])
    x = least_norm_on_face(a_eq, np.array([2.0]), a_in, np.array([1.0]), metric)
    assert np.allclose(x, [0.4, 1.6, 1.0])  # min 4x^2 + y^2 on x + y = 2
    assert least_norm_on_face(a_eq, np.array([2.0]), np.array([[1.0, 1.0, 0.0]]), np.array([3.0])) is None


@pytest.mark.parametrize("mass", [1e-30, 1.0, 1e30, 1e40])
@pytest.mark.parametrize("dim", [2, 3])
def test_kinetic_energy_tie_break_at_any_mass(mass: float, dim: int) -> None:
    """The kinetic-energy metric is factored from ``v_c = v + s w`` (Gravity.mass_factor), not by
    Cholesky of M: a mass of 1e30 with an inertia of 0.5 made M numerically singular ('internal:
    LinAlgError: Matrix is not positive definite' in batch). The box on two floor contacts may slide
    or turn about either contact: the least-energy velocity of (13) at rest is 0, at any mass."""
    import quasigrasp as qg

    if dim == 2:
        g = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]],
                            gravity=qg.Gravity(mass, [0, 1], [0, -9.81], inertia=0.5))
    else:
        g = qg.Grasp.spatial([[-1, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 1]] * 3,
                             gravity=qg.Gravity(mass, [0, 0, 1], [0, 0, -9.81], inertia=np.diag([0.5, 0.5, 0.5])))
    m = qg.predict_motion(g)
    assert m.status.value == "indeterminate" and m.velocity_tie_break == "least_kinetic_energy"
    assert np.abs(m.object_velocity).max() == 0.0
    factor = g.gravity.mass_factor(np.zeros(dim))
    ref = g.gravity.mass_matrix(np.zeros(dim))
    np.testing.assert_allclose(factor.T @ factor, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
