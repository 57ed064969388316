"""Near-degenerate grasps (normals tilted by 1e-12 to 1e-5 rad, nearly coincident contacts,
nearly dependent wrenches, scales from 1e-9 to 1e9): no numerical trouble reaches a user, and
every engine gives the same status. Equilibrium is decided by one rule for every engine
(``|W c + g| <= feasibility`` on the normalised rows, whatever LP solver found c, and the same for a
crushing c); singular values of W_n below the rank tolerance are dropped before any LP; and a
grasp with a singular value between the rank tolerance and ``tolerances.conditioning`` (normals
through nearly one point) is decided in exact arithmetic. Before these rules 81 of the 10,000
grasps below got another status from HiGHS than from the dense simplex.
"""

from __future__ import annotations

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp import batch_kernels as bk
from quasigrasp.core.jit import HAVE_NUMBA, interpreted
from quasigrasp.core.linalg import conditioning_class
from quasigrasp.motion.velocity import ILL_CONDITIONED_NOTE

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="compares the compiled engine with HiGHS")


def _rot(v: np.ndarray, a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _draw(rng: np.random.Generator) -> qg.Grasp:
    kind = rng.integers(4)
    tilt = 10.0 ** rng.uniform(-12, -5) * rng.choice([-1.0, 1.0])
    scale = 10.0 ** rng.uniform(-9, 9)
    if kind == 0:  # two or three floor contacts, one normal tilted
        n_c = int(rng.integers(2, 4))
        pts = np.column_stack([np.linspace(-1, 1, n_c), np.zeros(n_c)])
        nrm = np.tile([0.0, 1.0], (n_c, 1))
        nrm[rng.integers(n_c)] = _rot(np.array([0.0, 1.0]), tilt)
    elif kind == 1:  # a V-groove whose walls are nearly parallel to the floor or to each other
        a = np.pi / 4 + tilt
        pts = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, -0.5]])
        nrm = np.array([[np.sin(a), np.cos(a)], [-np.sin(a), np.cos(a)], _rot(np.array([0.0, 1.0]), tilt)])
    elif kind == 2:  # nearly coincident contacts
        base = rng.normal(size=2)
        pts = np.array([base, base + tilt * rng.normal(size=2), rng.normal(size=2)])
        nrm = np.array([[0.0, 1.0], _rot(np.array([0.0, 1.0]), tilt), rng.normal(size=2)])
    else:  # nearly dependent wrenches: normals through nearly one point
        angles = rng.uniform(0, 2 * np.pi, size=4)
        pts = np.column_stack([np.cos(angles), np.sin(angles)])
        nrm = -pts + tilt * rng.normal(size=(4, 2))
    g = qg.Gravity(1.0, [0.0, 0.5 + 0.1 * rng.normal()], list(_rot(np.array([0.0, -9.81]), rng.normal() * 1e-3)))
    hand = None
    if rng.random() < 0.3:
        hand = np.zeros((len(pts), 2))
        hand[0] = [0.0, 0.05 * rng.normal()]
    gravity = qg.Gravity(g.mass, g.center_of_mass * scale, g.acceleration)
    return qg.Grasp.planar(pts * scale, nrm, gravity=gravity,
                           hand_velocity=None if hand is None else hand * scale)


@pytest.mark.parametrize("tilt", [1e-12, 1e-10, 5e-10, 1e-9, 4e-9, 5e-9, 1e-8, 3e-8, 1e-7, 1e-6, 1e-5])
def test_tilted_floor_one_answer(tilt: float) -> None:
    """Two floor contacts, one normal tilted: W c = -g needs c_2 sin(tilt) = 0 and a zero moment,
    so equilibrium fails by about 0.5 tilt (normalised); within the feasibility tolerance 1e-9
    the box may slide (indeterminate), beyond it the tilted normal pushes it away (unstable)."""
    g = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [np.sin(tilt), np.cos(tilt)]],
                        gravity=qg.Gravity(1.0, [0, 0.5], [0, -9.81]))
    expected = "indeterminate" if 0.5 * tilt <= 1e-9 else "unstable"
    assert qg.predict_motion(g, engine="fast").status.value == expected
    assert qg.predict_motion(g, engine="highs").status.value == expected
    w, gx, b, length, _ = g.centered_arrays()
    assert bk.predict_motion_batch(w[None], gx[None], b[None], length_scale=[length]).status_names() == [expected]


def _statuses(n: int) -> tuple[dict[str, int], list[tuple[int, str, str]], dict[int, list[tuple[qg.Grasp, str]]],
                             int]:
    rng = np.random.default_rng(1305)
    seen: dict[str, int] = {}
    disagreements = []
    by_shape: dict[int, list[tuple[qg.Grasp, str]]] = {}
    decided_exactly = 0
    for k in range(n):
        g = _draw(rng)
        fast = qg.predict_motion(g, engine="fast")  # neither raises: no numerical trouble reaches a user
        slow = qg.predict_motion(g, engine="highs")
        seen[fast.status.value] = seen.get(fast.status.value, 0) + 1
        if fast.status != slow.status:
            disagreements.append((k, fast.status.value, slow.status.value))
        if ILL_CONDITIONED_NOTE in fast.message:
            decided_exactly += 1
            assert fast.exact and slow.exact and ILL_CONDITIONED_NOTE in slow.message
        by_shape.setdefault(g.n_c, []).append((g, fast.status.value))
    return seen, disagreements, by_shape, decided_exactly


@pytest.mark.parametrize("n", [pytest.param(2000, id="2000"), pytest.param(10000, id="10000", marks=pytest.mark.slow)])
def test_engines_agree_on_near_degenerate_grasps(n: int) -> None:
    """The first 2,000 draws in the default run, all 10,000 in CI's slow step."""
    seen, disagreements, by_shape, decided_exactly = _statuses(n)
    assert disagreements == []
    # every status is drawn (most near-degenerate grasps under gravity fall: unstable); 3,797 of the
    # 10,000 (the tilted floors of three contacts, nearly dependent wrenches) are decided exactly
    assert seen["first_order_stable"] > 0.03 * n and seen["infeasible"] > 0.008 * n and seen["unstable"] > 0.9 * n
    assert 0.3 * n < decided_exactly < 0.45 * n
    # the batch kernel: the status of predict_motion for every grasp
    for items in by_shape.values():
        ngs = [g.normalized() for g, _ in items]
        batch = bk.predict_motion_batch(np.stack([x.wrench_matrix for x in ngs]),
                                        np.stack([x.external_wrench for x in ngs]),
                                        np.stack([x.hand_normal_velocity for x in ngs]), length_scale=np.ones(len(ngs)))
        assert batch.status_names() == [status for _, status in items]


def test_three_floor_contacts_one_tilted() -> None:
    """Three floor contacts make W_n of rank 2 plus the tilt: below the rank tolerance the tilt is
    dropped (a level floor: the box may slide, indeterminate); within the conditioning band the
    motion is decided exactly (the tilted normal cannot push: c = 0 there, the others hold the
    box, which may still slide: indeterminate too); beyond it, as before, on both engines."""
    for tilt, exact in ((1e-12, False), (1e-10, False), (1e-8, True), (1e-4, False)):
        pts = [[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]]
        nrm = [[np.sin(tilt), np.cos(tilt)], [0.0, 1.0], [0.0, 1.0]]
        g = qg.Grasp.planar(pts, nrm, gravity=qg.Gravity(1.0, [0, 0.5], [0, -9.81]))
        for engine in ("fast", "highs"):
            m = qg.predict_motion(g, engine=engine)
            assert m.status.value == "indeterminate", (tilt, engine)
            assert (ILL_CONDITIONED_NOTE in m.message) is exact and m.exact is exact


def test_classical_approach_agrees_where_well_conditioned() -> None:
    """The paper's classical approach (enumerating maintained and breaking contacts, in floating
    point, with neither rule above) gives the core's status on every draw whose W_n has no singular
    value between roundoff and ``conditioning`` times the largest (2,423 of the 10,000); inside
    that band it decides by its own tolerances, as the engines did before."""
    rng = np.random.default_rng(1305)
    compared = 0
    for _ in range(10000):
        g = _draw(rng)
        tol = g.tolerances
        kind, _ = interpreted(conditioning_class)(g.normalized().wrench_matrix, tol.roundoff, tol.rank,
                                                  tol.conditioning)
        if kind:
            continue
        compared += 1
        assert qg.classical_motion(g).status is qg.predict_motion(g, engine="fast").status
    assert compared > 2000
