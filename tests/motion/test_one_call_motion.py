"""A grasp given by contact points is normalised and solved in one compiled call
(:func:`quasigrasp.core.motion.motion_of_contacts`) when its normalised problem is not made yet; the
answer is the one of the two-call path (``Grasp.normalized()`` first), to the last bit, for every
tie-break, with and without inertia, planar and spatial, indeterminate grasps included.
And :meth:`quasigrasp.Gravity.mass_factor`, which both paths build through the core, is the Cholesky
factor of the mass matrix.
"""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.core.jit import HAVE_NUMBA


def _grasp(seed: int) -> qg.Grasp:
    r = np.random.default_rng(seed)
    dim = 2 if seed % 2 else 3
    inertia = None
    if r.random() < 0.6:
        inertia = float(r.uniform(0.1, 1.0)) if dim == 2 else np.diag(r.uniform(0.1, 1.0, size=3)).tolist()
    down = [0.0, -9.81] if dim == 2 else [0.0, 0.0, -9.81]
    gravity = qg.Gravity(float(r.uniform(0.5, 2.0)), (0.1 * r.normal(size=dim)).tolist(), down, inertia=inertia)
    if r.random() < 0.4:  # resting on a floor, some with a wall: indeterminate or stable
        n_c = int(r.integers(2, 5)) if dim == 2 else int(r.integers(3, 6))
        p = r.uniform(-1, 1, size=(n_c, dim))
        p[:, -1] = 0.0
        n = np.zeros((n_c, dim))
        n[:, -1] = 1.0
        if r.random() < 0.5:
            p = np.vstack([p, np.eye(dim)[0] * -1.0 + 0.3 * np.eye(dim)[-1]])
            n = np.vstack([n, np.eye(dim)[0]])
    else:
        n_c = int(r.integers(2, 10))
        p = r.normal(size=(n_c, dim))
        n = -p + 0.4 * r.normal(size=(n_c, dim))
    hv = (0.1 * r.normal(size=p.shape)).tolist() if r.random() < 0.3 else None
    ref = r.normal(size=dim).tolist() if r.random() < 0.3 else None
    build = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
    return build(p.tolist(), n.tolist(), gravity=gravity, hand_velocity=hv, reference_point=ref)


@pytest.mark.skipif(not HAVE_NUMBA, reason="the one-call path is the compiled engine's")
def test_one_call_equals_two_calls() -> None:
    statuses: Counter[str] = Counter()
    for seed in range(600):
        for tie_break in ("auto", "norm", "lp"):
            one, two = _grasp(seed), _grasp(seed)
            two.normalized()  # the two-call path: normalised problem first
            assert "_normalized" not in one.__dict__
            a = qg.predict_motion(one, tie_break=tie_break).to_dict()
            b = qg.predict_motion(two, tie_break=tie_break).to_dict()
            assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True), (seed, tie_break)
            statuses[a["status"]] += 1
    assert min(statuses[s] for s in ("first_order_stable", "indeterminate", "unstable")) >= 50, statuses


def test_kinetic_energy_tie_break_refused_without_inertia() -> None:
    g = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], gravity=qg.Gravity(1.0, [0, 1], [0, -9.81]))
    with pytest.raises(qg.GraspInputError, match="tie_break"):
        qg.predict_motion(g, tie_break="kinetic_energy")


@pytest.mark.parametrize("dim", [2, 3])
def test_mass_factor_is_the_cholesky_factor_of_the_mass_matrix(dim: int) -> None:
    rng = np.random.default_rng(dim)
    for _ in range(100):
        if dim == 2:
            inertia = float(rng.uniform(0.01, 2.0))
        else:
            a = rng.normal(size=(3, 3))
            inertia = (a @ a.T + 0.1 * np.eye(3)).tolist()
        g = qg.Gravity(float(rng.uniform(0.1, 5.0)), rng.normal(size=dim).tolist(),
                       [0.0] * (dim - 1) + [-9.81], inertia=inertia)
        ref = rng.normal(size=dim)
        r, m = g.mass_factor(ref), g.mass_matrix(ref)
        assert np.allclose(r, np.triu(r), rtol=0, atol=0)
        assert np.allclose(r.T @ r, m, rtol=1e-12, atol=1e-12 * np.abs(m).max())
        assert np.all(np.diag(r) > 0)
