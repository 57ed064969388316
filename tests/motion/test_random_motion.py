"""predict_motion on thousands of random grasps (planar and spatial, 1 to 10 contacts), checked
against the linear-programming theory of Section II and independent scipy oracles:
Theorem 2 (unique optimal q_dot), Theorem 4, Corollaries 5.1 and 5.2, duality, complementary
slackness, the least-norm / least-kinetic-energy tie-break, and invariance under reordering
the contacts and under a rigid motion of the whole grasp.

The random draws (see ``_gen.py``) are built so that near-ties are rare: constructed optima
have intensities >= 0.2 and slacks >= 0.1. The uniqueness oracle (range of each coordinate
of q_dot over the optimal face, 2 n_q scipy LPs) declares a width <= 1e-6 "unique" and
>= 1e-3 "not unique"; draws in between are skipped and counted (at most 1 %).
"""

from __future__ import annotations

import collections
import functools

import _gen as gen
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize, nnls

import quasigrasp as qg

N_MIX = 2000  # status counts, duality, complementarity, Corollary 5.1
N_INVARIANCE = 500  # reordering and rigid motion
N_ORACLE = 700  # Theorem 2 by the face-range oracle
FOS, IND, UNS, INF = "first_order_stable", "indeterminate", "unstable", "infeasible"


@functools.lru_cache(maxsize=1)
def mixture():
    draws = gen.mixture(20240601, N_MIX)
    return draws, [qg.predict_motion(d.grasp()) for d in draws]


def scale_of(d, m) -> float:
    s = 1.0 + np.abs(d.g).max() + np.abs(d.b).max(initial=0.0)
    if m.object_velocity is not None:
        s += np.abs(m.object_velocity).max()
    if m.contact_forces is not None:
        s += np.abs(m.contact_forces).max()
    return float(s)


def test_status_counts_all_four_statuses_occur_often():
    draws, results = mixture()
    counts = collections.Counter(m.status.value for m in results)
    by_dim = collections.Counter((d.dim, m.status.value) for d, m in zip(draws, results, strict=True))
    print(f"\nstatus counts over {N_MIX} random grasps: {dict(counts)}; by dimension: {dict(by_dim)}")
    for status in (FOS, IND, UNS, INF):
        assert counts[status] >= 0.12 * N_MIX, counts
        for dim in (2, 3):
            assert by_dim[(dim, status)] >= 0.03 * N_MIX, by_dim
    assert sum(d.n_c < d.n_q for d in draws) >= 200
    assert sum(not np.any(d.b) for d in draws) >= 0.25 * N_MIX


def test_constructed_draws_get_their_known_answer():
    draws, results = mixture()
    checked = collections.Counter()
    for d, m in zip(draws, results, strict=True):
        checked["stable" if d.kind == "stable" else m.status.value] += 1
        if d.expected is not None:
            checked["expected"] += 1
            assert m.status.value == d.expected, (d.kind, d.dim, d.n_c)
        s = scale_of(d, m)
        if d.kind == "stable":  # strictly complementary by construction: q0 and c0 are the answer
            np.testing.assert_allclose(m.object_velocity, d.q0, atol=1e-7 * s)
            if not d.extra["zero_b"]:  # with b = 0 and n_c > n_q the intensities need not be unique
                np.testing.assert_allclose(m.contact_forces, d.c0, atol=1e-7 * s)
        if m.status.value == INF:
            c = m.crushing_intensities
            assert c is not None and np.all(c >= -1e-12)
            np.testing.assert_allclose(d.w @ c, 0.0, atol=1e-8 * (1 + np.abs(c).max()))
            assert d.b @ c > 1e-9
        if m.status.value == UNS:
            t = m.unstable_twist
            assert t is not None
            assert np.all(d.w.T @ t >= -1e-8)
            assert d.g @ t > 1e-9
    # every branch above ran on many draws
    assert min(checked["expected"], checked["stable"], checked[INF], checked[UNS]) >= 200, checked


def test_optimal_outcomes_duality_complementarity_equilibrium_kinematics():
    draws, results = mixture()
    checked = 0
    for d, m in zip(draws, results, strict=True):
        if m.status.value not in (FOS, IND):
            continue
        checked += 1
        w, g, b = d.w, d.g, d.b
        q, c, x = m.object_velocity, m.contact_forces, m.lp_velocity
        s = scale_of(d, m)
        # strong duality: -g^T q_dot = theta_dot^T J_n^T c_n
        assert m.power == pytest.approx(-g @ q, rel=1e-9, abs=1e-9 * s)
        assert m.hand_power == pytest.approx(b @ c, rel=1e-9, abs=1e-9 * s)
        assert abs(m.power - m.hand_power) <= 1e-7 * s
        assert m.power_residual <= 1e-7
        # the optimum agrees with an independent solve of (13), (3')
        status, z, _ = gen.lp_velocity(w, g, b)
        assert status == "optimal"
        assert -g @ q == pytest.approx(z, abs=1e-7 * s)
        # dual feasibility: c >= 0, W c = -g
        assert np.all(c >= -1e-9 * s)
        np.testing.assert_allclose(w @ c, -g, atol=1e-7 * s)
        # primal feasibility (3') at the returned q_dot, complementary slackness at the LP vertex
        assert np.all(w.T @ q - b >= -1e-7 * s)
        assert np.all(w.T @ x - b >= -1e-7 * s)
        assert np.all(np.abs(c * (w.T @ x - b)) <= 1e-7 * s * s)
        assert np.all(np.abs(c * (w.T @ q - b)) <= 1e-7 * s * s)  # any optimal q_dot is complementary
        if m.status.value == IND:
            assert m.corollary_5_2 is True
            dirs = m.free_directions
            assert dirs is not None and dirs.shape[1] >= 1
            w_ac = w[:, list(m.active_contacts)]
            np.testing.assert_allclose(w_ac.T @ dirs, 0.0, atol=1e-7)
    assert checked >= 0.3 * N_MIX


def test_corollary_5_1_fewer_than_n_q_contacts_is_never_first_order_stable():
    draws, results = mixture()
    few = [(d, m) for d, m in zip(draws, results, strict=True) if d.n_c < d.n_q]
    assert len(few) >= 200
    assert {m.status.value for _, m in few} >= {IND, UNS}
    for d, m in few:
        assert m.status.value != FOS, (d.dim, d.n_c)
    # more generally: rank(W_n) < n_q never gives a unique q_dot
    for d, m in zip(draws, results, strict=True):
        if np.linalg.matrix_rank(d.w, tol=1e-9) < d.n_q:
            assert m.status.value != FOS


def test_status_unchanged_when_contacts_are_reordered():
    draws, results = mixture()
    rng = np.random.default_rng(7)
    for d, m in zip(draws[:N_INVARIANCE], results[:N_INVARIANCE], strict=True):
        for _ in range(2):
            order = rng.permutation(d.n_c)
            mp = qg.predict_motion(d.grasp(order))
            assert mp.status is m.status, (d.kind, d.dim, d.n_c, order)
            s = scale_of(d, m)
            if m.status.value in (FOS, IND):
                np.testing.assert_allclose(mp.object_velocity, m.object_velocity, atol=1e-7 * s)
                assert mp.power == pytest.approx(m.power, abs=1e-7 * s)
            if d.kind == "stable" and not d.extra["zero_b"]:  # intensities unique
                np.testing.assert_allclose(mp.contact_forces, m.contact_forces[order], atol=1e-7 * s)


def test_status_unchanged_under_rigid_motion_of_the_whole_grasp():
    draws, results = mixture()
    rng = np.random.default_rng(8)
    for d, m in zip(draws[:N_INVARIANCE], results[:N_INVARIANCE], strict=True):
        rot = gen.random_rotation(rng, d.dim)
        shift = rng.uniform(-3, 3, size=d.dim)
        mm = qg.predict_motion(d.moved(rot, shift))
        assert mm.status is m.status, (d.kind, d.dim, d.n_c)
        s = scale_of(d, m)
        if m.status.value in (FOS, IND):
            # twists about the moved reference point, in the rotated frame
            np.testing.assert_allclose(mm.object_velocity, gen.twist_rotation(rot) @ m.object_velocity,
                                       atol=1e-7 * s)
        if d.kind == "stable" and not d.extra["zero_b"]:
            np.testing.assert_allclose(mm.contact_forces, m.contact_forces, atol=1e-7 * s)


def test_theorem_2_first_order_stable_exactly_when_optimal_velocity_unique():
    draws, results = mixture()
    verdicts = collections.Counter()
    ambiguous = 0
    for d, m in zip(draws[:N_ORACLE], results[:N_ORACLE], strict=True):
        status, z, _ = gen.lp_velocity(d.w, d.g, d.b)
        if status == "infeasible":
            assert m.status.value == INF
            continue
        if status == "unbounded":  # Theorem 4
            assert m.status.value == UNS
            continue
        assert m.status.value in (FOS, IND)
        unique = gen.uniqueness_oracle(d.w, d.g, d.b, z)
        if unique is None:
            ambiguous += 1
            continue
        verdicts[unique] += 1
        assert (m.status.value == FOS) == unique, (d.kind, d.dim, d.n_c, unique)
    print(f"\nTheorem 2 oracle over {N_ORACLE} draws: unique/not {dict(verdicts)}, ambiguous {ambiguous}")
    assert ambiguous <= 0.01 * N_ORACLE
    assert verdicts[True] >= 80 and verdicts[False] >= 80, verdicts


# ----------------------------------------------------------------- the tie-break
def face_minimum(w, g, b, z, metric, x0):
    """Independent: argmin q^T M q over the optimal face {W^T q >= b, -g^T q = z} by SLSQP
    (restarted from its own answer, which cures most early stops)."""
    cons = [{"type": "ineq", "fun": lambda q: w.T @ q - b, "jac": lambda q: w.T},
            {"type": "eq", "fun": lambda q: np.array([z + g @ q]), "jac": lambda q: g[None, :]}]
    x = x0
    for _ in range(2):
        res = minimize(lambda q: q @ metric @ q, x, jac=lambda q: 2 * metric @ q, constraints=cons,
                       method="SLSQP", options={"ftol": 1e-15, "maxiter": 300})
        x = res.x
    return x


def kkt_residual(w, g, b, z, metric, q, tol):
    """Least-norm optimality of q on the face: M q in the cone of the active constraint normals
    (rows of W^T tight at q, and g for the face's objective row), by NNLS."""
    tight = w.T @ q - b <= tol
    normals = np.hstack([w[:, tight], g[:, None], -g[:, None]])
    _lam, res = nnls(normals, metric @ q)
    return res


def mass_matrix(mass: float, com: np.ndarray, inertia) -> np.ndarray:
    """0.5 q^T M q = 0.5 m |v + w x c|^2 + 0.5 w^T I w, twists about the origin."""
    if com.shape[0] == 2:
        a = np.array([[1.0, 0.0, -com[1]], [0.0, 1.0, com[0]]])
        return mass * a.T @ a + np.diag([0.0, 0.0, float(inertia)])
    cx = np.array([[0, -com[2], com[1]], [com[2], 0, -com[0]], [-com[1], com[0], 0]])
    a = np.hstack([np.eye(3), -cx])
    out = mass * a.T @ a
    out[3:, 3:] += inertia
    return out


def check_tie_break(w, g, b, m, metric):
    status, z, x0 = gen.lp_velocity(w, g, b)
    assert status == "optimal"
    q = m.object_velocity
    s = 1.0 + np.abs(q).max() + np.abs(x0).max()
    assert -g @ q == pytest.approx(z, abs=1e-8 * s)  # on the optimal face
    assert np.all(w.T @ q - b >= -1e-8 * s)
    # exact certificate: the KKT conditions of min q^T M q on the face hold at q
    assert kkt_residual(w, g, b, z, metric, q, 1e-7 * s) <= 1e-7 * s
    # and an independent QP solution is no better
    ref = face_minimum(w, g, b, z, metric, x0)
    e_lib, e_ref = q @ metric @ q, ref @ metric @ ref
    ref_ok = (np.all(w.T @ ref - b >= -1e-8 * s) and abs(g @ ref + z) <= 1e-8 * s
              and kkt_residual(w, g, b, z, metric, ref, 1e-6 * s) <= 1e-6 * s)
    if ref_ok:  # SLSQP converged: the (unique, M > 0) minimiser must agree
        assert abs(np.sqrt(e_lib) - np.sqrt(e_ref)) <= 1e-5 * s
        np.testing.assert_allclose(q, ref, atol=1e-5 * s)
    else:
        assert e_lib <= e_ref + 1e-9 * s * s
    return bool(ref_ok)


def test_indeterminate_velocity_is_the_least_norm_point_of_the_optimal_face():
    rng = np.random.default_rng(11)
    done = 0
    for i in range(120):
        d = gen.random_draw(rng, "indeterminate", dim=2 + i % 2, zero_b=i % 6 == 0)
        m = qg.predict_motion(d.grasp())
        assert m.status.value == IND
        assert m.velocity_tie_break == "least_norm"
        done += check_tie_break(d.w, d.g, d.b, m, np.eye(d.n_q))
    assert done >= 110


def test_indeterminate_velocity_is_the_least_kinetic_energy_point_when_inertia_is_given():
    rng = np.random.default_rng(12)
    done = 0
    for i in range(80):
        dim = 2 + i % 2
        # a single supporting contact: its wrench is a pure force, so gravity can produce g_ext
        d = gen.random_draw(rng, "indeterminate", dim=dim, zero_b=False, k=1 if dim == 3 else None)
        f, mom = d.g[:dim], d.g[dim:]
        if dim == 2:
            com = mom[0] * np.array([f[1], -f[0]]) / (f @ f)
            inertia = float(rng.uniform(0.05, 1.0))
        else:
            com = np.cross(f, mom) / (f @ f)
            a = rng.normal(size=(3, 3))
            inertia = a @ a.T + 0.1 * np.eye(3)
        mass = float(rng.uniform(0.5, 3.0))
        grav = qg.Gravity(mass, com, f / mass, inertia=inertia)
        build = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
        grasp = build(d.points, d.normals, gravity=grav, hand_velocity=d.hand_velocity)
        np.testing.assert_allclose(grasp.external_wrench, d.g, atol=1e-9 * (1 + np.abs(d.g).max()))
        m = qg.predict_motion(grasp)
        assert m.status.value == IND
        assert m.velocity_tie_break == "least_kinetic_energy"
        metric = mass_matrix(mass, com, inertia)
        np.testing.assert_allclose(grasp.mass_matrix, metric, rtol=1e-9, atol=1e-12)
        done += check_tie_break(d.w, d.g, d.b, m, metric)
        # the Euclidean tie-break is still available and generally differs
        mn = qg.predict_motion(grasp, tie_break="norm")
        check_tie_break(d.w, d.g, d.b, mn, np.eye(d.n_q))
    assert done >= 40  # SLSQP converges on most draws; the KKT certificate covers all 80


@settings(derandomize=True, max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), dim=st.sampled_from([2, 3]), kind=st.sampled_from(gen.KINDS))
def test_hypothesis_draws_reorder_and_move(seed, dim, kind):
    rng = np.random.default_rng(seed)
    d = gen.random_draw(rng, kind, dim=dim)
    m = qg.predict_motion(d.grasp())
    if d.expected is not None:
        assert m.status.value == d.expected
    assert qg.predict_motion(d.grasp(rng.permutation(d.n_c))).status is m.status
    rot = gen.random_rotation(rng, dim)
    assert qg.predict_motion(d.moved(rot, rng.normal(size=dim))).status is m.status


# ----------------------------------------------------------------- solver robustness
W_UNKNOWN = [[0.98, 0.52, -0.63, 0.23, -0.94], [-0.21, -0.86, 0.78, -0.97, -0.35], [0.52, 0.07, 0.83, 0.21, -0.8]]
G_UNKNOWN = [-0.59, 0.25, 1.33]
B_UNKNOWN = [-0.36, -0.42, -2.22, -1.67, 0.0]


def test_unbounded_velocity_formulation_is_unstable_zero_hand_velocity():
    g = qg.Grasp.from_matrices(W_UNKNOWN, G_UNKNOWN)
    assert gen.lp_velocity(np.array(W_UNKNOWN), np.array(G_UNKNOWN), np.zeros(5))[0] == "unbounded"
    assert qg.predict_motion(g).status.value == UNS


def test_unbounded_velocity_formulation_is_unstable_with_hand_velocity():
    assert gen.lp_velocity(np.array(W_UNKNOWN), np.array(G_UNKNOWN), np.array(B_UNKNOWN))[0] == "unbounded"
    g = qg.Grasp.from_matrices(W_UNKNOWN, G_UNKNOWN, B_UNKNOWN)
    assert qg.predict_motion(g).status.value == UNS
