"""Exact and floating-point answers agree on random grasps that are not borderline, and every
exact certificate checks."""

from __future__ import annotations

import numpy as np
import pytest
from _exact_helpers import random_grasp

import quasigrasp as qg


def _compare(n_grasps: int, seed: int) -> dict[str, int]:
    rng = np.random.default_rng(seed)
    counts: dict[str, int] = {"grasps": 0, "borderline": 0, "agree": 0}
    statuses: dict[str, int] = {}
    for i in range(n_grasps):
        dim = 2 if i % 2 else 3
        n = int(rng.integers(2, 9 if dim == 2 else 11))
        g = random_grasp(rng, dim, n, hand=bool(i % 3 == 0))
        floats = (qg.form_closure(g), qg.strong_force_closure(g, per_contact=False), qg.predict_motion(g))
        exact = (qg.form_closure(g, exact=True), qg.strong_force_closure(g, per_contact=False, exact=True),
                 qg.predict_motion(g, exact=True))
        for r in exact:
            assert qg.check_certificate(g, r)
        counts["grasps"] += 1
        if any(r.borderline for r in floats):
            counts["borderline"] += 1
            continue
        for f, e in zip(floats, exact, strict=True):
            assert f.status is e.status, (i, f.status, e.status, f.message, e.message)
        key = "/".join(r.status.value for r in exact)
        statuses[key] = statuses.get(key, 0) + 1
        counts["agree"] += 1
    counts.update(statuses)
    return counts


def test_exact_and_float_agree_on_random_grasps():
    counts = _compare(150, 1)
    assert counts["agree"] >= 100
    assert sum(v for k, v in counts.items() if "first_order_stable" in k) > 0


@pytest.mark.slow
def test_exact_and_float_agree_on_1000_random_non_borderline_grasps():
    """1,000 grasps that are not borderline (the borderline ones are counted, not compared)."""
    counts = {"agree": 0}
    seed = 100
    while counts["agree"] < 1000:
        batch = _compare(100, seed)
        for k, v in batch.items():
            counts[k] = counts.get(k, 0) + v
        seed += 1
    assert counts["agree"] >= 1000
    # every motion status and both closure answers occur among them
    keys = " ".join(k for k in counts if "/" in k)
    for word in ("first_order_stable", "unstable", "infeasible", "closed", "open"):
        assert word in keys, (word, counts)
