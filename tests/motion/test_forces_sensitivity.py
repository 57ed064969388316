"""Force indeterminacy (Section IV-A), eq (40) intensities from joint torques, and the
sensitivities eq (14), (16) with a finite-difference check on random grasps."""

from __future__ import annotations

import math

import _gen as gen
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

import quasigrasp as qg
from quasigrasp.motion.forces import force_indeterminacy, intensities_from_torques
from quasigrasp.motion.sensitivity import motion_sensitivity

HYP = settings(derandomize=True, max_examples=20, deadline=None)
MASS, G0 = 2.0, 9.81
WEIGHT = MASS * G0


def floor3(xc: float, **kw) -> qg.Grasp:
    return qg.Grasp.planar([[-1, 0], [0, 0], [1, 0]], [[0, 1]] * 3,
                           gravity=qg.Gravity(MASS, [xc, 1.0], [0, -G0]), **kw)


def corner(alpha: float = 0.4) -> qg.Grasp:
    return qg.Grasp.planar([[-1, 0], [1, 0], [-1, 0.5]], [[0, 1], [0, 1], [1, 0]],
                           gravity=qg.Gravity(MASS, [0, 1], G0 * np.array([-math.sin(alpha), -math.cos(alpha)])))


CUBE_POINTS = [[0.2, 0.2, 0.0], [0.8, 0.3, 0.0], [0.4, 0.8, 0.0], [0.0, 0.3, 0.3], [0.0, 0.7, 0.8], [0.5, 0.0, 0.5]]
CUBE_NORMALS = [[0, 0, 1.0]] * 3 + [[1.0, 0, 0]] * 2 + [[0, 1.0, 0]]


def cube_corner() -> qg.Grasp:
    acc = -G0 * np.array([0.3, 0.2, 1.0]) / np.linalg.norm([0.3, 0.2, 1.0])
    return qg.Grasp.spatial(CUBE_POINTS, CUBE_NORMALS, gravity=qg.Gravity(MASS, [0.5, 0.5, 0.5], acc))


# ----------------------------------------------------------------- force indeterminacy
@pytest.mark.parametrize("xc,lower,upper", [
    # c1 = c3 (moments about the middle contact), c1 + c2 + c3 = W
    (0.0, [0, 0, 0], [0.5, 1.0, 0.5]),
    # c3 = c1 + W/2, c2 = W/2 - 2 c1:  c1 in [0, W/4], c2 in [0, W/2], c3 in [W/2, 3W/4]
    (0.5, [0, 0, 0.5], [0.25, 0.5, 0.75]),
])
def test_three_collinear_floor_contacts_intensity_ranges_by_hand(xc, lower, upper):
    g = floor3(xc)
    m = qg.predict_motion(g)
    fa = force_indeterminacy(g, m)
    assert fa.unique is False
    # W = [(0, 1, -1), (0, 1, 0), (0, 1, 1)] has rank 2: a one-dimensional null space (1, -2, 1)
    assert fa.null_dimension == 1
    np.testing.assert_allclose(fa.lower, WEIGHT * np.array(lower), atol=1e-9 * WEIGHT)
    np.testing.assert_allclose(fa.upper, WEIGHT * np.array(upper), atol=1e-9 * WEIGHT)
    assert np.all(fa.lower - 1e-9 <= m.contact_forces) and np.all(m.contact_forces <= fa.upper + 1e-9)


@pytest.mark.parametrize("build", [corner, cube_corner])
def test_corner_intensities_are_unique(build):
    g = build()
    m = qg.predict_motion(g)
    fa = force_indeterminacy(g, m)
    assert fa.unique is True
    np.testing.assert_allclose(fa.lower, fa.upper)
    np.testing.assert_allclose(fa.lower, np.linalg.solve(g.wrench_matrix, -g.external_wrench), rtol=1e-9)


def test_two_floor_contacts_forces_unique_even_though_velocity_is_not():
    g = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1]] * 2, gravity=qg.Gravity(MASS, [0.3, 1], [0, -G0]))
    m = qg.predict_motion(g)
    assert m.status.value == "indeterminate"
    assert m.active_contacts_independent is True  # Corollary 5.3
    assert force_indeterminacy(g, m).unique is True
    # moments about the COM (0.3 from the middle, supports 1 away): c1 = W (1 - 0.3) / 2, c2 = W (1 + 0.3) / 2
    np.testing.assert_allclose(m.contact_forces, [WEIGHT * 0.35, WEIGHT * 0.65], rtol=1e-9)


def test_force_indeterminacy_has_no_answer_without_equilibrium():
    g = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1]] * 2, gravity=qg.Gravity(MASS, [0, 1], [-1.0, -G0]))
    m = qg.predict_motion(g)
    assert m.status.value == "unstable"
    fa = force_indeterminacy(g, m)
    assert fa.unique is None  # the floor cannot balance the sideways pull (-1, 0): no intensities at all
    assert m.contact_forces is None


def test_random_zero_hand_velocity_intensity_ranges_match_scipy():
    """b = 0 and g = -W c0 with c0 > 0 on every contact, n_c > n_q: the intensities form a
    polytope {c >= 0 : W c = -g} of positive dimension; its ranges by scipy."""
    rng = np.random.default_rng(5)
    for i in range(30):
        dim = 2 + i % 2
        n_q = 3 if dim == 2 else 6
        n_c = int(rng.integers(n_q + 1, 11))
        p = rng.uniform(-1, 1, size=(n_c, dim))
        n = gen.unit_rows(rng.normal(size=(n_c, dim)))
        w = gen.wrench_matrix(p, n)
        c0 = rng.uniform(0.2, 1.0, size=n_c)
        g_ext = -w @ c0
        build = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
        grasp = build(p, n, external_wrench=g_ext)
        m = qg.predict_motion(grasp)
        fa = force_indeterminacy(grasp, m)
        assert fa.unique is False
        for j in range(n_c):
            e = np.zeros(n_c)
            e[j] = 1
            lo = linprog(e, A_eq=w, b_eq=-g_ext, bounds=[(0, None)] * n_c, method="highs")
            hi = linprog(-e, A_eq=w, b_eq=-g_ext, bounds=[(0, None)] * n_c, method="highs")
            assert lo.status == 0
            assert fa.lower[j] == pytest.approx(lo.fun, abs=1e-7)
            if hi.status == 3:
                assert fa.upper[j] == np.inf
            else:
                assert fa.upper[j] == pytest.approx(-hi.fun, abs=1e-7 * (1 + abs(hi.fun)))
            assert fa.lower[j] - 1e-9 <= c0[j] <= fa.upper[j] + 1e-9


# ----------------------------------------------------------------- eq (40)
@pytest.mark.parametrize("build", [corner, cube_corner])
def test_eq40_square_w_recovers_intensities_and_all_torques(build):
    rng = np.random.default_rng(3)
    base = build()
    n_c = base.n_c
    jn = rng.normal(size=(n_c, n_c + 2))
    theta_dot = np.zeros(n_c + 2)
    g = qg.Grasp.from_matrices(base.wrench_matrix, base.external_wrench, jn @ theta_dot,
                               normal_jacobian=jn, joint_velocity=theta_dot)
    c_known = np.linalg.solve(base.wrench_matrix, -base.external_wrench)
    grav_t = rng.normal(size=n_c + 2)
    sol = intensities_from_torques(g, [float("nan")] * (n_c + 2), gravity_torques=grav_t)
    assert sol.unique and sol.nonnegative and sol.residual < 1e-9
    np.testing.assert_allclose(sol.contact_forces, c_known, rtol=1e-9)
    np.testing.assert_allclose(sol.joint_torques, jn.T @ c_known + grav_t, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(sol.contact_forces, qg.predict_motion(g).contact_forces, rtol=1e-9)


@HYP
@given(c2=st.floats(0.0, WEIGHT), g2=st.floats(-3.0, 3.0))
def test_eq40_one_joint_torque_pins_down_collinear_floor_intensities(c2, g2):
    """Three fingers (J_n = I) hold the box on three collinear points: the middle finger's
    torque tau_2 = c_2 + G_2 fixes c_2, moment balance then gives c_1 = c_3 = (W - c_2)/2."""
    base = floor3(0.0)
    g = qg.Grasp.from_matrices(base.wrench_matrix, base.external_wrench, normal_jacobian=np.eye(3),
                               joint_velocity=np.zeros(3))
    grav_t = np.array([0.0, g2, 0.0])
    nan = float("nan")
    sol = intensities_from_torques(g, [nan, c2 + g2, nan], gravity_torques=grav_t)
    assert sol.unique and sol.residual < 1e-9 and sol.nonnegative
    expected = np.array([(WEIGHT - c2) / 2, c2, (WEIGHT - c2) / 2])
    np.testing.assert_allclose(sol.contact_forces, expected, atol=1e-9 * WEIGHT)
    np.testing.assert_allclose(sol.joint_torques, expected + grav_t, atol=1e-9 * WEIGHT)


def test_eq40_without_torques_is_not_unique_and_tension_is_flagged():
    base = floor3(0.0)
    g = qg.Grasp.from_matrices(base.wrench_matrix, base.external_wrench, normal_jacobian=np.eye(3),
                               joint_velocity=np.zeros(3))
    nan = float("nan")
    assert intensities_from_torques(g, [nan, nan, nan]).unique is False
    pulled = intensities_from_torques(g, [nan, 1.5 * WEIGHT, nan])  # more than the weight: c1 = c3 < 0
    assert pulled.unique and not pulled.nonnegative
    np.testing.assert_allclose(pulled.contact_forces, [-0.25 * WEIGHT, 1.5 * WEIGHT, -0.25 * WEIGHT])


# ----------------------------------------------------------------- sensitivities (14), (16)
@pytest.mark.parametrize("build", [corner, cube_corner])
def test_square_nonsingular_w_sensitivities_are_eq_14_and_16(build):
    rng = np.random.default_rng(4)
    base = build()
    n_c = base.n_c
    jn = rng.normal(size=(n_c, 4))
    g = qg.Grasp.from_matrices(base.wrench_matrix, base.external_wrench, normal_jacobian=jn,
                               joint_velocity=np.zeros(4))
    m = qg.predict_motion(g)
    assert m.status.value == "first_order_stable"
    s = motion_sensitivity(g, m)
    w = base.wrench_matrix
    assert s.valid and s.square
    np.testing.assert_allclose(s.velocity_per_hand_velocity, np.linalg.inv(w.T), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(s.force_per_external_wrench, -np.linalg.inv(w), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(s.velocity_per_joint_velocity, np.linalg.inv(w.T) @ jn, rtol=1e-9, atol=1e-12)


def test_random_square_first_order_stable_sensitivities():
    rng = np.random.default_rng(6)
    for i in range(40):
        dim = 2 + i % 2
        d = gen.random_draw(rng, "stable", dim=dim, n_c=3 if dim == 2 else 6, zero_b=i % 3 == 0)
        m = qg.predict_motion(d.grasp())
        assert m.status.value == "first_order_stable"
        s = motion_sensitivity(d.grasp(), m)
        assert s.square
        np.testing.assert_allclose(s.velocity_per_hand_velocity, np.linalg.inv(d.w.T), atol=1e-8)
        np.testing.assert_allclose(s.force_per_external_wrench, -np.linalg.inv(d.w), atol=1e-8)


def test_no_sensitivity_for_indeterminate_motion():
    g = floor3(0.0)
    s = motion_sensitivity(g, qg.predict_motion(g))
    assert not s.valid and s.velocity_per_hand_velocity is None and s.force_per_external_wrench is None


@HYP
@given(seed=st.integers(0, 2**32 - 1), dim=st.sampled_from([2, 3]))
def test_finite_difference_of_q_dot_and_forces_on_random_stable_grasps(seed, dim):
    """n_c > n_q, nondegenerate (slacks >= 0.1, intensities >= 0.2): the prediction is linear
    in b and g_ext nearby, so a finite difference equals the reported sensitivity."""
    rng = np.random.default_rng(seed)
    n_q = 3 if dim == 2 else 6
    d = gen.random_draw(rng, "stable", dim=dim, n_c=int(rng.integers(n_q + 1, 11)), zero_b=False)
    grasp = d.grasp()
    m = qg.predict_motion(grasp)
    assert m.status.value == "first_order_stable"
    s = motion_sensitivity(grasp, m)
    assert s.valid and not s.square
    assert "degenerate" not in s.message
    h = 1e-4
    db = h * rng.normal(size=d.n_c)
    mb = qg.predict_motion(d.with_b(d.b + db).grasp())
    assert mb.status.value == "first_order_stable"
    np.testing.assert_allclose(mb.object_velocity - m.object_velocity, s.velocity_per_hand_velocity @ db,
                               atol=1e-9)
    dg = h * rng.normal(size=n_q)
    mg = qg.predict_motion(grasp.with_changes(external_wrench=grasp.external_wrench + dg))
    assert mg.status.value == "first_order_stable"
    np.testing.assert_allclose(mg.contact_forces - m.contact_forces, s.force_per_external_wrench @ dg, atol=1e-9)
    np.testing.assert_allclose(mg.object_velocity, m.object_velocity, atol=1e-9)  # q_dot does not see g_ext
