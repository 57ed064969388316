"""The core compiled (numba, dense simplex) and interpreted (HiGHS) give the same answers,
and both agree with an independent oracle (scipy's linprog on the velocity formulation).

The per-grasp functions and the batch kernels run the same core, so comparing them checks only
the layers; the engines, and the oracle, are the independent checks here.
"""

from __future__ import annotations

import _gen as gen
import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp import batch_kernels as bk
from quasigrasp.core.jit import HAVE_NUMBA

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="the compiled engine needs numba")

_LP_OF = {"first_order_stable": "optimal", "indeterminate": "optimal", "unstable": "unbounded",
          "infeasible": "infeasible"}


def test_motion_status_does_not_depend_on_engine_and_matches_scipy() -> None:
    draws = gen.mixture(801, 1200)
    seen = set()
    for k, d in enumerate(draws):
        g = d.grasp()
        fast = qg.predict_motion(g, engine="fast")
        slow = qg.predict_motion(g, engine="highs")
        assert fast.status == slow.status, (k, d.kind)
        seen.add(fast.status.value)
        if k % 4 == 0:  # the oracle: 2 scipy LPs per grasp
            status, _, _ = gen.lp_velocity(d.w, d.g, d.b)
            assert _LP_OF[fast.status.value] == status, (k, d.kind)
        if fast.status is qg.MotionStatus.FIRST_ORDER_STABLE:
            scale = 1.0 + np.abs(slow.object_velocity).max()
            np.testing.assert_allclose(fast.object_velocity, slow.object_velocity, atol=1e-7 * scale)
            assert fast.contact_modes == slow.contact_modes
        if fast.status is qg.MotionStatus.INDETERMINATE:
            # the least-norm point of the optimal face is unique: both engines find it
            scale = 1.0 + np.abs(slow.object_velocity).max()
            np.testing.assert_allclose(fast.object_velocity, slow.object_velocity, atol=1e-6 * scale)
            assert fast.active_contacts == slow.active_contacts
            assert fast.free_dimension == slow.free_dimension
            assert fast.corollary_5_2 == slow.corollary_5_2
    assert seen == set(_LP_OF)


def test_closure_does_not_depend_on_engine() -> None:
    draws = gen.mixture(802, 600)
    seen = {"form": 0, "not form": 0, "strong force": 0, "lp feasible": 0, "lp infeasible": 0}
    for k, d in enumerate(draws):
        g = d.grasp()
        ff, fs = qg.form_closure(g, engine="fast"), qg.form_closure(g, engine="highs")
        assert ff.form_closure == fs.form_closure, k
        assert ff.lp_measure == pytest.approx(fs.lp_measure, abs=1e-7), k
        sf = qg.strong_force_closure(g, engine="fast", per_contact=False, form=ff)
        ss = qg.strong_force_closure(g, engine="highs", per_contact=False, form=fs)
        assert sf.strong_force_closure == ss.strong_force_closure, k
        np.testing.assert_array_equal(sf.squeezable, ss.squeezable)
        assert sf.lp_feasible == ss.lp_feasible, k
        if sf.lp_feasible:
            assert sf.objective == pytest.approx(ss.objective, abs=1e-7), k
        seen["form" if ff.form_closure else "not form"] += 1
        seen["strong force"] += sf.strong_force_closure
        seen["lp feasible" if sf.lp_feasible else "lp infeasible"] += 1
    # both answers of each question are compared, many times (strong force closure is rare in this draw)
    assert min(seen["form"], seen["not form"], seen["lp feasible"], seen["lp infeasible"]) >= 100, seen
    assert seen["strong force"] >= 1, seen


def test_batch_kernels_on_both_engines() -> None:
    rng = np.random.default_rng(803)
    for n_c in (3, 5, 9):
        draws = [gen.random_draw(rng, str(rng.choice(["stable", "indeterminate"])), dim=2, n_c=n_c)
                 for _ in range(100)]
        w = np.stack([d.w for d in draws] + [gen.wrench_matrix(*gen._contacts(rng, n_c, 2)) for _ in range(100)])
        g = np.concatenate([np.stack([d.g for d in draws]), rng.normal(size=(100, 3))])
        b = np.concatenate([np.stack([d.b for d in draws]), rng.normal(size=(100, n_c)) * (rng.random((100, 1)) < .5)])
        fast = bk.predict_motion_batch(w, g, b, engine="fast")
        slow = bk.predict_motion_batch(w, g, b, engine="highs")
        np.testing.assert_array_equal(fast.status, slow.status)
        assert slow.fallback.all()
        ok = fast.status == bk.FIRST_ORDER_STABLE
        np.testing.assert_allclose(fast.object_velocity[ok], slow.object_velocity[ok], atol=1e-6)
        fc1, d1 = bk.form_closure_batch(w, engine="fast")
        fc2, d2 = bk.form_closure_batch(w, engine="highs")
        np.testing.assert_array_equal(fc1, fc2)
        np.testing.assert_allclose(d1, d2, atol=1e-7)
        s1, o1 = bk.strong_force_closure_batch(w, g, engine="fast")
        s2, o2 = bk.strong_force_closure_batch(w, g, engine="highs")
        np.testing.assert_array_equal(s1, s2)
        np.testing.assert_allclose(o1, o2, atol=1e-7, equal_nan=True)


def test_batch_mass_matrix_gives_the_per_grasp_kinetic_energy_tie_break() -> None:
    """Full mass matrices in the kernel (no per-grasp fallback): equal to predict_motion's
    least-kinetic-energy velocity, and different from the least-norm one.

    A box on a floor whose two contacts lift at different speeds: vy and w are fixed, the
    sliding speed vx is free; least kinetic energy picks the vx that stops the centre of mass
    sideways (vx = w * com_y), least norm picks vx = 0. The whole grasp is rotated at random.
    """
    rng = np.random.default_rng(804)
    ws, gs, bs, ms, ref = [], [], [], [], []
    for _ in range(80):
        x1, x2 = -rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5)
        com = np.array([rng.uniform(x1 + 0.05, x2 - 0.05), rng.uniform(0.2, 2.0)])
        lift = rng.uniform(0.0, 0.5, size=2)
        t = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        pts = np.array([[x1, 0.0], [x2, 0.0]]) @ rot.T
        nrm = np.array([[0.0, 1.0], [0.0, 1.0]]) @ rot.T
        grasp = qg.Grasp.planar(pts, nrm, hand_velocity=lift[:, None] * nrm,
                                gravity=qg.Gravity(rng.uniform(0.5, 3.0), rot @ com, rot @ np.array([0.0, -9.81]),
                                                   inertia=float(rng.uniform(0.05, 2.0))))
        r = qg.predict_motion(grasp)
        assert r.status is qg.MotionStatus.INDETERMINATE and r.velocity_tie_break == "least_kinetic_energy"
        ws.append(grasp.wrench_matrix)
        gs.append(grasp.external_wrench)
        bs.append(grasp.hand_normal_velocity)
        ms.append(grasp.mass_matrix)
        ref.append(r.object_velocity)
        # the centre of mass does not move sideways (along the floor)
        v_com = r.object_velocity[:2] + r.object_velocity[2] * np.array([-(rot @ com)[1], (rot @ com)[0]])
        assert abs(v_com @ (rot @ np.array([1.0, 0.0]))) < 1e-7
    out = bk.predict_motion_batch(np.stack(ws), np.stack(gs), np.stack(bs), mass_matrix=np.stack(ms))
    assert (out.status == bk.INDETERMINATE).all() and not out.fallback.any()
    np.testing.assert_allclose(out.object_velocity, np.stack(ref), atol=1e-7)
    plain = bk.predict_motion_batch(np.stack(ws), np.stack(gs), np.stack(bs))
    assert (np.abs(plain.object_velocity - out.object_velocity).max(axis=1) > 1e-4).sum() > 40


def test_warm_started_lp_families_agree_with_highs() -> None:
    """The LP families the compiled core warm-starts (one LP per contact in max_null_intensities,
    2 n_c LPs in the force ranges of Section IV-A) give HiGHS's optimal values, LP by LP."""
    from quasigrasp.closure import max_null_intensities
    from quasigrasp.motion.forces import force_indeterminacy

    draws = gen.mixture(803, 400)
    ranged = positive = 0
    for k, d in enumerate(draws):
        g = d.grasp()
        w = g.normalized().wrench_matrix
        fast, slow = max_null_intensities(w, engine="fast"), max_null_intensities(w, engine="highs")
        np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-7, err_msg=str(k))
        positive += int(np.count_nonzero(slow > 1e-9))
        m = qg.predict_motion(g)
        if m.status.value not in ("first_order_stable", "indeterminate"):
            continue
        ff, fs = force_indeterminacy(g, m, engine="fast"), force_indeterminacy(g, m, engine="highs")
        assert ff.unique == fs.unique, k
        if ff.lower is not None and fs.lower is not None:
            scale = 1.0 + float(np.max(np.abs(fs.lower)))
            np.testing.assert_allclose(ff.lower, fs.lower, rtol=0, atol=1e-6 * scale, err_msg=str(k))
            assert np.array_equal(np.isinf(ff.upper), np.isinf(fs.upper)), k
            finite = np.isfinite(fs.upper)
            np.testing.assert_allclose(ff.upper[finite], fs.upper[finite], rtol=0, atol=1e-6 * scale, err_msg=str(k))
            ranged += 1
    assert positive >= 200 and ranged >= 20, (positive, ranged)
