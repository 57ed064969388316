"""``core.jit.borrowed``: the batch kernels pass their arrays to the per-grasp core without numba's
reference counts. Borrowing must change nothing but the counts: the same answers, the caller's
arrays neither freed nor leaked, nothing borrowed handed back to Python."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from quasigrasp import batch_kernels as bk
from quasigrasp.core.jit import HAVE_NUMBA, borrowed, interpreted
from quasigrasp.reproduction.experiment_draw import draw_grasps


def test_interpreted_it_is_the_array_itself() -> None:
    a = np.arange(6.0).reshape(2, 3)
    assert interpreted(borrowed)(a) is a
    assert borrowed.py_func(a) is a


@pytest.mark.skipif(not HAVE_NUMBA, reason="borrowing is what the compiled kernels do")
def test_the_kernels_keep_the_callers_arrays_and_their_answers() -> None:
    """The three batch kernels (whose chunks borrow every array) on 1,000 grasps, twice, against
    the same grasps one per call: the same bits; the inputs' Python reference counts and contents
    unchanged; every output array owns its memory (nothing borrowed escapes to Python)."""
    rng = np.random.default_rng(5)
    draws = [draw_grasps(rng, k, 250) for k in (3, 5, 8, 13)]
    for d in draws:
        w, g, b = np.ascontiguousarray(d.wrench), d.external.copy(), d.hand.copy()
        copies = (w.copy(), g.copy(), b.copy())
        counts = [sys.getrefcount(x) for x in (w, g, b)]
        first = bk.predict_motion_batch(w, g, b)
        again = bk.predict_motion_batch(w, g, b)
        closures = bk.closures_batch(w, g)
        closed, measure = bk.form_closure_batch(w)  # its own chunks: the same answers
        assert np.array_equal(closed, closures[0])
        np.testing.assert_allclose(measure, closures[1], atol=1e-9)
        assert [sys.getrefcount(x) for x in (w, g, b)] == counts
        for x, y in zip((w, g, b), copies, strict=True):
            assert np.array_equal(x, y)
        for field in ("status", "object_velocity", "contact_forces", "maintained", "power_residual"):
            one, two = getattr(first, field), getattr(again, field)
            assert np.array_equal(one, two, equal_nan=one.dtype.kind == "f")
            assert one.flags.owndata or (one.base is not None and one.base.flags.owndata)
        for k in range(0, w.shape[0], 25):  # grasp by grasp: the same answer as in the stack
            single = bk.predict_motion_batch(w[k:k + 1], g[k:k + 1], b[k:k + 1])
            assert single.status[0] == first.status[0 + k]
            assert np.array_equal(single.object_velocity[0], first.object_velocity[k], equal_nan=True)
            assert np.array_equal(single.contact_forces[0], first.contact_forces[k], equal_nan=True)
            fc = bk.closures_batch(w[k:k + 1], g[k:k + 1])
            for mine, theirs in zip(fc, closures, strict=True):
                assert np.array_equal(mine[0], theirs[k], equal_nan=True)
