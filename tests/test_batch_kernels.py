"""The compiled batch path (quasigrasp.batch_kernels) against the reference analyses, grasp by grasp.

The random grasps are built here with numpy (column i of W is ``(n_i, p_i x n_i)``), planar
and spatial, 1..18 contacts, of these kinds:

* ``stable``: g = -W_S c0_S on |S| = n_q contacts, b = W^T q0 - s with s_S = 0: a unique optimum;
* ``indeterminate``: the same with |S| < n_q;
* ``gravity``: a random weight, b = 0 or random hand velocities;
* ``floor``: collinear floor contacts (planar) / contacts on one line of the floor (spatial)
  plus random ones, under gravity, b = 0;
* ``duplicate``: a grasp with repeated contacts (same column, same b);
* ``opposing``: pairs of opposing fingers at one point, b random (often crushing) or 0.

Every batch answer must equal the reference (HiGHS) one: the status, q_dot where it is unique
(1e-7) or the least-norm one where indeterminate (1e-6), the contact modes; the batch forces
must be a valid optimal dual (W c = -g, c >= 0, complementary slackness).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasigrasp import batch_kernels as bk
from quasigrasp.closure.form import form_closure
from quasigrasp.closure.strong_force import strong_force_closure
from quasigrasp.core.jit import HAVE_NUMBA
from quasigrasp.grasp import Grasp
from quasigrasp.motion.velocity import predict_motion

KINDS = ("stable", "indeterminate", "gravity", "floor", "duplicate", "opposing")


def _unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def _wrenches(p: np.ndarray, n: np.ndarray) -> np.ndarray:
    if p.shape[1] == 2:
        return np.vstack([n.T, (p[:, 0] * n[:, 1] - p[:, 1] * n[:, 0])[None]])
    return np.vstack([n.T, np.cross(p, n).T])


def _weight(rng: np.random.Generator, dim: int) -> np.ndarray:
    com = rng.uniform(-1, 1, dim)
    f = np.zeros(dim)
    f[-1] = -9.81 * rng.uniform(0.1, 3.0)
    if rng.random() < 0.3:
        f[0] = rng.uniform(-3, 3)  # tilted gravity
    if dim == 2:
        return np.array([f[0], f[1], com[0] * f[1] - com[1] * f[0]])
    return np.concatenate([f, np.cross(com, f)])


def _draw(rng: np.random.Generator, dim: int, n_c: int, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n_q = 3 if dim == 2 else 6
    p = rng.uniform(-1, 1, (n_c, dim))
    n = _unit(rng.normal(size=(n_c, dim)))
    b = np.zeros(n_c)
    if kind == "floor":
        k = max(1, (2 * n_c) // 3)
        p[:k, -1] = 0.0
        if dim == 3:
            p[:k, 1] = 0.0  # on the x axis: collinear
        n[:k] = 0.0
        n[:k, -1] = 1.0
    if kind == "opposing":
        for i in range(0, n_c - 1, 2):
            p[i + 1] = p[i]
            n[i + 1] = -n[i]
    w = _wrenches(p, n)
    if kind == "duplicate" and n_c >= 2:
        src = rng.integers(0, n_c, size=n_c)
        dup = rng.random(n_c) < 0.4
        w[:, dup] = w[:, src[dup]]
    if kind in ("stable", "indeterminate"):
        size = n_q if kind == "stable" else int(rng.integers(1, n_q))
        s = rng.choice(n_c, size=min(size, n_c), replace=False)
        c0 = np.zeros(n_c)
        c0[s] = rng.uniform(0.2, 1.0, s.size)
        g = -w @ c0
        if rng.random() < 0.8:
            q0 = rng.normal(size=n_q)
            slack = rng.uniform(0.1, 1.0, n_c)
            slack[s] = 0.0
            b = w.T @ q0 - slack
    else:
        g = _weight(rng, dim)
        if kind == "gravity" and rng.random() < 0.5:
            b = np.einsum("ij,ij->i", n, rng.normal(size=(n_c, dim)))
        if kind == "opposing" and rng.random() < 0.5:
            b = rng.normal(scale=0.3, size=n_c)
    if kind == "duplicate" and n_c >= 2:
        b[dup] = b[src[dup]]
    return w, g, b


def _batch(seed: int, dim: int, n_c: int, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    draws = [_draw(rng, dim, n_c, KINDS[k % len(KINDS)]) for k in range(count)]
    return tuple(np.stack(a) for a in zip(*draws, strict=True))  # type: ignore[return-value]


CODES = {name: code for code, name in bk.MOTION_STATUS_NAMES.items()}


def _check_dual(w: np.ndarray, g: np.ndarray, b: np.ndarray, c: np.ndarray, q: np.ndarray) -> str | None:
    scale = 1.0 + np.abs(g).max() + np.abs(w).max() * np.abs(c).max()
    if np.abs(w @ c + g).max() > 1e-7 * scale:
        return f"W c != -g ({np.abs(w @ c + g).max():.2e})"
    if c.min() < -1e-9 * scale:
        return f"negative intensity {c.min():.2e}"
    slack = w.T @ q - b
    sscale = 1.0 + np.abs(w.T) @ np.abs(q) + np.abs(b)
    if slack.min() < -1e-7 * sscale.max():
        return f"q infeasible ({slack.min():.2e})"
    comp = np.abs(c * slack).max() / (scale * sscale.max())
    if comp > 1e-7:
        return f"complementary slackness violated ({comp:.2e})"
    return None


def _compare_motion(w: np.ndarray, g: np.ndarray, b: np.ndarray, res: bk.MotionBatch, i: int) -> str | None:
    ref = predict_motion(Grasp.from_matrices(w, g, b))
    st = int(res.status[i])
    if CODES[ref.status.value] != st:
        return f"status {bk.MOTION_STATUS_NAMES[st]} != reference {ref.status.value}"
    if st > 1:
        if not (np.isnan(res.object_velocity[i]).all() and np.isnan(res.contact_forces[i]).all()):
            return "no velocity expected"
        return None
    q, rq = res.object_velocity[i], ref.object_velocity
    atol = (1e-7 if st == 0 else 1e-6) * (1.0 + np.abs(rq).max())
    if np.abs(q - rq).max() > atol:
        return f"q_dot {q} != reference {rq}"
    modes = tuple("maintained" if m else "breaking" for m in res.maintained[i])
    if modes != ref.contact_modes:
        return f"modes {modes} != reference {ref.contact_modes}"
    for qq in (q, res.lp_velocity[i]):
        err = _check_dual(w, g, b, res.contact_forces[i], qq)
        if err:
            return err
    if not res.power_residual[i] <= 1e-7:
        return f"power residual {res.power_residual[i]}"
    return None


@pytest.mark.parametrize("dim", [2, 3])
def test_predict_motion_batch_matches_reference(dim: int) -> None:
    bad: list[str] = []
    seen: list[int] = []
    total = 0
    for n_c in range(1, 19):
        w, g, b = _batch(1000 * dim + n_c, dim, n_c, 84)
        res = bk.predict_motion_batch(w, g, b)
        assert res.status.shape == (84,) and res.object_velocity.shape == (84, w.shape[1])
        assert res.contact_forces.shape == res.maintained.shape == (84, n_c)
        for i in range(len(res)):
            err = _compare_motion(w[i], g[i], b[i], res, i)
            if err:
                bad.append(f"dim {dim} n_c {n_c} grasp {i} ({KINDS[i % len(KINDS)]}): {err}")
        total += len(res)
        seen.extend(int(s) for s in res.status)
    assert not bad, f"{len(bad)} of {total} differ:\n" + "\n".join(bad[:10])
    counts = np.bincount(seen, minlength=4)
    assert (counts > 20).all(), counts  # every status occurs


@pytest.mark.parametrize("dim", [2, 3])
def test_predict_motion_batch_permutation_invariant(dim: int) -> None:
    rng = np.random.default_rng(7 + dim)
    for n_c in (2, 4, 7, 12, 18):
        w, g, b = _batch(2000 * dim + n_c, dim, n_c, 150)
        perm = np.stack([rng.permutation(n_c) for _ in range(w.shape[0])])
        wp = np.take_along_axis(w, perm[:, None, :], axis=2)
        bp = np.take_along_axis(b, perm, axis=1)
        r0 = bk.predict_motion_batch(w, g, b)
        r1 = bk.predict_motion_batch(wp, g, bp)
        assert np.array_equal(r0.status, r1.status)
        ok = r0.status <= 1
        scale = 1.0 + np.nan_to_num(np.abs(r0.object_velocity)).max(axis=1, initial=0.0)
        diff = np.abs(r0.object_velocity[ok] - r1.object_velocity[ok]).max(axis=1, initial=0.0)
        assert (diff <= 1e-6 * scale[ok]).all()
        assert np.array_equal(np.take_along_axis(r0.maintained, perm, axis=1), r1.maintained)


def test_thread_count_does_not_change_answers() -> None:
    numba = pytest.importorskip("numba")
    w, g, b = _batch(99, 3, 8, 300)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = bk.predict_motion_batch(w, g, b)
        fc1 = bk.form_closure_batch(w)
    finally:
        numba.set_num_threads(threads)
    many = bk.predict_motion_batch(w, g, b)
    fc2 = bk.form_closure_batch(w)
    assert np.array_equal(one.status, many.status)
    assert np.array_equal(one.object_velocity, many.object_velocity, equal_nan=True)
    assert np.array_equal(fc1[0], fc2[0]) and np.array_equal(fc1[1], fc2[1])


def test_predict_motion_batch_small_cases() -> None:
    # floor + wall (the package docstring's grasp): first-order stable, q_dot = 0
    w = np.array([[[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, -0.5]]])
    r = bk.predict_motion_batch(w, [[-0.5, -1.0, -0.5]], [[0.0, 0.0, 0.0]])
    assert r.status_names() == ["first_order_stable"]
    assert np.allclose(r.contact_forces[0], [0.25, 0.75, 0.5])
    # box on a level floor: indeterminate, least-norm q_dot = 0; two opposing fingers that
    # squeeze: infeasible; one finger against gravity: unstable
    floor = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, -1.0]])
    fingers = np.array([[1.0, -1.0], [0.0, 0.0], [0.0, 0.0]])
    r = bk.predict_motion_batch(np.stack([floor, fingers, floor]), [[0, -1, 0], [0, 0, 0], [1, 0, 0]],
                                [[0, 0], [0.1, 0.1], [0, 0]])
    assert r.status.tolist() == [bk.INDETERMINATE, bk.INFEASIBLE_MOTION, bk.UNSTABLE]
    assert np.allclose(r.object_velocity[0], 0.0)
    assert np.isnan(r.object_velocity[1:]).all() and not r.maintained[1:].any()
    assert r.fallback.all() if not HAVE_NUMBA else not r.fallback.any()  # HiGHS runs all without numba
    # engine="highs" is the reference loop
    h = bk.predict_motion_batch(np.stack([floor, fingers, floor]), [[0, -1, 0], [0, 0, 0], [1, 0, 0]],
                                [[0, 0], [0.1, 0.1], [0, 0]], engine="highs")
    assert h.status.tolist() == r.status.tolist() and h.fallback.all()


def test_fallback_path_matches_reference(monkeypatch: pytest.MonkeyPatch) -> None:
    """A kernel that reports numerical trouble everywhere: every grasp goes to the reference."""
    w, g, b = _batch(5, 2, 5, 30)
    fast = bk.predict_motion_batch(w, g, b)
    fc, d = bk.form_closure_batch(w)
    sfc, obj = bk.strong_force_closure_batch(w, g)

    def trouble(*args: object) -> None:  # leaves every status at 9 (numerical trouble)
        return None

    monkeypatch.setattr(bk.core_motion, "motion_batch", trouble)
    monkeypatch.setattr(bk.core_closure, "form_closure_batch", trouble)
    monkeypatch.setattr(bk.core_closure, "strong_force_batch", trouble)
    slow = bk.predict_motion_batch(w, g, b)
    assert slow.fallback.all() and np.array_equal(slow.status, fast.status)
    ok = fast.status <= 1
    assert np.allclose(slow.object_velocity[ok], fast.object_velocity[ok], atol=1e-6)
    assert np.array_equal(slow.maintained, fast.maintained)
    fc2, d2 = bk.form_closure_batch(w)
    sfc2, obj2 = bk.strong_force_closure_batch(w, g)
    assert np.array_equal(fc, fc2) and np.allclose(d, d2, atol=1e-7)
    assert np.array_equal(sfc, sfc2) and np.allclose(obj, obj2, atol=1e-7, equal_nan=True)


def _closure_batch(seed: int, dim: int, n_c: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    ws, gs = [], []
    for k in range(count):
        w, g, _ = _draw(rng, dim, n_c, KINDS[k % len(KINDS)])
        if n_c >= 2 and rng.random() < 0.25:  # pinches: opposing pairs spanning < n_q dimensions
            m = int(rng.integers(1, min(w.shape[0] - 1, n_c // 2) + 1))
            cols = np.concatenate([np.arange(m), np.arange(m)])
            cols = np.concatenate([cols, rng.integers(0, m, n_c - 2 * m)])
            w = w[:, cols] * np.where(np.arange(n_c) < m, 1.0, -1.0)
        if rng.random() < 0.5:  # an equilibrium load with mixed-sign intensities: exercises Theorem 3
            g = -w @ rng.normal(size=n_c)
        ws.append(w)
        gs.append(g)
    return np.stack(ws), np.stack(gs)


@pytest.mark.parametrize("dim", [2, 3])
def test_form_closure_batch_matches_reference(dim: int) -> None:
    bad = []
    closed = 0
    for n_c in range(1, 19):
        w, _ = _closure_batch(3000 * dim + n_c, dim, n_c, 60)
        fc, d = bk.form_closure_batch(w)
        for i in range(w.shape[0]):
            ref = form_closure(Grasp.from_matrices(w[i], np.zeros(w.shape[1])))
            if bool(fc[i]) != ref.form_closure or abs(d[i] - ref.measure) > 1e-7:
                bad.append(f"n_c {n_c} grasp {i}: {bool(fc[i])}, {d[i]} != {ref.form_closure}, {ref.measure}")
        closed += int(fc.sum())
    assert not bad, "\n".join(bad[:10])
    assert closed > 50


def test_form_closure_batch_table_one() -> None:
    """Table I (Section III-A): form closure for atan(7/4) < alpha < pi/2."""
    alphas = [1.04, 1.06, 1.1, 1.2, 1.3, 1.4, 1.5, 1.5707, 1.58]
    w = np.stack([[[0, 0, 1, -math.cos(a)], [1, 1, 0, -math.sin(a)], [-1, 0, 1.75, 0]] for a in alphas]).astype(float)
    fc, d = bk.form_closure_batch(w)
    assert fc.tolist() == [False] + [True] * 7 + [False]
    for i in range(len(alphas)):
        assert abs(d[i] - form_closure(Grasp.from_matrices(w[i], [0, 0, 0])).measure) < 1e-9
    assert round(float(d[3]), 3) == 0.298 and 9e-5 < d[7] < 1e-4


@pytest.mark.parametrize("dim", [2, 3])
def test_strong_force_closure_batch_matches_reference(dim: int) -> None:
    bad = []
    yes = 0
    for n_c in range(1, 19, 1 if dim == 3 else 2):
        w, g = _closure_batch(4000 * dim + n_c, dim, n_c, 36)
        sfc, obj = bk.strong_force_closure_batch(w, g)
        for i in range(w.shape[0]):
            ref = strong_force_closure(Grasp.from_matrices(w[i], g[i]), per_contact=False)
            same_obj = (np.isnan(obj[i]) and np.isnan(ref.objective)) or abs(obj[i] - ref.objective) <= 1e-7 * (
                1 + abs(ref.objective))
            if bool(sfc[i]) != ref.strong_force_closure or not same_obj:
                bad.append(f"n_c {n_c} grasp {i}: {bool(sfc[i])}, {obj[i]} != {ref.strong_force_closure}, "
                           f"{ref.objective}")
        yes += int(sfc.sum())
    assert not bad, "\n".join(bad[:10])
    assert yes > 20


@pytest.mark.parametrize("dim", [2, 3])
def test_closures_batch_is_both_kernels_in_one(dim: int) -> None:
    """closures_batch gives, bit for bit, form_closure_batch's (closed, d) and
    strong_force_closure_batch's (sfc, objective), on grasps with and without form closure."""
    closed_seen = 0
    for n_c in range(1, 19, 1 if dim == 3 else 2):
        w, g = _closure_batch(7000 * dim + n_c, dim, n_c, 36)
        fc, d, sfc, obj = bk.closures_batch(w, g)
        fc_ref, d_ref = bk.form_closure_batch(w)
        sfc_ref, obj_ref = bk.strong_force_closure_batch(w, g)
        assert fc.tolist() == fc_ref.tolist() and sfc.tolist() == sfc_ref.tolist()
        np.testing.assert_array_equal(d, d_ref)
        np.testing.assert_array_equal(obj, obj_ref)
        closed_seen += int(fc.sum())
    assert closed_seen > 20


def test_strong_force_closure_batch_table_two() -> None:
    """Table II: the square with gravity on contact 1, a = 0.4 gives objective 2."""
    w = np.array([[[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]]], dtype=float)
    sfc, obj = bk.strong_force_closure_batch(w, [[0, -1, 0]])
    assert bool(sfc[0]) and abs(obj[0] - 2.0) < 1e-9


def test_normalize_arrays_matches_grasp_normalized() -> None:
    rng = np.random.default_rng(11)
    for dim in (2, 3):
        for n_c in (1, 4, 9):
            w, g, b = _batch(dim * 10 + n_c, dim, n_c, 30)
            w[0, 2 if dim == 2 else 3:] = 1e-17 * rng.normal(size=(w.shape[1] - (2 if dim == 2 else 3), n_c))
            b[1] = 0.0
            g[2] = 0.0
            norm = bk.normalize_arrays(w, g, b)
            for i in range(w.shape[0]):
                ref = Grasp.from_matrices(w[i], g[i], b[i]).normalized()
                assert np.array_equal(norm.wrench_matrix[i], ref.wrench_matrix)
                assert np.array_equal(norm.external_wrench[i], ref.external_wrench)
                assert np.array_equal(norm.hand_normal_velocity[i], ref.hand_normal_velocity)
                assert norm.length_scale[i] == ref.length_scale and norm.force_scale[i] == ref.force_scale
                assert norm.velocity_scale[i] == ref.velocity_scale
                assert np.array_equal(norm.row_scale[i], ref.row_scale)


def test_bad_input() -> None:
    from quasigrasp import GraspInputError

    def error(call):  # type: ignore[no-untyped-def]
        with pytest.raises(GraspInputError) as info:
            call()
        return info.value.field, str(info.value)

    w = np.zeros((2, 3, 2))
    w[:, 0] = 1.0
    assert error(lambda: bk.predict_motion_batch(np.zeros((2, 4, 2)), np.zeros((2, 4)), np.zeros((2, 2)))) == (
        "W", "W: expected shape (B, 3 or 6, n_c >= 1), got (2, 4, 2)")
    assert error(lambda: bk.predict_motion_batch(w, np.zeros((2, 2)), np.zeros((2, 2)))) == (
        "g", "g: expected shape (2, 3), got (2, 2)")
    assert error(lambda: bk.predict_motion_batch(w, np.zeros((2, 3)), np.zeros((2, 3)))) == (
        "b", "b: expected shape (2, 2), got (2, 3)")
    assert error(lambda: bk.form_closure_batch(np.where(w == 1.0, np.nan, w))) == (
        "W", "W: contains non-finite numbers")
    w[1, 0, 1] = 0.0  # grasp 1, contact 1: normal (0, 0)
    assert error(lambda: bk.form_closure_batch(w)) == (
        "W[1]", "W[1]: column 1 has a zero force part (zero normal)")
    w[1, 0, 0] = 0.0  # two zero normals in grasp 1: the first is named
    assert error(lambda: bk.strong_force_closure_batch(w, np.zeros((2, 3)))) == (
        "W[1]", "W[1]: column 0 has a zero force part (zero normal)")
    assert error(lambda: bk.predict_motion_batch(np.ones((1, 3, 1)), np.zeros((1, 3)), engine="simplex")) == (
        "engine", "engine: expected one of auto, fast, highs, got 'simplex'")


def test_empty_batch_and_warm_up() -> None:
    bk.warm_up()
    r = bk.predict_motion_batch(np.zeros((0, 3, 4)), np.zeros((0, 3)), np.zeros((0, 4)))
    assert len(r) == 0 and r.object_velocity.shape == (0, 3)
    fc, d = bk.form_closure_batch(np.zeros((0, 6, 2)))
    assert fc.shape == d.shape == (0,)


def test_the_zero_normal_check_is_numpy_s_on_random_stacks() -> None:
    """The one-pass check of zero force parts (its loops, as Python and compiled) finds the column
    numpy's ``any`` finds (the first in grasp, then column order), planar and spatial, with and
    without zero normals."""
    from quasigrasp.core.linalg import zero_force_column, zero_force_column_numpy

    rng = np.random.default_rng(31)
    found = 0
    for trial in range(400):
        n_q = 3 if trial % 2 else 6
        nf = 2 if n_q == 3 else 3
        w = rng.normal(size=(int(rng.integers(1, 6)), n_q, int(rng.integers(1, 7))))
        w[rng.random(w.shape) < 0.35] = 0.0  # zeros everywhere, some force parts all zero
        expected = zero_force_column_numpy(w, nf)
        assert zero_force_column.py_func(w, nf) == expected  # the loops, as Python
        if HAVE_NUMBA:
            assert zero_force_column(w, nf) == expected  # and compiled
        if expected >= 0:
            found += 1
            k, i = divmod(expected, w.shape[2])
            assert not w[k, :nf, i].any() and all(w[kk, :nf, ii].any() for kk in range(k + 1)
                                                   for ii in range(w.shape[2]) if (kk, ii) < (k, i))
    assert 50 < found < 390
