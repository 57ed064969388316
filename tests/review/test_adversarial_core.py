"""Adversarial, degenerate and cross-checking tests of the core mathematics (review).

Every answer of ``predict_motion`` / ``form_closure`` / ``strong_force_closure`` is compared
with independent computations written here with ``scipy.optimize.linprog`` (face-range LPs
for the uniqueness of q_dot, KKT checks of the forces), with the classical enumeration, the
batch kernels, the fast engine, permuted contacts, rigidly moved and rescaled grasps.

Tests marked ``regression`` document bugs found in review (then xfail) and since fixed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linprog, minimize
from scipy.spatial.transform import Rotation

import quasigrasp as qg
from quasigrasp.batch_kernels import form_closure_batch, predict_motion_batch, strong_force_closure_batch
from quasigrasp.motion.forces import force_indeterminacy
from quasigrasp.motion.sensitivity import motion_sensitivity
from quasigrasp.reproduction.paper import TABLE_TWO, figure_five, figure_four, table_one_grasp, table_two_grasp

FREE = (None, None)


# ----------------------------------------------------------------------------- independent reference
def ref_status(w, g, b, length=None, tol=1e-8):
    """Status of (13), (3') by scipy: feasibility, boundedness, then the range of every q_dot
    component over the optimal face (unique iff every range is a point). Returns (status, lo, hi)."""
    w = np.array(w, float)
    g = np.array(g, float)
    b = np.array(b, float)
    n_q = w.shape[0]
    nf = 2 if n_q == 3 else 3
    if length is None:
        fm, mm = np.abs(w[:nf]).max(), np.abs(w[nf:]).max()
        length = mm / fm if mm > 1e-12 * fm else 1.0
    d = np.ones(n_q)
    d[nf:] = 1.0 / length
    w = d[:, None] * w
    g = d * g
    g = g / (np.abs(g).max() or 1.0)
    vs = np.abs(b).max() or 1.0
    b = b / vs
    bounds = [FREE] * n_q
    if linprog(np.zeros(n_q), A_ub=-w.T, b_ub=-b, bounds=bounds, method="highs").status == 2:
        return "infeasible", None, None
    ray = linprog(-g, A_ub=-w.T, b_ub=np.zeros(w.shape[1]), bounds=[(-1, 1)] * n_q, method="highs")
    if ray.status == 0 and -ray.fun > 1e-9:  # a feasible descent direction: (13) unbounded
        return "unstable", None, None
    r = linprog(-g, A_ub=-w.T, b_ub=-b, bounds=bounds, method="highs")
    assert r.status == 0, r.message
    a_ub = np.vstack([-w.T, -g[None]])
    b_ub = np.concatenate([-b, [r.fun + tol * (1 + abs(r.fun))]])
    lo, hi = np.zeros(n_q), np.zeros(n_q)
    for k in range(n_q):
        e = np.eye(n_q)[k]
        r1 = linprog(e, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
        r2 = linprog(-e, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
        lo[k] = r1.fun if r1.status == 0 else -np.inf
        hi[k] = -r2.fun if r2.status == 0 else np.inf
    unique = bool(np.all(np.isfinite(lo) & np.isfinite(hi)) and np.all(hi - lo <= 1e-5))
    return ("first_order_stable" if unique else "indeterminate"), lo * vs * d, hi * vs * d


def check_kkt(grasp, m, rtol=1e-7):
    """c >= 0, W c = -g, W^T q - b >= 0, complementarity; all relative to the data's size."""
    w, g, b = grasp.wrench_matrix, grasp.external_wrench, grasp.hand_normal_velocity
    q, c = m.object_velocity, m.contact_forces
    fs = 1.0 + np.abs(g).max() + np.abs(c).max()
    vs = 1.0 + np.abs(b).max() + np.abs(w.T @ q).max()
    assert c.min() >= -rtol * fs
    assert np.abs(w @ c + g).max() <= rtol * fs * (1 + np.abs(w).max())
    slack = w.T @ q - b
    assert slack.min() >= -rtol * vs
    assert np.abs(slack * c).max() <= rtol * fs * vs


def random_integer_grasp(rng, dim, inertia=False):
    n = int(rng.integers(1, 7 if dim == 2 else 9))
    pts = rng.integers(-2, 3, (n, dim)).astype(float)
    nrm = rng.integers(-1, 2, (n, dim)).astype(float)
    nrm[np.all(nrm == 0, axis=1)] = np.eye(dim)[-1]
    hv = rng.integers(-1, 2, (n, dim)).astype(float) * (rng.random() < 0.5)
    com = rng.integers(-1, 2, dim).astype(float)
    acc = rng.integers(-2, 3, dim).astype(float) if rng.random() < 0.85 else np.zeros(dim)
    inert = (1.0 if dim == 2 else np.eye(3)) if inertia else None
    return pts, nrm, hv, com, acc, inert


def make(dim, pts, nrm, **kw):
    return (qg.Grasp.planar if dim == 2 else qg.Grasp.spatial)(pts, nrm, **kw)


def batch_status(g):
    """The batch kernel on one grasp, as `quasigrasp batch --fast` calls it (moments about the
    grasp's centre; the status does not depend on the point, twists come back with S^T)."""
    w, gx, b, length, _ = g.centered_arrays()
    return predict_motion_batch(w[None], gx[None], b[None], length_scale=None if length is None else [length])


# ----------------------------------------------------------------------------- cross-checks that pass
@pytest.mark.parametrize("dim,seed,count", [(2, 11, 70), (3, 12, 40)])
def test_random_degenerate_grasps_agree_with_independent_methods(dim, seed, count):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        pts, nrm, hv, com, acc, _ = random_integer_grasp(rng, dim)
        g = make(dim, pts, nrm, gravity=qg.Gravity(1.5, com, acc), hand_velocity=hv)
        w_c, g_c, b_c, length, shift = g.centered_arrays()  # the oracle sees the normalised problem too
        m = qg.predict_motion(g)
        ref, lo, hi = ref_status(w_c, g_c, b_c, length)
        assert m.status.value == ref, (pts, nrm, hv, com, acc)
        assert qg.classical_motion(g).status.value == ref
        mb = batch_status(g)
        assert mb.status_names()[0] == ref
        perm = rng.permutation(g.n_c)
        mp = qg.predict_motion(g.permuted(perm))
        assert mp.status == m.status
        if m.object_velocity is None:
            continue
        check_kkt(g, m)
        np.testing.assert_allclose(mp.object_velocity, m.object_velocity, atol=1e-7)
        # the oracle and the kernel work with twists about the grasp's centre: q_c = S^-T q
        q_c = np.linalg.solve(shift.T, m.object_velocity)
        if m.status.value == "first_order_stable":
            np.testing.assert_allclose(mb.object_velocity[0], q_c, atol=1e-7)
        # q_dot lies in the independent optimal face box
        assert np.all(q_c >= lo - 1e-6) and np.all(q_c <= hi + 1e-6)
        if m.status.value == "first_order_stable":
            np.testing.assert_allclose(q_c, 0.5 * (lo + hi), atol=1e-6)
            if force_indeterminacy(g, m).unique:
                np.testing.assert_allclose(mp.contact_forces, m.contact_forces[perm], atol=1e-7)


def _least_metric_optimal(g, metric):
    w, gg, b = g.wrench_matrix, g.external_wrench, g.hand_normal_velocity
    r = linprog(-gg, A_ub=-w.T, b_ub=-b, bounds=[FREE] * g.n_q, method="highs")
    z = r.fun
    cons = [{"type": "ineq", "fun": lambda x: w.T @ x - b, "jac": lambda x: w.T},
            {"type": "ineq", "fun": lambda x: np.array([z + gg @ x]), "jac": lambda x: gg[None]}]
    s = minimize(lambda x: x @ metric @ x, r.x, jac=lambda x: 2 * metric @ x, constraints=cons, method="SLSQP",
                 options={"ftol": 1e-14, "maxiter": 500})
    return s.fun


@pytest.mark.parametrize("dim,seed", [(2, 21), (3, 22)])
def test_indeterminate_tie_break_is_least_norm_or_least_energy(dim, seed):
    rng = np.random.default_rng(seed)
    checked = 0
    while checked < 12:
        pts, nrm, hv, com, acc, inert = random_integer_grasp(rng, dim, inertia=rng.random() < 0.5)
        g = make(dim, pts, nrm, gravity=qg.Gravity(1.0, com, acc, inertia=inert), hand_velocity=hv)
        m = qg.predict_motion(g)
        if m.status.value != "indeterminate":
            continue
        checked += 1
        metric = g.mass_matrix if inert is not None else np.eye(g.n_q)
        assert m.velocity_tie_break == ("least_kinetic_energy" if inert is not None else "least_norm")
        check_kkt(g, m)
        best = _least_metric_optimal(g, metric)
        q = m.object_velocity
        assert q @ metric @ q <= best + 1e-6 * (1 + best)


def _rotation(rng, dim):
    if dim == 2:
        t = rng.uniform(0, 2 * np.pi)
        return np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    return Rotation.random(random_state=int(rng.integers(1 << 30))).as_matrix()


@pytest.mark.parametrize("dim,seed,count", [(2, 31, 60), (3, 32, 40)])
def test_rigid_motion_and_units_do_not_change_answers(dim, seed, count):
    """Rotate, translate (by at most 100 object sizes) and rescale lengths and forces."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        pts, nrm, hv, com, acc, _ = random_integer_grasp(rng, dim)
        rot = _rotation(rng, dim)
        s = 10.0 ** rng.integers(-6, 5)
        f = 10.0 ** rng.integers(-6, 7)
        t = rng.normal(size=dim) * 30 * s
        g = make(dim, pts, nrm, gravity=qg.Gravity(1.0, com, acc), hand_velocity=hv)
        g2 = make(dim, (pts @ rot.T) * s + t, nrm @ rot.T, gravity=qg.Gravity(f, (com @ rot.T) * s + t, acc @ rot.T),
                  hand_velocity=(hv @ rot.T) * s)
        m, m2 = qg.predict_motion(g), qg.predict_motion(g2)
        assert m2.status == m.status
        assert qg.predict_motion(g2, engine="fast").status == m.status
        assert qg.classical_motion(g2).status == m.status
        assert batch_status(g2).status_names()[0] == m.status.value
        fc, fc2 = qg.form_closure(g), qg.form_closure(g2)
        assert fc.form_closure == fc2.form_closure
        assert abs(fc.measure - fc2.measure) <= 1e-7
        w2, gx2, _, l2, _ = g2.centered_arrays()
        length = None if l2 is None else [l2]
        assert bool(form_closure_batch(w2[None], length_scale=length)[0][0]) == fc.form_closure
        sf = qg.strong_force_closure(g, per_contact=False).strong_force_closure
        assert qg.strong_force_closure(g2, per_contact=False).strong_force_closure == sf
        sfb = strong_force_closure_batch(w2[None], gx2[None], length_scale=length)
        assert bool(sfb[0][0]) == sf
        if m.status.value == "first_order_stable" and force_indeterminacy(g, m).unique:
            np.testing.assert_allclose(m2.contact_forces, f * m.contact_forces,
                                       atol=1e-7 * f * (1 + np.abs(m.contact_forces).max()))


@pytest.mark.parametrize("dim,n_c", [(2, 30), (3, 20), (2, 4), (3, 7)])
def test_form_closure_grasp_follows_a_rigid_hand_motion(dim, n_c):
    """A rigid hand motion (every finger moves with one twist, b = W^T t) of a form-closure
    grasp moves the object with that twist, uniquely, whatever the units or roundoff in b."""
    rng = np.random.default_rng(40 + n_c)
    done = 0
    for _ in range(400):
        if dim == 2:
            th = rng.uniform(0, 2 * np.pi, n_c)
            p = np.c_[np.cos(th), np.sin(th)]
        else:
            p = rng.normal(size=(n_c, 3))
            p /= np.linalg.norm(p, axis=1)[:, None]
        nrm = -p + 0.6 * rng.normal(size=p.shape)
        s, f = 10.0 ** rng.integers(-6, 5), 10.0 ** rng.integers(-6, 7)
        g0 = make(dim, p * s, nrm, external_wrench=np.zeros(3 * (dim - 1)))
        if not qg.form_closure(g0).form_closure:
            continue
        twist = rng.normal(size=g0.n_q)
        twist[:dim] *= s
        b = g0.wrench_matrix.T @ twist
        b = b * (1 + 1e-15 * rng.normal(size=n_c))
        gw = rng.normal(size=g0.n_q) * f
        gw[dim:] *= s
        g = make(dim, p * s, nrm, external_wrench=gw, hand_normal_velocity=b)
        for engine in ("highs", "fast"):
            m = qg.predict_motion(g, engine=engine)
            assert m.status.value == "first_order_stable"
            np.testing.assert_allclose(m.object_velocity, twist, rtol=1e-6, atol=1e-9 * np.abs(twist).max())
        mb = batch_status(g)
        assert mb.status_names()[0] == "first_order_stable"
        shift = g.centered_arrays()[4]  # the kernel's twist is about the grasp's centre
        np.testing.assert_allclose(shift.T @ mb.object_velocity[0], twist, rtol=1e-6,
                                   atol=1e-9 * np.abs(twist).max())
        done += 1
        if done == 3:
            break
    assert done == 3


def test_matrix_form_equals_contact_form():
    rng = np.random.default_rng(50)
    compared = 0
    for _ in range(40):
        dim = 2 if rng.random() < 0.6 else 3
        pts, nrm, hv, com, acc, _ = random_integer_grasp(rng, dim)
        g = make(dim, pts, nrm, gravity=qg.Gravity(1.0, com, acc), hand_velocity=hv)
        gm = qg.Grasp.from_matrices(g.wrench_matrix, g.external_wrench, g.hand_normal_velocity)
        m, mm = qg.predict_motion(g), qg.predict_motion(gm)
        assert m.status == mm.status
        if m.status.value in ("first_order_stable", "indeterminate"):
            # the same LP and, without inertia, the same least-norm tie-break: the same q_dot
            assert m.velocity_tie_break == mm.velocity_tie_break
            np.testing.assert_allclose(m.object_velocity, mm.object_velocity, atol=1e-8)
            compared += 1
        assert qg.form_closure(g).form_closure == qg.form_closure(gm).form_closure
        assert (qg.strong_force_closure(g, per_contact=False).strong_force_closure
                == qg.strong_force_closure(gm, per_contact=False).strong_force_closure)
    assert compared >= 10, compared


# ----------------------------------------------------------------------------- paper examples
@pytest.mark.parametrize("length", [1e-6, 1e-3, 1.0, 1e3, 1e6])
def test_table_one_does_not_depend_on_length(length):
    at = math.atan(7 / 4)
    for alpha, closed in ((1.04, False), (at + 1e-4, True), (1.2, True), (1.5707, True), (1.58, False)):
        r = qg.form_closure(table_one_grasp(alpha, length))
        assert r.form_closure is closed, alpha
    assert qg.form_closure(table_one_grasp(1.5707, length)).measure == pytest.approx(9.6327e-5, rel=1e-3)
    assert qg.form_closure(table_one_grasp(1.2, length)).measure == pytest.approx(0.298, abs=5e-4)
    fc, d = form_closure_batch(table_one_grasp(1.5707, length).wrench_matrix[None])
    assert fc[0] and d[0] == pytest.approx(9.6327e-5, rel=1e-3)


@pytest.mark.parametrize("force", [1e-6, 1.0, 1e3])
def test_table_two_closure_type_does_not_depend_on_force_units(force):
    for a, _obj, kind, _null in TABLE_TWO:
        g0 = table_two_grasp(a)
        g = qg.Grasp.from_matrices(g0.wrench_matrix, g0.external_wrench * force)
        fc = qg.form_closure(g)
        sfc = qg.strong_force_closure(g, form=fc, per_contact=False)
        from quasigrasp.closure.strong_force import closure_type

        assert closure_type(fc, sfc) == kind, a
        sb, _ = strong_force_closure_batch(g.wrench_matrix[None], g.external_wrench[None])
        assert bool(sb[0]) == (kind == "strong_force")


def test_figures_four_and_five():
    m = qg.predict_motion(figure_four())
    assert m.status.value == "indeterminate"
    np.testing.assert_allclose(m.object_velocity, [-0.1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(m.contact_forces, [4.905, 4.905, 0.0], atol=1e-9)
    assert qg.classical_motion(figure_four()).status.value == "indeterminate"
    m5 = qg.predict_motion(figure_five())
    assert m5.status.value == "indeterminate"
    np.testing.assert_allclose(m5.object_velocity, 0, atol=1e-12)
    for off in (0.1, -1e-3):
        g5 = figure_five(off)
        m5 = qg.predict_motion(g5)
        assert m5.status.value == "unstable"
        # a feasible twist (W^T t >= 0 gives t_y >= 0) that lowers the potential energy 9.81 (t_y - off t_w):
        # that needs t_w of the sign of -off (the COM swings back under the normals' intersection, and down)
        t = m5.unstable_twist
        assert np.all(g5.wrench_matrix.T @ t >= -1e-12), g5.wrench_matrix.T @ t
        assert -(g5.external_wrench @ t) < 0
        assert np.sign(t[2]) == -np.sign(off)
        assert qg.classical_motion(g5).status.value == "unstable"


# ----------------------------------------------------------------------------- small degenerate cases
def test_single_contact_and_crushing():
    one = qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, -1, 0])
    m = qg.predict_motion(one)
    assert m.status.value == "indeterminate"  # may spin about the contact, or slide
    # the contact carries the unit weight; q_y = 0 is forced, vx and w are free (least norm: 0)
    np.testing.assert_allclose(m.contact_forces, [1.0], atol=1e-12)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    assert m.free_dimension == 2
    np.testing.assert_allclose(np.abs(m.free_directions), [[1, 0], [0, 0], [0, 1]], atol=1e-12)
    off = qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, -1, 0.5])
    m = qg.predict_motion(off)
    assert m.status.value == "unstable"  # the contact has no moment arm: nothing balances the moment 0.5
    t = m.unstable_twist
    assert t[1] >= -1e-12 and -(off.external_wrench @ t) < -1e-9  # keeps the contact, lowers the energy
    up = qg.Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], external_wrench=[0, 0, -1, 0, 0, 0])
    m = qg.predict_motion(up)
    assert m.status.value == "indeterminate" and m.free_dimension == 5  # only v_z is fixed
    np.testing.assert_allclose(m.contact_forces, [1.0], atol=1e-12)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    pinch = qg.Grasp.planar([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], external_wrench=[0, 0, 0],
                            hand_velocity=[[0.1, 0], [-0.1, 0]])
    m = qg.predict_motion(pinch)
    assert m.status.value == "infeasible"
    # W c = 0 for W = [(1, 0, 0), (-1, 0, 0)]: c1 = c2; (J theta_dot)^T c = 0.1 (c1 + c2) > 0
    c = m.crushing_intensities
    np.testing.assert_allclose(c / c.max(), [1.0, 1.0], atol=1e-12)
    assert qg.classical_motion(pinch).status.value == "infeasible"
    # the same point, opposite normals: squeezable, not form closure
    same = qg.Grasp.planar([[0, 0], [0, 0]], [[0, 1], [0, -1]], external_wrench=[0, -1, 0])
    assert not qg.form_closure(same).form_closure
    s = qg.strong_force_closure(same)
    assert s.strong_force_closure and s.squeezable.tolist() == [True, True]
    # c_row = -W^+ g_ext = (0.5, -0.5): the lower finger's pull is undone by squeezing along (1, 1)
    np.testing.assert_allclose(s.row_intensities, [0.5, -0.5], atol=1e-12)
    np.testing.assert_allclose(s.null_intensities, [1.0, 1.0], atol=1e-9)


def test_duplicated_contacts_change_nothing_but_force_uniqueness():
    grav = qg.Gravity(1.0, [0, 1], [-6.0, -8.0])
    p, n = [[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]]
    g = qg.Grasp.planar(p, n, gravity=grav)
    gd = qg.Grasp.planar([*p, p[2]], [*n, n[2]], gravity=grav)
    m, md = qg.predict_motion(g), qg.predict_motion(gd)
    assert m.status.value == md.status.value == "first_order_stable"
    np.testing.assert_allclose(md.contact_forces[:2], [4, 4], atol=1e-9)
    assert md.contact_forces[2] + md.contact_forces[3] == pytest.approx(6.0)
    fa = force_indeterminacy(gd, md)
    assert fa.unique is False
    np.testing.assert_allclose(fa.upper[2:], [6, 6], atol=1e-9)
    np.testing.assert_allclose(fa.lower, [4, 4, 0, 0], atol=1e-9)


def test_sensitivities_match_finite_differences():
    corner = qg.Grasp.planar([[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]], external_wrench=[-6, -8, 1],
                             hand_velocity=[[0, 0], [0, 0], [0.1, 0]])
    w, b0, g0 = corner.wrench_matrix, corner.hand_normal_velocity, corner.external_wrench
    m0 = qg.predict_motion(corner)
    s = motion_sensitivity(corner, m0)
    h = 1e-6
    jq, jc = np.zeros((3, 3)), np.zeros((3, 3))
    for i in range(3):
        e = np.eye(3)[i] * h
        pm = [qg.predict_motion(qg.Grasp.from_matrices(w, g0, b0 + sg * e)) for sg in (1, -1)]
        jq[:, i] = (pm[0].object_velocity - pm[1].object_velocity) / (2 * h)
        pg = [qg.predict_motion(qg.Grasp.from_matrices(w, g0 + sg * e, b0)) for sg in (1, -1)]
        jc[:, i] = (pg[0].contact_forces - pg[1].contact_forces) / (2 * h)
    np.testing.assert_allclose(s.velocity_per_hand_velocity, jq, atol=1e-7)
    np.testing.assert_allclose(s.force_per_external_wrench, jc, atol=1e-6)


def test_least_kinetic_energy_single_contact_analytic_and_unit_invariant():
    """One contact at x = 1 pushed up at 1, no gravity: min 1/2 m vy^2 + 1/2 I w^2 s.t.
    vy + w >= 1 gives vy = I/(m+I), w = m/(m+I) (COM at the origin)."""
    for unit in (1.0, 1e-3, 1e3):
        g = qg.Grasp.planar([[unit, 0.0]], [[0, 1]], gravity=qg.Gravity(1.0, [0, 0], [0, 0], inertia=0.5 * unit**2),
                            hand_velocity=[[0, unit]])
        m = qg.predict_motion(g)
        assert m.velocity_tie_break == "least_kinetic_energy"
        np.testing.assert_allclose(m.object_velocity, [0, unit / 3, 2 / 3], rtol=1e-9, atol=1e-12 * unit)


# ----------------------------------------------------------------------------- bugs found and fixed
def _com_velocity(q, ref, com):
    r = np.asarray(com) - np.asarray(ref)
    return np.array([q[0] - q[2] * r[1], q[1] + q[2] * r[0], q[2]])


@pytest.mark.regression(
    "far from the origin (2 m object at 1e7 m, size/distance 2e-7) predict_motion with the default "
    "HiGHS engine says 'indeterminate' with forces [8, 0, 6] instead of first_order_stable [4, 4, 6]; "
    "engine='fast' and classical_motion get it right: moments are not re-centred before normalisation, "
    "so the equilibrium information sits below HiGHS's 1e-7 tolerances")
def test_far_translated_corner_grasp_is_stable():
    t = 1e7
    g = qg.Grasp.planar(np.array([[-1, 0], [1, 0], [-1, 1.0]]) + t, [[0, 1], [0, 1], [1, 0]],
                        gravity=qg.Gravity(1.0, np.array([0, 1.0]) + t, [-6.0, -8.0]))
    assert qg.predict_motion(g, engine="fast").status.value == "first_order_stable"
    m = qg.predict_motion(g)
    assert m.status.value == "first_order_stable"
    np.testing.assert_allclose(m.contact_forces, [4, 4, 6], rtol=1e-6)


@pytest.mark.regression(
    "two contacts (4 mm apart) 1e4 m from the origin cannot balance a tilted weight: expected 'unstable' "
    "(fast engine, batch and classical say so), predict_motion (HiGHS) says 'indeterminate'")
def test_far_translated_two_contacts_unstable():
    t = 1e4
    p = np.array([[0.0, -2.0], [1.0, 2.0]]) * 1e-3 + t
    g = qg.Grasp.planar(p, [[-1, 0], [0, 1]], gravity=qg.Gravity(1.0, np.array([0, 1.0]) * 1e-3 + t, [1.0, -2.0]))
    assert qg.classical_motion(g).status.value == "unstable"
    assert batch_status(g).status_names()[0] == "unstable"
    assert qg.predict_motion(g).status.value == "unstable"


@pytest.mark.regression(
    "spatial grasp of mm size 1e4 m from the origin: squeezable_contacts (HiGHS) finds a positive null "
    "vector of W_n that does not exist (antiparallel normals 3 mm apart make a couple), so "
    "strong_force_closure says True; the same grasp at the origin, and strong_force_closure_batch, say False")
def test_far_translated_strong_force_closure():
    t = 1e4
    p = np.c_[np.array([[1.0, 0.0], [-2.0, 2.0], [-1.0, -1.0]]), np.zeros(3)] * 1e-3 + t
    g = qg.Grasp.spatial(p, [[-1, 0, 0], [0, 1, 0], [0, -1, 0]],
                         gravity=qg.Gravity(1.0, np.array([-1, 1.0, 0]) * 1e-3 + t, [1.0, 2.0, 0]))
    w, gx, _, length, _ = g.centered_arrays()
    assert not strong_force_closure_batch(w[None], gx[None], length_scale=[length])[0][0]
    assert not qg.strong_force_closure(g, per_contact=False).strong_force_closure


@pytest.mark.regression(
    "least-kinetic-energy tie-break loses accuracy with a far reference point: at reference (1e6, 0) the "
    "COM velocity of a 1 m object is off by ~6e-5 relative (1.5e-2 at 1e7): the metric D M D is "
    "ill-conditioned (cond ~ L^2) and least_norm_on_face Cholesky/QR-solves it directly")
def test_least_kinetic_energy_far_reference_point():
    ref = np.array([1e6, 0.0])
    g = qg.Grasp.planar([[1.0, 0.0]], [[0, 1]], gravity=qg.Gravity(1.0, [0, 0], [0, 0], inertia=0.5),
                        hand_velocity=[[0, 1.0]], reference_point=ref)
    m = qg.predict_motion(g)
    np.testing.assert_allclose(_com_velocity(m.object_velocity, ref, [0, 0]), [0, 1 / 3, 2 / 3], rtol=1e-6,
                               atol=1e-9)
