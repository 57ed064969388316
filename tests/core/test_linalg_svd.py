"""The core's own SVD (one-sided Jacobi, :func:`quasigrasp.core.linalg.svd_rows`) against LAPACK.

Rank, null space and least-norm least squares are built on it; each is checked against numpy
(LAPACK) on random matrices of every shape the grasps produce (3 x n, 6 x n, n x 3, n x 6, up
to 200 contacts), of chosen rank, with zero rows and huge or tiny scales; compiled (numba) and
interpreted (where ``svd_rows`` is bound to LAPACK itself, so the compiled run is the real check).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from quasigrasp.core import linalg
from quasigrasp.core.jit import HAVE_NUMBA, interpreted

ENGINES = ["interpreted"] + (["compiled"] if HAVE_NUMBA else [])


def _fn(name: str, engine: str):  # type: ignore[no-untyped-def]
    func = getattr(linalg, name)
    return func if engine == "compiled" else interpreted(func)


def _matrix(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    m = int(rng.choice([1, 2, 3, 5, 6, 8, 12, 40, 200]))
    n = int(rng.choice([1, 2, 3, 6, 8]))
    if rng.random() < 0.5:
        m, n = n, m
    r = int(rng.integers(0, min(m, n) + 1))
    a = rng.standard_normal((m, r)) @ rng.standard_normal((r, n)) * 10.0 ** rng.uniform(-4, 4)
    if rng.random() < 0.3:
        a[rng.integers(m)] = 0.0
    if rng.random() < 0.2:
        a[:, rng.integers(n)] = 0.0
    return a


def _lapack_rank(a: np.ndarray, rtol: float) -> int:
    s = np.linalg.svd(a, compute_uv=False)
    return 0 if s.size == 0 or s[0] == 0.0 else int(np.sum(s > rtol * s[0]))


@pytest.mark.parametrize("engine", ENGINES)
@settings(max_examples=400, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_singular_values_match_lapack(engine: str, seed: int) -> None:
    a = _matrix(seed)
    # interpreted, svd_rows itself runs as Python loops (the core calls LAPACK instead): small shapes
    assume(engine == "compiled" or max(a.shape) <= 12)
    k = a.shape[0]
    vt = np.empty((k, k))
    s = _fn("svd_rows", engine)(a, vt)
    ref = np.linalg.svd(a, compute_uv=False)
    top = max(ref.max(), 1e-300)
    got = np.sort(s)[::-1][: ref.size]
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * top)
    assert np.all(np.sort(s)[::-1][ref.size:] <= 1e-12 * top)  # the rows beyond the rank are zero
    np.testing.assert_allclose(vt @ vt.T, np.eye(k), atol=1e-12)  # vt is orthogonal
    rows = vt @ a  # mutually orthogonal rows of norms s
    gram = rows @ rows.T
    np.testing.assert_allclose(gram, np.diag(s * s), atol=1e-11 * top * top)


@pytest.mark.parametrize("engine", ENGINES)
@settings(max_examples=400, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_rank_null_space_and_least_squares_match_lapack(engine: str, seed: int) -> None:
    a = _matrix(seed)
    m, n = a.shape
    rank = _lapack_rank(a, 1e-9)
    assert _fn("numerical_rank", engine)(a, 1e-9) == rank
    basis = _fn("null_space_basis", engine)(a, 1e-9)
    assert basis.shape == (n, n - rank)
    np.testing.assert_allclose(basis.T @ basis, np.eye(n - rank), atol=1e-12)
    scale = max(np.abs(a).max(), 1e-300)
    assert np.abs(a @ basis).max(initial=0.0) <= 1e-9 * scale * np.sqrt(n)
    for j in range(basis.shape[1]):  # the sign convention: the largest entry is positive
        col = basis[:, j]
        assert col[np.argmax(np.abs(col))] > 0.0
    b = np.random.default_rng(seed).standard_normal(m)
    x = _fn("lstsq_min_norm", engine)(a, b, 0.0)
    ref = np.linalg.lstsq(a, b, rcond=None)[0]
    np.testing.assert_allclose(x, ref, atol=1e-7 * max(1.0, np.abs(ref).max()))


@pytest.mark.parametrize("engine", ENGINES)
def test_exact_degenerate_cases(engine: str) -> None:
    rank = _fn("numerical_rank", engine)
    null = _fn("null_space_basis", engine)
    assert rank(np.zeros((3, 5)), 1e-9) == 0
    assert rank(np.zeros((0, 3)), 1e-9) == 0
    assert rank(np.ones((4, 3)), 1e-9) == 1
    # parallel normals through one point: rank 2 planar wrenches (pure force pair)
    w = np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 1.0], [0.0, 0.0, 0.0]])
    assert rank(w, 1e-9) == 1
    np.testing.assert_array_equal(null(np.zeros((0, 3)), 1e-9), np.eye(3))
    basis = null(np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), 1e-9)
    np.testing.assert_allclose(basis, [[0.0], [0.0], [1.0]], atol=1e-15)
    # a singular value just above and just below the cut
    a = np.diag([1.0, 2e-9, 0.5e-9])
    assert rank(a, 1e-9) == 2


def _banded(seed: int) -> tuple[np.ndarray, int]:
    """A matrix of the grasps' shapes with one singular value put in a chosen band (or none), and
    the class :func:`~quasigrasp.core.linalg.conditioning_class` must give it."""
    rng = np.random.default_rng(seed)
    m = int(rng.choice([3, 6]))
    n = int(rng.choice([2, 3, 4, 6, 8, 18]))
    if rng.random() < 0.3:
        m, n = n, m
    k = min(m, n)
    u, _ = np.linalg.qr(rng.standard_normal((m, k)))
    v, _ = np.linalg.qr(rng.standard_normal((n, k)))
    s = rng.uniform(0.5, 2.0, size=k)
    band = int(rng.integers(4))  # 0: none small; 1: in [1e-9, 1e-6); 2: in (1e-12, 1e-9); 3: an exact zero
    # (kept a decade away from each band's edges: the classes of values at an edge may differ by roundoff)
    small = {0: 1.0, 1: 10.0 ** rng.uniform(-8, -7), 2: 10.0 ** rng.uniform(-11, -10), 3: 0.0}[band]
    s[-1] = small * s.max()
    expected = {0: 0, 1: 1, 2: 2, 3: 0}[band]
    return (u * s) @ v.T * 10.0 ** rng.uniform(-3, 3), expected


@pytest.mark.parametrize("engine", ENGINES)
@settings(max_examples=300, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_conditioning_class(engine: str, seed: int) -> None:
    """The class of the motion core's conditioning rule on both engines, and the truncated matrix:
    the small component gone (rank one less), the rest unchanged to roundoff."""
    a, expected = _banded(seed)
    kind, out = _fn("conditioning_class", engine)(a, 1e-12, 1e-9, 1e-6)
    assert kind == expected
    if kind == 2:
        s_a = np.linalg.svd(a, compute_uv=False)
        s_out = np.linalg.svd(out, compute_uv=False)
        assert s_out[-1] <= 1e-13 * s_a[0]
        np.testing.assert_allclose(s_out[:-1], s_a[:-1], rtol=1e-12)
    else:
        assert out is a or np.array_equal(out, a)


def _wide(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A wide W (3 or 6 rows, up to 40 columns) with singular values from 1 down to 10^-12 (or exact
    zeros), at any scale, and a g."""
    rng = np.random.default_rng(seed)
    k = int(rng.choice([3, 6]))
    m = int(rng.integers(k + 1, 41))
    u, _ = np.linalg.qr(rng.standard_normal((k, k)))
    v, _ = np.linalg.qr(rng.standard_normal((m, k)))
    s = 10.0 ** -rng.uniform(0.0, 12.0, size=k)
    s[0] = 1.0
    if rng.random() < 0.15:
        s[rng.integers(1, k)] = 0.0
    if rng.random() < 0.2:  # near the rank rule's edge, 1e-9
        s[-1] = 10.0 ** rng.uniform(-10.0, -8.0)
    w = (u * s) @ v.T * 10.0 ** rng.uniform(-3.0, 3.0)
    return w, rng.standard_normal(k)


def _sne_error(cond: float, ref: np.ndarray) -> float:
    """How far ``W^T (W W^T)^{-1} g`` (the seminormal equations: the shortcut, and the SVD path's
    :func:`~quasigrasp.core.linalg.wide_min_norm` alike) may be from LAPACK's ``pinv`` (about eps
    cond^2 relative)."""
    return (1e-14 + 1e-15 * cond**2) * float(np.abs(ref).max()) + 1e-300


@pytest.mark.skipif(not HAVE_NUMBA, reason="the shortcut runs compiled only (interpreted, LAPACK decides)")
@settings(max_examples=3000, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_full_rank_shortcut_agrees_with_lapack(seed: int) -> None:
    """``full_rank_min_norm`` proves full rank only where LAPACK's singular values give it, and then its
    W^+ g is numpy's ``pinv``; the closure core's rank and ``W^+ g`` are those of the SVD either way."""
    from quasigrasp.core.closure import closure_rank_and_min_norm

    w, g = _wide(seed)
    k = w.shape[0]
    s = np.linalg.svd(w, compute_uv=False)
    cond = s[0] / s[-1] if s[-1] > 0 else np.inf
    x = np.empty(w.shape[1])
    proved = linalg.full_rank_min_norm(w, g, 1e-9, x)
    ref = np.linalg.pinv(w) @ g
    if proved:
        assert s[-1] > 1e-9 * s[0]
        np.testing.assert_allclose(x, ref, rtol=0, atol=_sne_error(cond, ref))
    else:
        assert cond > 1e8 / k  # not proved: within the proof's slack (cond_F <= k cond_2, a factor 2) of 1e9
    rank, xc = closure_rank_and_min_norm(w, g, 1e-9, 1e-15)
    assert rank == _lapack_rank(w, 1e-9)
    if rank == k:
        np.testing.assert_allclose(xc, ref, rtol=0, atol=_sne_error(cond, ref))


@pytest.mark.skipif(not HAVE_NUMBA, reason="compiled only")
def test_full_rank_shortcut_takes_the_usual_grasp() -> None:
    """Well-conditioned W (the usual grasp) never reach the Jacobi sweeps."""
    rng = np.random.default_rng(5)
    for _ in range(500):
        k = int(rng.choice([3, 6]))
        w = rng.standard_normal((k, int(rng.integers(k + 1, 19))))
        assert linalg.full_rank_min_norm(w, rng.standard_normal(k), 1e-9, np.empty(w.shape[1]))


@pytest.mark.skipif(not HAVE_NUMBA, reason="the shortcut runs compiled only (interpreted, LAPACK decides)")
@pytest.mark.parametrize("cond", [1e2, 1e4, 1e5, 1e6])
def test_full_rank_shortcut_solves_the_equilibrium(cond: float) -> None:
    """``W x = g`` from the shortcut's x (the QR factorisation's least-norm solution): to about eps
    cond, far below the 1e-7 of Theorem 3's equilibrium test up to cond 1e6 (the seminormal
    solution alone: eps cond^2, 1e-7 at
    cond 1e5)."""
    rng = np.random.default_rng(int(cond))
    worst = 0.0
    for _ in range(200):
        k = int(rng.choice([3, 6]))
        m = int(rng.integers(k + 1, 19))
        u, _ = np.linalg.qr(rng.standard_normal((k, k)))
        v, _ = np.linalg.qr(rng.standard_normal((m, k)))
        w = (u * np.geomspace(1.0, 1.0 / cond, k)) @ v.T
        g = rng.standard_normal(k)
        g /= np.abs(g).max()
        x = np.empty(m)
        assert linalg.full_rank_min_norm(w, g, 1e-9, x)
        worst = max(worst, float(np.abs(w @ x - g).max()))
        np.testing.assert_allclose(x, np.linalg.pinv(w) @ g, rtol=0, atol=1e-9 * max(1.0, np.abs(x).max()))
    assert worst <= 50.0 * 2.2e-16 * cond, worst  # measured: 5e-15, 1e-12, 1.3e-11, 1e-10


@pytest.mark.skipif(not HAVE_NUMBA, reason="the proof runs compiled only (interpreted, LAPACK decides)")
@settings(max_examples=2000, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), rtol=st.sampled_from([1e-9, 1e-7, 1e-6, 1e-3]))
def test_gram_proof_agrees_with_lapack(seed: int, rtol: float) -> None:
    """:func:`~quasigrasp.core.linalg.gram_full_rank_proved` (the Cholesky factor of the Gram matrix,
    then :func:`~quasigrasp.core.linalg.lower_proved`) proves full rank only where LAPACK's singular
    values give it, wide or tall; it never proves an rtol below the Gram matrix's resolution (at
    1e-9 it would prove a condition number of 1e16); and it never misses a well-conditioned matrix
    (the motion core's usual W, rtol 1e-6, then takes no SVD)."""
    w, _ = _wide(seed)
    if seed % 2:
        w = np.ascontiguousarray(w.T)
    s = np.linalg.svd(w, compute_uv=False)
    proved = linalg.gram_full_rank_proved(w, rtol)
    k, n = min(w.shape), max(w.shape)
    if rtol * rtol <= 2.0 * k * n * 2.220446049250313e-16:
        assert not proved
    if proved:
        assert s[-1] > rtol * s[0]
    if rtol >= 1e-6 and s[-1] > 0 and s[0] / s[-1] < 1.0 / (4.0 * k * rtol):
        assert proved


@pytest.mark.skipif(not HAVE_NUMBA, reason="compiled only")
def test_lower_proved_on_triangles() -> None:
    """The triangular proof against LAPACK on lower triangles of chosen conditioning (1 to 1e14),
    the entries above the diagonal ignored: proved only where sigma_min > rtol sigma_max, and
    always where the condition number is well inside the test's factor 2 k."""
    rng = np.random.default_rng(9)
    for _ in range(3000):
        k = int(rng.choice([1, 2, 3, 6]))
        low = np.tril(rng.standard_normal((k, k)))
        low[np.diag_indices(k)] = np.sign(rng.standard_normal(k)) * 10.0 ** -rng.uniform(0.0, 14.0, size=k)
        junk = low + np.triu(rng.standard_normal((k, k)), 1)  # ignored by the proof
        s = np.linalg.svd(low, compute_uv=False)
        rtol = float(rng.choice([1e-9, 1e-6]))
        proved = linalg.lower_proved(junk, k, rtol, np.empty((k, k)))
        if proved:
            assert s[-1] > rtol * s[0]
        if s[-1] > 1e-10 * s[0] and s[0] / s[-1] < 1.0 / (4.0 * k * rtol):
            assert proved


@pytest.mark.parametrize("engine", ENGINES)
def test_closure_rank_and_min_norm_of_few_contacts(engine: str) -> None:
    """W with no more contacts than rows (tall or square: one SVD for rank and ``W^+ g``, a square W
    first proved nonsingular and solved with the inverse the proof made) against LAPACK: the rank
    (away from the rank rule's edge) and numpy's ``pinv``."""
    from quasigrasp.core.closure import closure_rank_and_min_norm

    run = closure_rank_and_min_norm if engine == "compiled" else interpreted(closure_rank_and_min_norm)
    rng = np.random.default_rng(13)
    for _ in range(600):
        k = int(rng.choice([3, 6]))
        n = int(rng.integers(1, k + 1))
        u, _ = np.linalg.qr(rng.standard_normal((k, k)))
        v, _ = np.linalg.qr(rng.standard_normal((n, n)))
        s = 10.0 ** -rng.uniform(0.0, 6.0, size=n)
        s[0] = 1.0
        if rng.random() < 0.3:
            s[rng.integers(n)] = 0.0  # rank-deficient
        w = (u[:, :n] * s) @ v.T * 10.0 ** rng.uniform(-2.0, 2.0)
        g = rng.standard_normal(k)
        rank, x = run(w, g, 1e-9, 1e-15)
        assert rank == _lapack_rank(w, 1e-9)
        ref = np.linalg.pinv(w, rcond=1e-15) @ g
        cond = s.max() / s[s > 0].min() if (s > 0).any() else 1.0
        np.testing.assert_allclose(x, ref, rtol=0, atol=1e-12 * cond * max(1.0, float(np.abs(ref).max())))


@pytest.mark.skipif(not HAVE_NUMBA, reason="compiled only (interpreted, LAPACK decides)")
def test_tall_shortcut_takes_well_conditioned_columns() -> None:
    """A tall W (fewer contacts than rows) with independent columns is proved without the SVD, and its
    least-squares solution is numpy's; a rank-deficient one is never proved."""
    rng = np.random.default_rng(14)
    for _ in range(300):
        k = int(rng.choice([3, 6]))
        m = int(rng.integers(1, k))
        w = rng.standard_normal((k, m))
        g = rng.standard_normal(k)
        x = np.empty(m)
        assert linalg.full_column_rank_lstsq(w, g, 1e-9, x)
        np.testing.assert_allclose(x, np.linalg.lstsq(w, g, rcond=None)[0], rtol=1e-10, atol=1e-10)
        if m > 1:
            w[:, -1] = w[:, 0]
            assert not linalg.full_column_rank_lstsq(w, g, 1e-9, x)
