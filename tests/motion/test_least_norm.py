"""The hand-written NNLS and least-distance programs against scipy and brute force."""

from __future__ import annotations

import numpy as np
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
