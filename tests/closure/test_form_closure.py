"""Form closure (Section III-A, eq 25-28): Table I, Reuleaux/Somoff bounds, an independent
convex-hull oracle on thousands of random grasps, rank-deficient grasps and invariances."""

from __future__ import annotations

import math

import _random_grasps as rg
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quasigrasp as qg
from quasigrasp.closure.form import form_closure

HYP = settings(derandomize=True, max_examples=40, deadline=None)


def table1_w(alpha: float, length: float = 1.0) -> np.ndarray:
    return np.array([
        [0.0, 0.0, 1.0, -math.cos(alpha)],
        [1.0, 1.0, 0.0, -math.sin(alpha)],
        [-length, 0.0, 7.0 * length / 4.0, 0.0],
    ])


def fc(w, g=None) -> qg.FormClosureResult:
    w = np.asarray(w, float)
    return form_closure(qg.Grasp.from_matrices(w, np.zeros(w.shape[0]) if g is None else g))


# ---------------------------------------------------------------------------- Table I
TABLE_I = [  # alpha, printed d, closure
    (1.04, 0.0, False),
    (1.06, 0.020, True),
    (1.1, 0.097, True),
    (1.2, 0.300, True),
    (1.3, 0.267, True),
    (1.4, 0.170, True),
    (1.5, 0.071, True),
    (1.56, 0.010, True),
    (1.5707, 0.0, True),
    (1.58, 0.0, False),
]


@pytest.mark.parametrize(("alpha", "printed", "closed"), TABLE_I)
def test_table1_row(alpha, printed, closed):
    w = table1_w(alpha)
    r = fc(w, g=[0.0, -1.0, 0.3])  # g_ext does not matter for form closure
    assert r.form_closure is closed
    assert abs(r.measure - printed) <= 0.005
    exact = rg.exact_d(w)
    assert r.measure == pytest.approx(exact, abs=1e-6)
    if closed:
        assert r.measure > 0 and r.full_rank and r.rank == 3 and r.certificate is None
    else:
        assert r.measure == 0.0
        # a twist the contacts do not prevent: W^T q >= 0, unit
        assert np.linalg.norm(r.certificate) == pytest.approx(1.0)
        assert np.all(w.T @ r.certificate >= -1e-9), w.T @ r.certificate


@pytest.mark.parametrize(("alpha", "exact"), [(1.06, 0.017), (1.2, 0.298), (1.56, 0.011)])
def test_table1_exact_values_where_print_differs(alpha, exact):
    assert round(fc(table1_w(alpha)).measure, 3) == exact
    assert round(rg.exact_d(table1_w(alpha)), 3) == exact


def test_table1_alpha_1_5707_tiny_d_counts_as_form_closure():
    r = fc(table1_w(1.5707))
    assert r.form_closure
    assert r.measure == pytest.approx(9.6e-5, rel=0.01)


@pytest.mark.parametrize("alpha", [a for a, _, _ in TABLE_I])
def test_table1_independent_of_length(alpha):
    ds = [fc(table1_w(alpha, length)).measure for length in (0.5, 1.0, 2.0, 1000.0)]
    kinds = [fc(table1_w(alpha, length)).form_closure for length in (0.5, 1.0, 2.0, 1000.0)]
    assert max(ds) - min(ds) <= 1e-9
    assert len(set(kinds)) == 1


def test_table1_threshold_atan_7_4():
    t = math.atan(7.0 / 4.0)
    assert abs(t - 1.0517) < 1e-4
    above, below = fc(table1_w(t + 1e-4)), fc(table1_w(t - 1e-4))
    assert above.form_closure and above.measure > 0
    assert not below.form_closure and below.measure == 0.0
    q = below.certificate
    assert np.linalg.norm(q) == pytest.approx(1.0) and np.all(table1_w(t - 1e-4).T @ q >= -1e-9)


def test_table1_maximum_near_1_2():
    alphas = np.linspace(1.06, 1.56, 51)
    best = alphas[int(np.argmax([fc(table1_w(a)).measure for a in alphas]))]
    assert abs(best - 1.2) < 0.05


# ---------------------------------------------------------------------------- Reuleaux / Somoff
def test_reuleaux_planar_at_most_3_contacts_never_form_closure():
    rng = np.random.default_rng(11)
    for k in range(1500):
        n_c = 1 + k % 3
        mode = ("random", "centroid")[k % 2]
        p, n = rg.random_contacts(rng, n_c, 2, mode)
        g = qg.Grasp.planar(p, n, external_wrench=[0, 0, 0])
        r = form_closure(g)
        assert not r.form_closure and r.measure == 0.0
        _check_certificate(g, r)


def test_somoff_spatial_at_most_6_contacts_never_form_closure():
    rng = np.random.default_rng(12)
    for k in range(1200):
        n_c = 1 + k % 6
        mode = ("random", "centroid")[k % 2]
        p, n = rg.random_contacts(rng, n_c, 3, mode)
        g = qg.Grasp.spatial(p, n, external_wrench=np.zeros(6))
        r = form_closure(g)
        assert not r.form_closure and r.measure == 0.0
        _check_certificate(g, r)


def test_four_planar_contacts_can_have_form_closure():
    assert fc(table1_w(1.2)).form_closure
    # rectangle [-2, 2] x [-1, 1], four contacts: bottom-left pushing up, top-right pushing
    # down, left side low pushing right, right side high pushing left (pinwheel).
    pts = [[-1.0, -1.0], [1.0, 1.0], [-2.0, -0.5], [2.0, 0.5]]
    nrm = [[0, 1], [0, -1], [1, 0], [-1, 0]]
    r = form_closure(qg.Grasp.planar(pts, nrm, external_wrench=[0, 0, 0]))
    # W = [(0, 1, -1), (0, -1, -1), (1, 0, 0.5), (-1, 0, 0.5)]: W c = 0 gives c1 = c2, c3 = c4 = 2 c1;
    # the null vector (0.5, 0.5, 1, 1) in the box c <= 1 has smallest entry d = 0.5
    assert r.form_closure and r.measure == pytest.approx(0.5, abs=1e-9)
    np.testing.assert_allclose(r.null_intensities, [0.5, 0.5, 1.0, 1.0], atol=1e-9)
    assert rg.hull_margin(rg.wrench_matrix(np.array(pts, float), np.array(nrm, float))) > 0


# Seven contacts on the faces of the cube [-1, 1]^3 (inward normals; the x faces carry
# three). Found once by a seeded search over face points on a 0.1 grid, kept for its
# large hull margin; exact LP d = 0.4243.
CUBE7_POINTS = np.array([
    [-1.0, 0.8, 0.1], [1.0, -0.1, 0.6], [0.8, -1.0, 0.8], [-0.8, 1.0, -0.6],
    [0.0, 0.5, -1.0], [-0.2, -0.6, 1.0], [1.0, 0.3, -0.5],
])
CUBE7_NORMALS = np.array([
    [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1], [-1, 0, 0],
], float)


def test_seven_spatial_contacts_on_a_cube_have_form_closure():
    pts, nrm = CUBE7_POINTS, CUBE7_NORMALS
    assert np.all(np.abs(pts).max(axis=1) == 1.0)  # every point on a face
    for p, n in zip(pts, nrm, strict=True):  # the normal is the inward face normal
        axis = int(np.argmax(np.abs(n)))
        assert abs(p[axis]) == 1.0 and n[axis] == -p[axis]
    w = rg.wrench_matrix(pts, nrm)
    assert rg.hull_margin(w) > 0.1 and rg.lp_positive_span(w)
    r = form_closure(qg.Grasp.spatial(pts, nrm, external_wrench=np.zeros(6)))
    assert r.form_closure and r.full_rank and r.measure > 0.4
    assert r.measure == pytest.approx(rg.exact_d(w), abs=1e-7)
    # dropping any one contact loses it (Somoff: 6 contacts are never enough)
    for i in range(7):
        keep = [j for j in range(7) if j != i]
        sub = form_closure(qg.Grasp.spatial(pts[keep], nrm[keep], external_wrench=np.zeros(6)))
        assert not sub.form_closure and sub.measure == 0.0


# ---------------------------------------------------------------------------- hull oracle
def _cross_check(dim: int, seed: int, count: int) -> tuple[int, int, int]:
    rng = np.random.default_rng(seed)
    n_closed = n_open = n_skipped = 0
    modes = ("random", "centroid", "centroid", "opposing")
    for k in range(count):
        n_c = 1 + int(rng.integers(0, 12))
        mode = modes[k % len(modes)]
        p, n = rg.random_contacts(rng, n_c, dim, mode, noise=float(rng.uniform(0.1, 0.8)))
        ref = rng.uniform(-1, 1, dim) if k % 3 == 0 else None
        factory = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
        g = factory(p, n, external_wrench=np.zeros(3 * (dim - 1)), reference_point=ref)
        r = form_closure(g)
        w = rg.wrench_matrix(p, n, ref)
        margin = rg.hull_margin(w)
        if mode == "opposing" and abs(margin) < 1e-7:
            # the origin is on the segment between two opposite columns: it is in the hull,
            # and |margin| ~ 1e-16 means on its boundary: not strictly inside, no closure
            assert not r.form_closure and r.measure == 0.0 and r.lp_measure < 1e-9
            n_open += 1
            continue
        if abs(margin) < 1e-7 or 0 < r.lp_measure < 1e-7:
            n_skipped += 1
            continue
        expected = margin > 0
        assert r.form_closure == expected, (k, p.tolist(), n.tolist(), margin, r)
        assert r.measure == pytest.approx(rg.exact_d(w), abs=1e-6) if expected else r.measure == 0
        if expected:
            n_closed += 1
        else:
            n_open += 1
            _check_certificate(g, r)
    return n_closed, n_open, n_skipped


def test_cross_check_planar_against_convex_hull():
    closed, opened, skipped = _cross_check(2, 21, 2500)
    assert closed > 300 and opened > 300 and skipped < 10


def test_cross_check_spatial_against_convex_hull():
    closed, opened, skipped = _cross_check(3, 22, 1500)
    assert closed > 100 and opened > 300 and skipped < 10


def test_cross_check_second_lp_oracle():
    rng = np.random.default_rng(23)
    for k in range(600):
        dim = 2 + k % 2
        n_c = 1 + int(rng.integers(0, 12))
        p, n = rg.random_contacts(rng, n_c, dim, ("random", "centroid")[k % 2])
        w = rg.wrench_matrix(p, n)
        r = fc(w)
        if 0 < r.lp_measure < 1e-7:
            continue
        assert r.form_closure == rg.lp_positive_span(w)


# ---------------------------------------------------------------------------- rank deficiency
def test_two_opposing_fingers_lp_positive_but_no_form_closure():
    g = qg.Grasp.planar([[0, 0], [1, 0]], [[1, 0], [-1, 0]], external_wrench=[0, 0, 0])
    r = form_closure(g)
    assert r.lp_measure > 0.5
    assert not r.form_closure and r.measure == 0.0
    assert not r.full_rank and r.rank == 1
    q = r.certificate
    # W^T q = (q_x, -q_x) >= 0 forces q_x = 0: the unprevented twists are (0, vy, w), here a unit one
    assert q[0] == pytest.approx(0.0, abs=1e-12) and np.linalg.norm(q) == pytest.approx(1.0)
    assert np.all(g.wrench_matrix.T @ q >= -1e-9)


def test_spatial_opposing_fingers_no_form_closure():
    g = qg.Grasp.spatial([[0, 0, 0], [0, 0, 1]], [[0, 0, 1], [0, 0, -1]],
                         external_wrench=np.zeros(6))
    r = form_closure(g)
    assert r.lp_measure > 0.5 and not r.form_closure and r.measure == 0.0 and r.rank == 1


@pytest.mark.parametrize("n_c", [4, 6, 9, 12])
def test_planar_normals_through_one_point(n_c):
    rng = np.random.default_rng(n_c)
    ang = np.linspace(0, 2 * np.pi, n_c, endpoint=False) + 0.1 * rng.uniform(size=n_c)
    centre = np.array([0.3, -0.2])
    pts = centre + np.c_[np.cos(ang), np.sin(ang)] * rng.uniform(0.5, 2, (n_c, 1))
    nrm = centre - pts
    g = qg.Grasp.planar(pts, nrm, external_wrench=[0, 0, 0])
    r = form_closure(g)
    assert r.lp_measure > 0  # the forces alone positively span the plane
    assert not r.form_closure and r.measure == 0.0 and r.rank == 2
    q = r.certificate
    assert q is not None and np.all(g.wrench_matrix.T @ q >= -1e-9)
    assert rg.hull_margin(rg.wrench_matrix(pts, nrm)) == -np.inf



@pytest.mark.parametrize("kind", ["coplanar", "parallel"])
def test_spatial_rank_deficient(kind):
    rng = np.random.default_rng(5)
    n_c = 12
    pts = rng.uniform(-1, 1, (n_c, 3))
    if kind == "coplanar":
        nrm = rg.random_unit(rng, n_c, 3)
        nrm[:, 2] = 0.0
        rank_max = 5
    else:
        nrm = np.zeros((n_c, 3))
        nrm[:, 2] = np.where(np.arange(n_c) % 2 == 0, 1.0, -1.0)
        rank_max = 3
    g = qg.Grasp.spatial(pts, nrm, external_wrench=np.zeros(6))
    r = form_closure(g)
    # coplanar normals (n_z = 0): the f_z row is zero, rank 5; normals along +-z: f_x, f_y, m_z rows are zero, rank 3
    assert r.rank == rank_max and not r.full_rank
    assert not r.form_closure and r.measure == 0.0
    q = r.certificate
    assert np.linalg.norm(q) == pytest.approx(1.0)
    assert np.all(g.wrench_matrix.T @ q >= -1e-9)


def test_spatial_normals_through_a_point_off_the_reference():
    rng = np.random.default_rng(6)
    centre = np.array([0.4, -0.3, 0.2])
    pts = centre + rg.random_unit(rng, 12, 3) * rng.uniform(0.5, 1.5, (12, 1))
    g = qg.Grasp.spatial(pts, centre - pts, external_wrench=np.zeros(6))
    r = form_closure(g)
    assert r.rank == 3 and not r.form_closure and r.measure == 0.0 and r.lp_measure > 0
    assert np.all(g.wrench_matrix.T @ r.certificate >= -1e-9)


def test_disc_normals_through_reference_point_no_form_closure():
    a = 2 * np.pi * np.arange(9) / 9
    pts = np.c_[np.cos(a), np.sin(a)]
    r = form_closure(qg.Grasp.planar(pts, -pts, external_wrench=[0, 0, 0]))
    assert r.rank == 2
    assert not r.form_closure and r.measure == 0.0


def test_sphere_normals_through_reference_point_no_form_closure():
    bad = 0
    for seed in range(20):
        pts = np.random.default_rng(seed).uniform(-1, 1, (12, 3))
        r = form_closure(qg.Grasp.spatial(pts, -pts, external_wrench=np.zeros(6)))
        bad += r.rank != 3 or r.form_closure
    assert bad == 0


# ---------------------------------------------------------------------------- invariances
def _random_grasp(rng, dim, n_c=None):
    if n_c is None:
        n_c = int(rng.integers(4, 11)) if dim == 2 else int(rng.integers(7, 13))
    mode = ("centroid", "random")[int(rng.integers(0, 4)) == 0]
    p, n = rg.random_contacts(rng, n_c, dim, mode, noise=0.5)
    ref = rng.uniform(-1, 1, dim)
    return p, n, ref


def _make(dim, p, n, ref):
    factory = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
    return factory(p, n, external_wrench=np.zeros(3 * (dim - 1)), reference_point=ref)


@pytest.mark.parametrize("dim", [2, 3])
def test_invariances(dim):
    rng = np.random.default_rng(40 + dim)
    n_fc = 0
    for _ in range(150):
        p, n, ref = _random_grasp(rng, dim)
        base = form_closure(_make(dim, p, n, ref))
        if 0 < base.lp_measure < 1e-6:
            continue
        n_fc += base.form_closure
        rot, t = rg.rotation(rng, dim), rng.uniform(-5, 5, dim)
        variants = {
            "permuted": _make(dim, p, n, ref).permuted(rng.permutation(len(p))),
            "rigid": _make(dim, p @ rot.T + t, n @ rot.T, rot @ ref + t),
            "scaled normals": _make(dim, p, n * rng.uniform(0.01, 100, (len(p), 1)), ref),
            "units x1000": _make(dim, 1000 * p, n, 1000 * ref),
        }
        for name, g in variants.items():
            r = form_closure(g)
            assert r.form_closure == base.form_closure, name
            assert r.measure == pytest.approx(base.measure, abs=1e-7), name
            assert r.lp_measure == pytest.approx(base.lp_measure, abs=1e-7), name
            _check_certificate(g, r)
    assert n_fc > 20


def _check_certificate(g: qg.Grasp, r: qg.FormClosureResult) -> None:
    if r.form_closure:
        assert r.certificate is None
        return
    q = r.certificate
    assert q is not None
    assert np.linalg.norm(q) == pytest.approx(1.0)
    w = g.wrench_matrix
    scale = np.linalg.norm(w, axis=0)
    assert np.all(w.T @ q >= -1e-9 * scale), (w.T @ q).min()


def test_certificate_on_random_grasps():
    rng = np.random.default_rng(50)
    seen = 0
    for k in range(800):
        dim = 2 + k % 2
        n_c = 1 + int(rng.integers(0, 12))
        p, n = rg.random_contacts(rng, n_c, dim, ("random", "centroid", "opposing")[k % 3])
        g = _make(dim, p, n, None)
        r = form_closure(g)
        _check_certificate(g, r)
        seen += not r.form_closure
    assert seen > 200


@HYP
@given(st.floats(1.0, 1.65), st.floats(0.01, 100.0))
def test_hypothesis_table1_family(alpha, length):
    w = table1_w(alpha, length)
    r = fc(w)
    t = math.atan(7 / 4)
    exact = rg.exact_d(w)
    assert r.lp_measure == pytest.approx(exact, abs=1e-7)
    if t + 1e-6 < alpha < math.pi / 2 - 1e-6:
        assert r.form_closure
    elif alpha < t - 1e-6 or alpha > math.pi / 2 + 1e-6:
        assert not r.form_closure


@HYP
@given(st.integers(0, 2**32 - 1), st.sampled_from([2, 3]))
def test_hypothesis_rigid_motion(seed, dim):
    rng = np.random.default_rng(seed)
    p, n, ref = _random_grasp(rng, dim)
    base = form_closure(_make(dim, p, n, ref))
    rot, t = rg.rotation(rng, dim), rng.uniform(-100, 100, dim)
    moved = form_closure(_make(dim, p @ rot.T + t, n @ rot.T, rot @ ref + t))
    assert moved.measure == pytest.approx(base.measure, abs=1e-7)
    assert moved.lp_measure == pytest.approx(base.lp_measure, abs=1e-7)
