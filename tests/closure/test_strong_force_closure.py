"""Strong force closure (Section III-C, Theorem 3, LP 37-39): Table II, squeezable contacts
by two methods, and Theorem 3 decided independently on random grasps."""

from __future__ import annotations

import _random_grasps as rg
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quasigrasp as qg
from quasigrasp.closure.form import form_closure
from quasigrasp.closure.strong_force import (
    closure_type,
    max_null_intensities,
    squeezable_contacts,
    strong_force_closure,
)

HYP = settings(derandomize=True, max_examples=40, deadline=None)
TYPES = {"form", "strong_force", "force"}


def table2(a: float, g=(0.0, -1.0, 0.0)) -> qg.Grasp:
    return qg.Grasp.from_matrices([[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, a]], list(g))


# ---------------------------------------------------------------------------- Table II
TABLE_II = [  # a, objective, closure type, c_null
    (-1.001, 0.0, "force", [0.0, 0.0, 0.0, 0.0]),
    (-1.000, 2.0, "strong_force", [0.0, 0.0, 1.0, 1.0]),
    (-0.5, 2.0, "strong_force", [0.0, 0.25, 0.75, 1.0]),
    (0.0, 2.0, "strong_force", [0.0, 0.5, 0.5, 1.0]),
    (0.4, 2.0, "strong_force", [0.0, 0.7, 0.3, 1.0]),
    (0.7, 2.0, "strong_force", [0.0, 0.85, 0.15, 1.0]),
    (1.00, 2.0, "strong_force", [0.0, 1.0, 0.0, 1.0]),
    (1.001, 0.0, "force", [0.0, 0.0, 0.0, 0.0]),
]


@pytest.mark.parametrize(("a", "objective", "kind", "c_null"), TABLE_II)
def test_table2_row(a, objective, kind, c_null):
    g = table2(a)
    f = form_closure(g)
    s = strong_force_closure(g)
    assert not f.form_closure  # the square may translate vertically
    assert s.lp_feasible
    assert s.objective == pytest.approx(objective, abs=1e-9)
    assert closure_type(f, s) == kind
    assert s.strong_force_closure is (kind == "strong_force")
    np.testing.assert_allclose(s.null_intensities, c_null, atol=1e-9)
    if abs(a) <= 1:
        np.testing.assert_allclose(c_null, [0, (1 + a) / 2, (1 - a) / 2, 1], atol=1e-12)
    # c_row = -W^+ g_ext: the weight is carried by contact 1 alone
    np.testing.assert_allclose(s.row_intensities, [1, 0, 0, 0], atol=1e-12)
    assert s.in_equilibrium


@HYP
@given(st.floats(-1.0, 1.0))
def test_table2_family_null_intensities(a):
    s = strong_force_closure(table2(a))
    assert s.strong_force_closure
    assert s.objective == pytest.approx(2.0, abs=1e-9)
    np.testing.assert_allclose(s.null_intensities, [0, (1 + a) / 2, (1 - a) / 2, 1], atol=1e-9)


@HYP
@given(st.one_of(st.floats(-50.0, -1.0001), st.floats(1.0001, 50.0)))
def test_table2_family_outside_is_force_closure(a):
    g = table2(a)
    s = strong_force_closure(g)
    assert not s.strong_force_closure
    assert closure_type(form_closure(g), s) == "force"
    assert s.objective == 0.0
    np.testing.assert_allclose(s.null_intensities, 0.0, atol=1e-12)
    assert not s.squeezable.any()


@pytest.mark.parametrize("a", [-1.0, -0.3, 0.0, 0.6, 1.0, 1.2])
@pytest.mark.parametrize("g", [(0.5, 0.0, 0.0), (0.0, -1.0, 0.3), (-0.2, 0.4, -0.7)])
def test_theorem3_independent_of_size_of_g_ext(a, g):
    answers = {strong_force_closure(table2(a, g=tuple(s * x for x in g))).strong_force_closure
               for s in (1e-3, 1.0, 50.0, 1e4)}
    # the answer Theorem 3 gives, decided independently (scipy): contact 1 alone carries f_y (c_1 = -g_y must
    # be >= 0); the null vector (0, (1 + a)/2, (1 - a)/2, 1) is nonnegative iff |a| <= 1 and must cover
    # every negative entry of c_row
    expected = _independent_theorem3(table2(a, g).wrench_matrix, np.array(g))
    assert expected is not None
    assert answers == {expected}


def test_theorem3_holds_when_the_printed_lp_is_infeasible():
    # two opposing pairs along y at x = 0 and x = 0.1, one contact pushing +x at y = 1;
    # a pure moment needs c_row = (5, -5, -5, 5, 0): the box c_null <= 1 of (28) cannot
    # make it nonnegative, yet the pairs can be squeezed without bound (Theorem 3).
    pts = [[0, 0], [0, 1], [0.1, 0], [0.1, 1], [0, 1]]
    nrm = [[0, 1], [0, -1], [0, 1], [0, -1], [1, 0]]
    for scale in (1e-3, 1.0, 1e3):
        g = qg.Grasp.planar(pts, nrm, external_wrench=[0, 0, scale])
        f, s = form_closure(g), strong_force_closure(g)
        assert not f.form_closure and f.rank == 3
        np.testing.assert_allclose(s.row_intensities, scale * np.array([5, -5, -5, 5, 0]),
                                   atol=1e-9 * scale)
        assert s.in_equilibrium
        np.testing.assert_array_equal(s.squeezable, [True, True, True, True, False])
        assert s.strong_force_closure and closure_type(f, s) == "strong_force"
        # the printed LP (37) uses c_row in the grasp's units: feasible only for a small g_ext
        if scale < 0.1:
            assert s.lp_feasible and s.objective > 0
        else:
            assert not s.lp_feasible and s.null_intensities is None and np.isnan(s.objective)


def test_not_in_equilibrium_is_not_strong_force_closure():
    # two opposing fingers along x, gravity along y: no equilibrium
    g = qg.Grasp.planar([[0, 0], [1, 0]], [[1, 0], [-1, 0]], external_wrench=[0, -1, 0])
    s = strong_force_closure(g)
    assert not s.in_equilibrium and not s.strong_force_closure
    assert s.squeezable.all()


def test_opposing_fingers_squeezing_along_the_weight():
    g = qg.Grasp.planar([[0, 0], [0, 1]], [[0, 1], [0, -1]], external_wrench=[0, -1, 0])
    f, s = form_closure(g), strong_force_closure(g)
    assert s.strong_force_closure and closure_type(f, s) == "strong_force"
    np.testing.assert_allclose(s.row_intensities, [0.5, -0.5], atol=1e-12)
    np.testing.assert_allclose(s.null_intensities, [1, 1], atol=1e-9)


def test_form_closure_grasp_is_not_strong_force_closure():
    import math

    a = 1.2
    w = [[0, 0, 1, -math.cos(a)], [1, 1, 0, -math.sin(a)], [-1, 0, 1.75, 0]]
    g = qg.Grasp.from_matrices(w, [0, -1, 0])
    f, s = form_closure(g), strong_force_closure(g)
    assert f.form_closure and s.form_closure and not s.strong_force_closure
    assert closure_type(f, s) == "form"
    assert s.squeezable.all()


# ---------------------------------------------------------------------------- random grasps
def _random_case(rng, k):
    dim = 2 + k % 2
    n_q = 3 * (dim - 1)
    n_c = int(rng.integers(2, 11))
    mode = ("opposing", "opposing", "random", "centroid")[k % 4]
    p, n = rg.random_contacts(rng, n_c, dim, mode, noise=0.5)
    w = rg.wrench_matrix(p, n)
    kind = k % 3
    if kind == 0:
        g_ext = -w @ rng.uniform(-1, 1, n_c)
    elif kind == 1:
        g_ext = -w @ rng.uniform(0, 1, n_c)
    else:
        g_ext = rng.normal(size=n_q)
    factory = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
    return factory(p, n, external_wrench=g_ext), w, g_ext


def _independent_theorem3(w, g_ext):
    """(strong force closure, ambiguous) by Theorem 3 with scipy; None if too close to call."""
    c_row = -np.linalg.pinv(w) @ g_ext
    residual = np.abs(w @ c_row + g_ext).max() / max(1.0, np.abs(g_ext).max())
    if 1e-10 < residual < 1e-6:
        return None
    scale = max(np.abs(c_row).max(), 1e-300)
    rel = c_row / scale
    if np.any((np.abs(rel) > 1e-11) & (np.abs(rel) < 1e-6)):
        return None
    if residual >= 1e-6:
        return False
    if rg.lp_positive_span(w):
        return False
    return rg.nonneg_null_with_support(w, rel < -1e-6) is not None


@pytest.mark.parametrize("seed", [101, 103])
def test_random_grasps_theorem3_and_squeezable(seed):
    rng = np.random.default_rng(seed)
    counts = {"strong_force": 0, "force": 0, "form": 0, "skipped": 0, "lp_infeasible": 0}
    for k in range(250):
        grasp, w, g_ext = _random_case(rng, k)
        f = form_closure(grasp)
        s = strong_force_closure(grasp, form=f)
        kind = closure_type(f, s)
        assert kind in TYPES
        counts[kind] += 1
        assert not (s.strong_force_closure and f.form_closure)
        assert (kind == "strong_force") == s.strong_force_closure
        assert (kind == "form") == f.form_closure
        # two methods for the squeezable contacts
        assert s.max_null_intensities is not None
        np.testing.assert_array_equal(s.squeezable, s.max_null_intensities > 1e-9)
        # ... and both against scipy
        if k % 4 == 0:
            for i in range(w.shape[1]):
                ref = rg.max_null_component(w, i)
                assert s.max_null_intensities[i] == pytest.approx(ref, abs=1e-7)
                if ref > 1e-7:
                    assert s.squeezable[i]
                elif ref < 1e-10:
                    assert not s.squeezable[i]
        if s.squeezable.any():  # the squeezable contacts carry one nonnegative null vector
            c = rg.nonneg_null_with_support(w, s.squeezable)
            assert c is not None
        # Theorem 3 consistency of the returned vectors
        if s.strong_force_closure:
            assert s.in_equilibrium and not f.form_closure
            neg = s.row_intensities < -1e-9 * max(1.0, np.abs(s.row_intensities).max())
            assert np.all(s.squeezable[neg])
            counts["lp_infeasible"] += not s.lp_feasible
            if not s.lp_feasible:  # Theorem 3 holds though the box (28) cannot hold c_row
                assert s.null_intensities is None and np.isnan(s.objective)
            else:
                c = s.null_intensities
                assert np.all(c >= -1e-12)
                assert np.abs(grasp.normalized().wrench_matrix @ c).max() < 1e-8
                assert np.all(c[neg] > 0)
                assert s.objective == pytest.approx(c.sum(), abs=1e-9)
        # Theorem 3 decided independently
        expected = _independent_theorem3(w, g_ext)
        if expected is None:
            counts["skipped"] += 1
            continue
        assert s.strong_force_closure == expected, (k, w.tolist(), g_ext.tolist())
    assert counts["strong_force"] > 25 and counts["force"] > 50 and counts["form"] > 5
    assert counts["skipped"] < 10


def test_squeezable_functions_directly():
    rng = np.random.default_rng(102)
    for k in range(300):
        dim = 2 + k % 2
        p, n = rg.random_contacts(rng, int(rng.integers(1, 12)), dim,
                                  ("opposing", "random", "centroid")[k % 3])
        w = qg.Grasp.planar(p, n, external_wrench=np.zeros(3)).normalized().wrench_matrix \
            if dim == 2 else qg.Grasp.spatial(p, n, external_wrench=np.zeros(6)) \
            .normalized().wrench_matrix
        np.testing.assert_array_equal(squeezable_contacts(w), max_null_intensities(w) > 1e-9)


@HYP
@given(st.integers(0, 2**32 - 1))
def test_hypothesis_permutation_invariance(seed):
    rng = np.random.default_rng(seed)
    grasp, _, _ = _random_case(rng, int(rng.integers(0, 12)))
    order = rng.permutation(grasp.n_c)
    s, sp = strong_force_closure(grasp), strong_force_closure(grasp.permuted(order))
    assert s.strong_force_closure == sp.strong_force_closure
    np.testing.assert_array_equal(s.squeezable[order], sp.squeezable)
    np.testing.assert_allclose(s.max_null_intensities[order], sp.max_null_intensities, atol=1e-7)
    assert s.measure == pytest.approx(sp.measure, abs=1e-7)
