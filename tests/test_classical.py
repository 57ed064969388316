"""The classical approach (Section II: all 2^n_c contact-mode combinations) against the LP.

An optimal pair (q_dot, c_n) of the velocity/force formulations is exactly a consistent
combination whose maintained set is the set of contacts tight at q_dot, so
:func:`classical_motion` and :func:`predict_motion` must agree on every grasp.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from quasigrasp import Grasp, GraspInputError, Gravity, predict_motion
from quasigrasp.motion import MotionResult, MotionStatus
from quasigrasp.motion.classical import (
    STATUS_CODES,
    ClassicalResult,
    classical_motion,
    classical_status,
)

FloatArray = NDArray[np.float64]
FOS = MotionStatus.FIRST_ORDER_STABLE
IND = MotionStatus.INDETERMINATE
UNS = MotionStatus.UNSTABLE
INF = MotionStatus.INFEASIBLE

KINDS = ("random", "inward", "box", "grid", "dup", "tight", "zero_g")


# ----------------------------------------------------------------------------- random grasps


def _unit(rng: np.random.Generator, dim: int, n: int) -> FloatArray:
    v = rng.normal(size=(n, dim))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def random_grasp(rng: np.random.Generator, dim: int, n_c: int, kind: str) -> Grasp:
    """Random points, normals, gravity and hand normal velocities; some kinds are degenerate.

    random: anything; inward: normals roughly towards the centre (more stable grasps);
    box / grid: axis-aligned normals on the faces of a cube (grid: points and centre of mass
    on a half-unit grid: many ties); dup: a contact listed twice (dependent columns);
    tight: b = W^T q for a random q at a random ~60 % of the contacts (degenerate vertices
    with b != 0); zero_g: no external wrench (every feasible q_dot is optimal).
    """
    n_q = 3 if dim == 2 else 6
    if kind in ("box", "grid"):
        axes = rng.integers(0, dim, n_c)
        sign = rng.choice([-1.0, 1.0], n_c)
        pts = rng.uniform(-1, 1, (n_c, dim))
        if kind == "grid":
            pts = np.round(pts * 2) / 2
        pts[np.arange(n_c), axes] = -sign
        nrm = np.zeros((n_c, dim))
        nrm[np.arange(n_c), axes] = sign
    else:
        pts = rng.uniform(-1, 1, (n_c, dim))
        nrm = _unit(rng, dim, n_c)
        if kind != "random":
            nrm = -pts / np.linalg.norm(pts, axis=1, keepdims=True) + 0.6 * nrm
    com = rng.uniform(-0.5, 0.5, dim)
    if kind == "grid":
        com = np.round(com * 2) / 2
    acc = np.zeros(dim)
    acc[dim - 1] = -9.81
    if rng.random() < 0.3:
        acc = 9.81 * _unit(rng, dim, 1)[0]
    u = rng.random()
    if u < 0.5:
        b = np.zeros(n_c)
    elif u < 0.75:
        b = rng.normal(size=n_c)
    else:
        b = rng.normal(size=n_c) * (rng.random(n_c) < 0.3)
    if kind == "dup":
        j = int(rng.integers(0, n_c))
        pts, nrm, b = np.vstack([pts, pts[j]]), np.vstack([nrm, nrm[j]]), np.append(b, b[j])
    make = Grasp.planar if dim == 2 else Grasp.spatial
    if kind == "tight":
        w = make(pts, nrm, external_wrench=np.zeros(n_q)).wrench_matrix
        b = w.T @ rng.normal(size=n_q) - rng.exponential(size=b.size) * (rng.random(b.size) < 0.4)
    if kind == "zero_g":
        return make(pts, nrm, external_wrench=np.zeros(n_q), hand_normal_velocity=b)
    gravity = Gravity(float(rng.uniform(0.5, 2.0)), com, acc)
    return make(pts, nrm, gravity=gravity, hand_normal_velocity=b)


def draw(seed: int, count: int, kinds: tuple[str, ...] = KINDS, max_n_c: int = 8) -> list[Grasp]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        kind = str(rng.choice(kinds))
        dim = 2 if rng.random() < 0.5 else 3
        top = min(max_n_c, 5) if kind == "zero_g" else max_n_c  # zero_g is the slow case
        out.append(random_grasp(rng, dim, int(rng.integers(1, top + 1)), kind))
    return out


# ----------------------------------------------------------------------------- comparison


def _close(x: FloatArray, y: FloatArray, tol: float = 1e-6) -> bool:
    scale = 1.0 + max(float(np.max(np.abs(x), initial=0.0)), float(np.max(np.abs(y), initial=0.0)))
    return bool(np.max(np.abs(np.asarray(x) - np.asarray(y)), initial=0.0) <= tol * scale)


def disagreement(grasp: Grasp, r: ClassicalResult, m: MotionResult) -> str | None:
    """Why the classical result r and the LP's m disagree, or None."""
    if r.status is not m.status:
        return f"status: classical {r.status.value}, LP {m.status.value}"
    if m.status in (UNS, INF):
        return None if not r.solutions else f"{m.status.value} but {len(r.solutions)} solutions"
    assert m.object_velocity is not None and m.contact_forces is not None
    w, g, b = grasp.wrench_matrix, grasp.external_wrench, grasp.hand_normal_velocity
    if m.status is FOS:
        if len(r.solutions) != 1 or not r.solutions[0].velocity_unique:
            return f"first_order_stable with {len(r.solutions)} solutions"
        s = r.solutions[0]
        if not _close(s.object_velocity, m.object_velocity):
            return f"q_dot {s.object_velocity} vs LP {m.object_velocity}"
        if s.contact_modes != m.contact_modes:
            return f"modes {s.contact_modes} vs LP {m.contact_modes}"
        if s.forces_unique and not _close(s.contact_forces, m.contact_forces):
            return f"forces {s.contact_forces} vs LP {m.contact_forces}"
        return None
    # indeterminate: every classical velocity is LP-optimal, and the LP's point is one of them
    if not r.solutions:
        return "indeterminate without solutions"
    q_lp = m.lp_velocity if m.lp_velocity is not None else m.object_velocity
    objective = float(-g @ q_lp)
    for s in r.solutions:
        q = s.object_velocity
        slack = w.T @ q - b
        if np.any(slack < -1e-7 * (1.0 + np.abs(w.T) @ np.abs(q) + np.abs(b))):
            return f"classical q_dot {q} violates (3) by {-slack.min()}"
        if abs(float(-g @ q) - objective) > 1e-7 * (1.0 + np.abs(g) @ (np.abs(q) + np.abs(q_lp))):
            return f"classical q_dot {q} has -g.q = {-g @ q}, LP optimum {objective}"
        if s.forces_unique and not _close(s.contact_forces, m.contact_forces):
            return f"unique forces {s.contact_forces} vs LP {m.contact_forces}"
    if m.contact_modes not in {s.contact_modes for s in r.solutions}:
        return f"the LP's modes {m.contact_modes} (at its least-norm q_dot) are not a classical solution"
    return None


@pytest.fixture(scope="module")
def random_draw() -> list[tuple[Grasp, ClassicalResult, MotionResult]]:
    grasps = draw(20240601, 2200)
    return [(g, classical_motion(g), predict_motion(g)) for g in grasps]


def test_classical_agrees_with_lp_on_random_grasps(
    random_draw: list[tuple[Grasp, ClassicalResult, MotionResult]],
) -> None:
    problems = []
    counts: dict[MotionStatus, int] = dict.fromkeys(MotionStatus, 0)
    for i, (g, r, m) in enumerate(random_draw):
        counts[m.status] += 1
        why = disagreement(g, r, m)
        if why is not None:
            problems.append(f"#{i}: {why}\n{json.dumps(g.to_dict())}")
    assert not problems, f"{len(problems)} disagreements:\n" + "\n".join(problems[:5])
    # the draw exercises every status, many times
    assert counts[FOS] >= 200 and counts[IND] >= 200, counts
    assert counts[UNS] >= 200 and counts[INF] >= 50, counts
    several = sum(len(r.solutions) > 1 for _, r, _ in random_draw)
    nonunique = sum(any(not s.velocity_unique for s in r.solutions) for _, r, _ in random_draw)
    assert several >= 50 and nonunique >= 100, (several, nonunique)


def test_the_comparison_can_fail(
    random_draw: list[tuple[Grasp, ClassicalResult, MotionResult]],
) -> None:
    """The checks of ``disagreement`` notice a wrong status, velocity or force."""
    from dataclasses import replace

    seen = set()
    for g, r, m in random_draw:
        gext = g.external_wrench
        if m.status in seen or m.status not in (FOS, IND) or not np.any(gext):
            continue
        seen.add(m.status)
        wrong = replace(r, status=UNS if m.status is FOS else FOS)
        assert disagreement(g, wrong, m) is not None
        s = r.solutions[0]
        # along g_ext: changes the potential-energy rate, so no longer LP-optimal
        moved = replace(s, object_velocity=s.object_velocity + 0.01 * gext / np.linalg.norm(gext))
        assert disagreement(g, replace(r, solutions=(moved, *r.solutions[1:])), m) is not None
    assert seen == {FOS, IND}


# ----------------------------------------------------------------------------- known situations

BOX_G = Gravity(1.0, [0, 1], [0, -9.81])
FLOOR = ([[-1, 0], [1, 0]], [[0, 1], [0, 1]])
CORNER = ([[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]])
TILTED = Gravity(1.0, [0, 1], [-6.0, -8.0])  # floor tilted down to the left (gravity tilted)


def _both(grasp: Grasp) -> tuple[ClassicalResult, MotionResult]:
    r, m = classical_motion(grasp), predict_motion(grasp)
    assert disagreement(grasp, r, m) is None
    return r, m


def test_box_on_level_floor_is_indeterminate() -> None:
    r, _ = _both(Grasp.planar(*FLOOR, gravity=BOX_G))
    assert r.status is IND and r.combinations_checked == 4
    assert len(r.solutions) == 1
    s = r.solutions[0]
    assert not s.velocity_unique and s.forces_unique
    assert s.contact_modes == ("maintained", "maintained")
    np.testing.assert_allclose(s.contact_forces, [4.905, 4.905], atol=1e-12)
    np.testing.assert_allclose(s.object_velocity, 0.0, atol=1e-12)  # least-norm representative


def test_box_on_floor_beside_a_wall_has_several_combinations() -> None:
    """It may stay, slide away from the wall, or stay touching it: two combinations."""
    r, _ = _both(Grasp.planar(*CORNER, gravity=BOX_G))
    assert r.status is IND
    modes = {s.contact_modes for s in r.solutions}
    assert modes == {("maintained",) * 3, ("maintained", "maintained", "breaking")}
    for s in r.solutions:
        np.testing.assert_allclose(s.contact_forces, [4.905, 4.905, 0.0], atol=1e-12)
        assert s.object_velocity[0] >= 0.0 and abs(s.object_velocity[1:]).max() < 1e-12
    sliding = next(s for s in r.solutions if s.contact_modes[2] == "breaking")
    assert sliding.object_velocity[0] > 0 and not sliding.velocity_unique
    staying = next(s for s in r.solutions if s.contact_modes[2] == "maintained")
    assert staying.velocity_unique


def test_spatial_box_on_table_is_indeterminate_with_nonunique_forces() -> None:
    pts = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
    g = Grasp.spatial(pts, [[0, 0, 1]] * 4, gravity=Gravity(2.0, [0.2, 0.1, 1], [0, 0, -10]))
    r, _ = _both(g)
    assert r.status is IND and r.combinations_checked == 16
    full = [s for s in r.solutions if s.contact_modes == ("maintained",) * 4]
    assert len(full) == 1 and not full[0].forces_unique and not full[0].velocity_unique
    c = full[0].contact_forces
    assert c.min() >= 0 and abs(c.sum() - 20.0) < 1e-9
    np.testing.assert_allclose(g.wrench_matrix @ c, -g.external_wrench, atol=1e-9)


def test_box_on_tilted_floor_is_unstable() -> None:
    r, m = _both(Grasp.planar(*FLOOR, gravity=TILTED))
    assert r.status is UNS and r.solutions == ()
    t = m.unstable_twist
    g = Grasp.planar(*FLOOR, gravity=TILTED)
    # W = [(0, 1, -1), (0, 1, 1)]: the twist keeps both floor contacts (W^T t >= 0) and lowers the
    # potential energy (-g^T t < 0, g = (-6, -8, 6): it slides down, to the left
    assert np.all(g.wrench_matrix.T @ t >= -1e-12), g.wrench_matrix.T @ t
    assert -g.external_wrench @ t < -1e-6 * np.linalg.norm(t) and t[0] < 0


def test_box_in_tilted_corner_is_first_order_stable_with_forces_by_hand() -> None:
    # (5): fx: c3 = 6;  fy: c1 + c2 = 8;  mz about the origin: -c1 + c2 - c3 + 6 = 0
    r, m = _both(Grasp.planar(*CORNER, gravity=TILTED))
    assert r.status is FOS and len(r.solutions) == 1
    s = r.solutions[0]
    assert s.velocity_unique and s.forces_unique and s.contact_modes == ("maintained",) * 3
    np.testing.assert_allclose(s.contact_forces, [4.0, 4.0, 6.0], atol=1e-12)
    np.testing.assert_allclose(s.object_velocity, 0.0, atol=1e-12)
    np.testing.assert_allclose(m.contact_forces, [4.0, 4.0, 6.0], atol=1e-9)


@pytest.mark.parametrize("vx", [0.1, -0.1])
def test_finger_pushes_or_retreats_in_tilted_corner(vx: float) -> None:
    """Pushed uphill or followed downhill, the box moves with the wall finger at its speed."""
    g = Grasp.planar(*CORNER, gravity=TILTED, hand_velocity=[[0, 0], [0, 0], [vx, 0]])
    r, _ = _both(g)
    assert r.status is FOS
    np.testing.assert_allclose(r.solutions[0].object_velocity, [vx, 0, 0], atol=1e-12)
    np.testing.assert_allclose(r.solutions[0].contact_forces, [4.0, 4.0, 6.0], atol=1e-12)


def test_two_fingers_squeezing_a_box_is_infeasible() -> None:
    g = Grasp.planar([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], gravity=BOX_G,
                     hand_velocity=[[0.1, 0], [-0.1, 0]])
    r, m = _both(g)
    assert r.status is INF and r.solutions == () and r.combinations_checked == 4
    # Farkas certificate: W c = 0 with W = [(1, 0, 0), (-1, 0, 0)] means c1 = c2, and (J theta_dot)^T c =
    # 0.1 c1 + 0.1 c2 > 0: the two fingers crush the box
    c = m.crushing_intensities
    np.testing.assert_allclose(c / c.max(), [1.0, 1.0], atol=1e-12)
    assert g.hand_normal_velocity @ c > 0


def test_results_are_in_physical_units() -> None:
    """Millimetres and millinewtons: the same grasp, scaled answers."""
    base = Grasp.planar(*CORNER, gravity=TILTED, hand_velocity=[[0, 0], [0, 0], [0.1, 0]])
    mm = Grasp.planar(np.array(CORNER[0]) * 1000.0, CORNER[1],
                      gravity=Gravity(1e3, [0, 1000], [-6.0, -8.0]),
                      hand_velocity=[[0, 0], [0, 0], [100.0, 0]])
    a, b = classical_motion(base).solutions[0], classical_motion(mm).solutions[0]
    np.testing.assert_allclose(b.object_velocity, [100.0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(b.contact_forces, 1e3 * a.contact_forces, rtol=1e-12)


# ----------------------------------------------------------------------------- square variant


def _nondegenerate_stable(r: ClassicalResult, n_q: int) -> bool:
    if r.status is not FOS:
        return False
    s = r.solutions[0]
    kept = [i for i, mode in enumerate(s.contact_modes) if mode == "maintained"]
    c = s.contact_forces
    return len(kept) == n_q and bool(np.all(c[kept] > 1e-6 * (1.0 + c.max())))


def test_square_variant_agrees_on_nondegenerate_stable_grasps(
    random_draw: list[tuple[Grasp, ClassicalResult, MotionResult]],
) -> None:
    checked = 0
    for g, r, _ in random_draw:
        if g.rank < g.n_q:
            continue
        sq = classical_motion(g, variant="square")
        assert sq.variant == "square" and not sq.complete
        if _nondegenerate_stable(r, g.n_q):
            checked += 1
            assert sq.status is FOS and len(sq.solutions) == 1
            a, s = r.solutions[0], sq.solutions[0]
            assert s.contact_modes == a.contact_modes
            assert _close(s.object_velocity, a.object_velocity, 1e-9)
            assert _close(s.contact_forces, a.contact_forces, 1e-9)
        elif r.status in (UNS, INF):
            # rank W_n = n_q: the polyhedron is pointed, so it is empty iff it has no vertex,
            # and bounded iff some vertex is optimal (a basic optimal dual exists)
            assert sq.status is r.status and sq.solutions == ()
    assert checked >= 80, checked


def test_square_variant_cannot_see_indeterminate_solutions() -> None:
    g = Grasp.planar(*CORNER, gravity=BOX_G)  # indeterminate: may slide away from the wall
    sq = classical_motion(g, variant="square")
    assert classical_motion(g).status is IND
    assert sq.status is FOS and sq.combinations_checked == 1 and not sq.complete
    # its one regular system keeps all three contacts: at rest, the floor carries the weight 9.81 evenly
    # (COM midway), the wall nothing; the sliding-away solution of the full enumeration is not seen
    assert len(sq.solutions) == 1
    s = sq.solutions[0]
    assert s.contact_modes == ("maintained",) * 3 and s.velocity_unique
    np.testing.assert_allclose(s.contact_forces, [4.905, 4.905, 0.0], atol=1e-12)
    np.testing.assert_allclose(s.object_velocity, 0.0, atol=1e-12)
    assert sq.message.startswith("square variant (exactly n_q maintained contacts; cannot see degenerate or "
                                 "indeterminate solutions)")


def test_square_variant_needs_full_rank() -> None:
    with pytest.raises(GraspInputError) as info:
        classical_motion(Grasp.planar(*FLOOR, gravity=BOX_G), variant="square")
    assert info.value.field == "variant"
    assert info.value.problem == ("'square' needs rank(W_n) = n_q = 3, got rank 2 (n_c = 2): no square system is "
                                  "regular; use variant='all'")
    with pytest.raises(GraspInputError) as info:
        classical_motion(Grasp.planar(*FLOOR, gravity=BOX_G), variant="some")
    assert str(info.value) == "variant: expected 'all' or 'square', got 'some'"


# ----------------------------------------------------------------------------- API details


def test_contact_count_guard() -> None:
    rng = np.random.default_rng(5)
    big = random_grasp(rng, 2, 17, "inward")
    with pytest.raises(GraspInputError) as info:
        classical_motion(big)
    assert info.value.field == "max_contacts"
    assert info.value.problem == ("n_c = 17 contacts exceeds max_contacts = 16: the classical approach enumerates "
                                  "2^n_c = 131072 combinations; pass force=True or raise max_contacts")
    small = random_grasp(rng, 2, 5, "inward")
    with pytest.raises(GraspInputError) as info:
        classical_motion(small, max_contacts=4)
    assert info.value.field == "max_contacts" and info.value.problem.startswith(
        "n_c = 5 contacts exceeds max_contacts = 4: the classical approach enumerates 2^n_c = 32 combinations")
    ng = small.normalized()
    with pytest.raises(GraspInputError) as info:
        classical_status(ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity,
                         max_contacts=4)
    assert info.value.field == "max_contacts" and info.value.problem.startswith("n_c = 5 contacts exceeds")
    assert classical_motion(small, max_contacts=4, force=True).combinations_checked == 32


def test_order_of_contacts_does_not_matter() -> None:
    rng = np.random.default_rng(11)
    for g in draw(3, 120):
        r = classical_motion(g)
        order = rng.permutation(g.n_c)
        p = classical_motion(g.permuted(order))
        assert p.status is r.status
        ours = {tuple(np.array(s.contact_modes)[order]) for s in r.solutions}
        assert {s.contact_modes for s in p.solutions} == ours


def test_classical_status_matches_classical_motion(
    random_draw: list[tuple[Grasp, ClassicalResult, MotionResult]],
) -> None:
    for g, r, _ in random_draw[:600]:
        ng = g.normalized()
        code, q = classical_status(ng.wrench_matrix, ng.external_wrench, ng.hand_normal_velocity)
        assert STATUS_CODES[code] is r.status
        if r.solutions:
            assert _close(ng.twist_to_physical(q), r.solutions[0].object_velocity, 1e-12)
        else:
            assert np.all(np.isnan(q))


def test_to_dict_is_json() -> None:
    r = classical_motion(Grasp.planar(*CORNER, gravity=BOX_G))
    d: dict[str, Any] = json.loads(json.dumps(r.to_dict()))
    assert d["status"] == "indeterminate" and d["variant"] == "all"
    assert d["combinations_checked"] == 8 and len(d["solutions"]) == 2
    assert set(d) == {"status", "variant", "complete", "combinations_checked", "solutions", "message"}
    assert d["complete"] is True
    # the box may stay against the wall (unique q_dot = 0) or slide away from it (any vx >= 0)
    by_mode = {tuple(s["contact_modes"]): s for s in d["solutions"]}
    assert set(by_mode) == {("maintained",) * 3, ("maintained", "maintained", "breaking")}
    for s in d["solutions"]:
        assert set(s) == {"contact_modes", "object_velocity", "contact_forces", "velocity_unique", "forces_unique"}
        assert s["contact_forces"] == pytest.approx([4.905, 4.905, 0.0], abs=1e-12) and s["forces_unique"] is True
    staying, sliding = by_mode[("maintained",) * 3], by_mode[("maintained", "maintained", "breaking")]
    assert staying["velocity_unique"] is True and staying["object_velocity"] == pytest.approx([0, 0, 0], abs=1e-12)
    assert sliding["velocity_unique"] is False and sliding["object_velocity"][0] > 0
    assert sliding["object_velocity"][1:] == pytest.approx([0, 0], abs=1e-12)


# ----------------------------------------------------------------------------- regression

# Found by the random comparison: for this (normalised) velocity formulation HiGHS's simplex
# (presolve off) answers "model status Unknown" (scipy's linprog with HiGHS says the same), and
# predict_motion used to raise RuntimeError (fixed in b4d34b3). The force formulation is
# infeasible (NNLS residual 0.65) and W^T q >= b is feasible, so the grasp is unstable
# (Theorem 4), as the classical enumeration says. (From a spatial grasp of 8 random contacts;
# the matrices are given so that the normalisation cannot hide it.)
HIGHS_UNKNOWN_W = [
    [-0.7562330668436128, -0.06522203203256317, 0.20296194186316496, 0.25261146169486254,
     0.10765570795773279, -0.8497882453769008, 0.49166530298648886, -0.7520805311680548],
    [-0.6099846541306877, 0.48067696225313417, -0.6170780086226962, 0.10461719457796212,
     0.32152418544242883, 0.5185511726519202, -0.2982604888403189, 0.542883789150668],
    [-0.23670714044440913, 0.8744688356348912, 0.7602770425505303, -0.9618953643817096,
     -0.9407616311902299, -0.09468167383695131, -0.8181111847639891, -0.37370050323138404],
    [0.1543454093447867, -0.04317978517962858, 0.3152544044034814, 0.9618953643817096,
     0.4412351486194668, 0.3320416015546522, 0.03154229003029098, -0.2119436100118657],
    [-0.14657731914602284, -0.40455195309257524, 0.0009032402616025194, -0.3685861204453562,
     0.03265135046106005, 0.4362463734501235, -0.40501128142896325, 0.1725693917855305],
    [-0.11537964967205844, 0.2191530706921399, -0.08342653118122136, 0.21252347779429137,
     0.061651835319507985, -0.5909166916071115, 0.1666119653513838, 0.6772369475313557],
]
HIGHS_UNKNOWN_G = [0.0, 0.0, -1.0, -0.10359925521792966, -0.5616271145133372, 0.0]
HIGHS_UNKNOWN_B = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]


def _highs_unknown() -> Grasp:
    return Grasp.from_matrices(HIGHS_UNKNOWN_W, HIGHS_UNKNOWN_G, HIGHS_UNKNOWN_B)


def test_highs_unknown_grasp_classical_says_unstable() -> None:
    g = _highs_unknown()
    r = classical_motion(g)
    assert r.status is UNS and r.solutions == ()
    from scipy.optimize import linprog, nnls

    ng = g.normalized()
    assert nnls(ng.wrench_matrix, -ng.external_wrench)[1] > 0.5  # no equilibrium
    feas = linprog(np.zeros(6), A_ub=-ng.wrench_matrix.T, b_ub=-ng.hand_normal_velocity,
                   bounds=[(None, None)] * 6, method="highs")
    assert feas.status == 0  # kinematically feasible


def test_highs_unknown_grasp_predict_motion_agrees() -> None:
    g = _highs_unknown()
    r, m = classical_motion(g), predict_motion(g)
    assert m.status is UNS and disagreement(g, r, m) is None
