"""Issue 13, size: the closure core's paths for many contacts (above ``LARGE_N_C``), which use the
n_q x n_q factor of ``W^T = Q R`` and n_q-row LPs, agree with the small-grasp paths and with
independent oracles; the size policy (``max_contacts``, ``per_contact_limit``) answers in one line.
"""

from __future__ import annotations

import _random_grasps as rg
import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.core import closure as core
from quasigrasp.core.jit import HAVE_NUMBA, interpreted
from quasigrasp.core.linalg import lstsq_min_norm, numerical_rank
from quasigrasp.tolerances import DEFAULT_TOLERANCES

N = core.LARGE_N_C + 44
ENGINES = ["highs", "fast"] if HAVE_NUMBA else ["highs"]


def _grasp_w(seed: int, dim: int, mode: str, n_c: int = N) -> qg.Grasp:
    rng = np.random.default_rng(seed)
    pts, nrm = rg.random_contacts(rng, n_c, dim, mode)
    gext = np.zeros(3 * dim - 3)
    gext[dim - 1] = -1.0
    return (qg.Grasp.planar if dim == 2 else qg.Grasp.spatial)(pts, nrm, external_wrench=gext)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("dim", [2, 3])
def test_factor_gives_the_svd_answers(seed: int, dim: int) -> None:
    rng = np.random.default_rng(seed)
    w = rng.normal(size=(3 * dim - 3, N))
    if seed == 1:
        w[-1] = w[0] + w[1]  # rank-deficient
    g = rng.normal(size=w.shape[0])
    rtol = DEFAULT_TOLERANCES.rank
    assert interpreted(core.closure_rank)(w, rtol) == interpreted(numerical_rank)(w, rtol) == np.linalg.matrix_rank(w)
    x = interpreted(core.closure_min_norm)(w, g, DEFAULT_TOLERANCES.pinv_cutoff)
    np.testing.assert_allclose(x, interpreted(lstsq_min_norm)(w, g, DEFAULT_TOLERANCES.pinv_cutoff), atol=1e-10)
    np.testing.assert_allclose(x, np.linalg.pinv(w, rcond=DEFAULT_TOLERANCES.pinv_cutoff) @ g, atol=1e-10)
    q = np.empty((N, w.shape[0]))
    r = np.empty((w.shape[0], w.shape[0]))
    core.thin_qr.py_func(np.ascontiguousarray(w.T), q, r)  # the Gram-Schmidt that numba compiles
    np.testing.assert_allclose(q @ r, w.T, atol=1e-10)
    np.testing.assert_allclose(np.abs(np.linalg.svd(r, compute_uv=False)), np.linalg.svd(w, compute_uv=False),
                               atol=1e-9)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("mode", ["random", "centroid", "opposing"])
@pytest.mark.parametrize("dim", [2, 3])
def test_form_closure_of_many_contacts_matches_an_oracle(engine: str, mode: str, dim: int) -> None:
    for seed in range(2):
        g = _grasp_w(seed, dim, mode)
        r = qg.form_closure(g, engine=engine)
        w = g.normalized().wrench_matrix
        if not r.borderline:
            assert r.form_closure == rg.lp_positive_span(w), (seed, mode)
        if r.form_closure:
            assert r.measure == pytest.approx(rg.exact_d(w), abs=1e-7)
        else:
            if r.certificate is not None:
                q = r.certificate
                assert np.linalg.norm(q) == pytest.approx(1.0)
                assert np.all(g.wrench_matrix.T @ q >= -1e-7 * np.abs(g.wrench_matrix).max())


@pytest.mark.parametrize("engine", ENGINES)
def test_a_half_plane_of_contacts_has_an_unprevented_twist(engine: str) -> None:
    rng = np.random.default_rng(5)
    pts = rng.uniform(-1, 1, size=(N, 2))
    nrm = rng.normal(size=(N, 2))
    nrm[:, 1] = np.abs(nrm[:, 1]) + 0.1  # every normal points up: lifting it off is never prevented
    g = qg.Grasp.planar(pts, nrm, external_wrench=[0, -1, 0])
    r = qg.form_closure(g, engine=engine)
    assert not r.form_closure and r.full_rank and r.certificate is not None
    assert np.all(g.wrench_matrix.T @ r.certificate >= -1e-9)


@pytest.mark.parametrize("engine", ENGINES)
def test_two_stage_measure_on_every_contact_is_the_form_closure_lp(engine: str) -> None:
    g = _grasp_w(0, 2, "centroid")
    w = np.ascontiguousarray(g.normalized().wrench_matrix)
    fc = qg.form_closure(g, engine=engine)
    from quasigrasp.closure.strong_force import two_stage_measure

    d, c = two_stage_measure(w, np.ones(N, dtype=bool), None, engine)
    assert d == pytest.approx(fc.lp_measure, abs=1e-9)
    assert np.all(c >= d - 1e-9) and np.all(c <= 1 + 1e-9)
    np.testing.assert_allclose(w @ c, 0.0, atol=1e-8)


@pytest.mark.parametrize("engine", ENGINES)
def test_user_normalization_on_many_contacts(engine: str) -> None:
    g = _grasp_w(1, 2, "centroid")
    box = (np.vstack([np.eye(N), -np.eye(N)]), -np.ones(2 * N))
    a = qg.form_closure(g, engine=engine)
    b = qg.form_closure(g, normalization=box, engine=engine)
    assert a.form_closure == b.form_closure
    assert b.lp_measure == pytest.approx(a.lp_measure, abs=1e-8)
    assert np.all(b.null_intensities >= b.lp_measure - 1e-8)


def _ring(n_c: int, dim: int = 2, seed: int = 0) -> qg.Grasp:
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n_c, dim))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    nrm = -d + 0.3 * rng.normal(size=(n_c, dim))
    down = np.zeros(dim)
    down[-1] = -9.81
    return (qg.Grasp.planar if dim == 2 else qg.Grasp.spatial)(d, nrm, gravity=qg.Gravity(1.0, np.zeros(dim), down))


def _floor(n_c: int, seed: int = 0) -> qg.Grasp:
    rng = np.random.default_rng(seed)
    pts = np.column_stack([rng.uniform(-1, 1, n_c), np.zeros(n_c)])
    return qg.Grasp.planar(pts, np.tile([0.0, 1.0], (n_c, 1)), gravity=qg.Gravity(1.0, [0.0, 0.5], [0.0, -9.81]))


def test_rank_of_wide_matrices() -> None:
    from quasigrasp.closure.size import rank_of
    from quasigrasp.grasp import numerical_rank

    rng = np.random.default_rng(0)
    a = rng.normal(size=(4, 1000))
    a[3] = a[0] - 2 * a[1]
    assert rank_of(a, 1e-9) == numerical_rank(a, 1e-9) == 3
    assert rank_of(np.zeros((3, 1000)), 1e-9) == 0


@pytest.mark.regression("issue 13: no size limit; 100,000 contacts gave 'internal error: MemoryError'")
def test_max_contacts_is_one_line(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    from quasigrasp.cli import main
    from quasigrasp.files.grasp_file import grasp_to_dict
    from quasigrasp.validation import GraspInputError

    g = _ring(12)
    with pytest.raises(GraspInputError) as e:
        qg.analyze(g, max_contacts=11)
    assert e.value.field == "contacts" and "max_contacts = 11" in str(e.value)
    assert qg.analyze(g, max_contacts=12).closure == "form"
    with pytest.raises(GraspInputError, match=r"^max_contacts: "):
        qg.analyze(g, max_contacts=0)
    f = tmp_path / "g.json"
    import json

    f.write_text(json.dumps(grasp_to_dict(g)))
    assert main(["analyze", str(f), "--max-contacts", "5"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "quasigrasp: error: contacts: 12 contacts exceed max_contacts = 5 (--max-contacts raises it)"
    assert main(["analyze", str(f), "--max-contacts", "0"]) == 2  # click's range check, one line
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_per_contact_families_are_skipped_above_the_limit() -> None:
    from quasigrasp.closure import size

    g = _floor(size.PER_CONTACT_LIMIT + 1)
    a = qg.analyze(g, engine="highs")
    assert a.strong.max_null_intensities is None and "PER_CONTACT_LIMIT" in a.strong.message
    assert a.forces.unique is False and a.forces.lower is None and "PER_CONTACT_LIMIT" in a.forces.message
    assert a.to_dict()["forces"]["lower"] is None
    small = qg.analyze(_floor(size.PER_CONTACT_LIMIT), engine="highs")
    assert small.strong.max_null_intensities is not None and small.forces.lower is not None


@pytest.mark.parametrize("dim", [2, 3])
def test_ten_thousand_contacts_in_bounded_time(dim: int) -> None:
    import time

    g = _ring(10_000, dim)
    t0 = time.perf_counter()
    a = qg.analyze(g)
    assert time.perf_counter() - t0 < 30.0  # about 0.2 s (planar) to 0.6 s (spatial) here
    assert a.closure == "form" and a.form.measure > 0
    assert a.motion.status is qg.MotionStatus.FIRST_ORDER_STABLE


@pytest.mark.regression("issue 13: 100,000 planar contacts: 'internal error: MemoryError: Unable to allocate 74.5 GiB'")
def test_hundred_thousand_contacts_answer_or_one_line() -> None:
    from quasigrasp.validation import GraspInputError

    g = _ring(100_000)
    try:
        a = qg.analyze(g)  # the closure tests are linear: about 2 s here
    except GraspInputError as exc:  # until the motion core is linear too (see BENCHMARKS.md)
        assert exc.field == "contacts" and "\n" not in str(exc)
    else:
        assert a.closure == "form" and a.strong.max_null_intensities is None
