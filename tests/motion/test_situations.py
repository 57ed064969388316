"""Motion prediction (Sections II, III-D, IV) on situations whose answer is known from
mechanics, planar and spatial, each with its contacts listed in several orders, and the
same situations in other units (mm vs m, kN vs N)."""

from __future__ import annotations

import math

import _gen as gen
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quasigrasp as qg
from quasigrasp.motion.forces import force_indeterminacy

HYP = settings(derandomize=True, max_examples=15, deadline=None)
MASS, G0 = 2.0, 9.81
WEIGHT = MASS * G0
FOS, IND, UNS, INF = "first_order_stable", "indeterminate", "unstable", "infeasible"


def tilted(alpha: float) -> np.ndarray:
    """Gravity for a floor tilted by alpha (down to the left): the frame stays with the floor."""
    return G0 * np.array([-math.sin(alpha), -math.cos(alpha)])


def orders(n_c: int) -> list[list[int]]:
    rng = np.random.default_rng(n_c)
    out = [list(range(n_c))[::-1]]
    for _ in range(2):
        out.append(rng.permutation(n_c).tolist())
    return out


def run(grasp: qg.Grasp, status: str, forces_unique: bool = True) -> qg.MotionResult:
    """predict_motion, with the status, q_dot and (if unique) forces checked in other orders."""
    m = qg.predict_motion(grasp)
    assert m.status.value == status, m.message
    for order in orders(grasp.n_c):
        mp = qg.predict_motion(grasp.permuted(order))
        assert mp.status.value == status, order
        if m.object_velocity is not None:
            np.testing.assert_allclose(mp.object_velocity, m.object_velocity, atol=1e-9)
        if forces_unique and m.contact_forces is not None:
            np.testing.assert_allclose(mp.contact_forces, m.contact_forces[order], atol=1e-9 * WEIGHT)
    return m


def check_equilibrium(grasp: qg.Grasp, m: qg.MotionResult) -> None:
    w = gen.wrench_matrix(grasp.points, grasp.normals)
    np.testing.assert_allclose(w @ m.contact_forces, -grasp.external_wrench, atol=1e-9 * WEIGHT)
    assert np.all(m.contact_forces >= -1e-12)


def check_descent(grasp: qg.Grasp, m: qg.MotionResult) -> None:
    t = m.unstable_twist
    assert t is not None
    w = gen.wrench_matrix(grasp.points, grasp.normals)
    assert np.all(w.T @ t >= -1e-9), w.T @ t
    assert grasp.external_wrench @ t > 1e-6 * np.linalg.norm(grasp.external_wrench)


def check_crushing(grasp: qg.Grasp, m: qg.MotionResult) -> None:
    c = m.crushing_intensities
    assert c is not None
    w = gen.wrench_matrix(grasp.points, grasp.normals)
    assert np.all(c >= -1e-12)
    np.testing.assert_allclose(w @ c, 0.0, atol=1e-9 * np.abs(c).max())
    assert grasp.hand_normal_velocity @ c > 1e-9


# ----------------------------------------------------------------- planar situations
FLOOR2 = ([[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]])
WALL = ([-1.0, 0.5], [1.0, 0.0])  # a left wall (or finger) touching the box's side


@HYP
@given(xc=st.floats(-0.9, 0.9))
def test_box_on_level_floor_is_indeterminate_with_moment_balance_forces(xc):
    g = qg.Grasp.planar(*FLOOR2, gravity=qg.Gravity(MASS, [xc, 1.0], [0.0, -G0]))
    m = run(g, IND)
    np.testing.assert_allclose(m.contact_forces, [WEIGHT * (1 - xc) / 2, WEIGHT * (1 + xc) / 2], rtol=1e-9)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)  # least-norm optimal q_dot
    # it can slide: (1, 0, 0) is a free direction
    d = m.free_directions
    assert d is not None and d.shape[1] == 1
    np.testing.assert_allclose(np.abs(d[:, 0]), [1.0, 0.0, 0.0], atol=1e-9)
    assert m.corollary_5_2 is True
    assert force_indeterminacy(g, m).unique is True


def test_box_on_three_collinear_floor_contacts_forces_not_unique():
    g = qg.Grasp.planar([[-1, 0], [0, 0], [1, 0]], [[0, 1]] * 3, gravity=qg.Gravity(MASS, [0.0, 1.0], [0, -G0]))
    m = run(g, IND, forces_unique=False)
    check_equilibrium(g, m)
    fa = force_indeterminacy(g, m)
    assert fa.unique is False
    # c1 = c3 (moments), c1 + c2 + c3 = W: c1, c3 in [0, W/2], c2 in [0, W]
    np.testing.assert_allclose(fa.lower, 0.0, atol=1e-9 * WEIGHT)
    np.testing.assert_allclose(fa.upper, [WEIGHT / 2, WEIGHT, WEIGHT / 2], rtol=1e-7)


@HYP
@given(alpha=st.floats(0.05, 1.3), xc=st.floats(-0.8, 0.8))
def test_box_on_tilted_floor_is_unstable(alpha, xc):
    g = qg.Grasp.planar(*FLOOR2, gravity=qg.Gravity(MASS, [xc, 1.0], tilted(alpha)))
    m = run(g, UNS)
    assert m.object_velocity is None and m.contact_forces is None
    check_descent(g, m)


def corner(alpha: float, hand: list | None = None) -> qg.Grasp:
    pts = [*FLOOR2[0], WALL[0]]
    nrm = [*FLOOR2[1], WALL[1]]
    return qg.Grasp.planar(pts, nrm, gravity=qg.Gravity(MASS, [0.0, 1.0], tilted(alpha)), hand_velocity=hand)


def corner_forces(alpha: float) -> np.ndarray:
    """By hand: the wall takes the downhill weight, the floor the rest by moments about O."""
    wall = WEIGHT * math.sin(alpha)
    normal = WEIGHT * math.cos(alpha)
    return np.array([(normal + 0.5 * wall) / 2, (normal - 0.5 * wall) / 2, wall])


@HYP
@given(alpha=st.floats(0.05, 1.0))
def test_box_in_tilted_corner_is_first_order_stable_with_exact_forces(alpha):
    g = corner(alpha)
    m = run(g, FOS)
    expected = corner_forces(alpha)
    np.testing.assert_allclose(m.contact_forces, expected, rtol=1e-9)
    np.testing.assert_allclose(m.contact_forces, np.linalg.solve(g.wrench_matrix, -g.external_wrench), rtol=1e-9)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    assert m.contact_modes == ("maintained",) * 3
    assert force_indeterminacy(g, m).unique is True


@HYP
@given(alpha=st.floats(0.05, 1.0), v=st.floats(0.01, 5.0), tangential=st.floats(-1, 1))
def test_box_pushed_uphill_by_a_finger_slides_at_the_finger_speed(alpha, v, tangential):
    g = corner(alpha, hand=[[0, 0], [0, 0], [v, tangential]])
    m = run(g, FOS)
    np.testing.assert_allclose(m.object_velocity, [v, 0.0, 0.0], atol=1e-12 * (1 + v), rtol=1e-9)
    np.testing.assert_allclose(m.contact_forces, corner_forces(alpha), rtol=1e-9)
    assert m.power == pytest.approx(WEIGHT * math.sin(alpha) * v, rel=1e-9)  # lifting along the slope
    assert m.hand_power == pytest.approx(m.power, rel=1e-9)


@HYP
@given(alpha=st.floats(0.05, 1.0), v=st.floats(0.01, 5.0))
def test_box_follows_a_retreating_finger_down_the_slope(alpha, v):
    g = corner(alpha, hand=[[0, 0], [0, 0], [-v, 0]])
    m = run(g, FOS)
    np.testing.assert_allclose(m.object_velocity, [-v, 0.0, 0.0], atol=1e-12 * (1 + v), rtol=1e-9)
    assert m.contact_modes == ("maintained",) * 3
    assert m.power == pytest.approx(-WEIGHT * math.sin(alpha) * v, rel=1e-9)


def test_box_on_level_floor_pushed_sideways_is_indeterminate_least_norm_speed():
    """Level floor, finger pushing: any speed >= v is optimal; the least-norm one is v."""
    g = qg.Grasp.planar([*FLOOR2[0], WALL[0]], [*FLOOR2[1], WALL[1]],
                        gravity=qg.Gravity(MASS, [0.0, 1.0], [0.0, -G0]), hand_velocity=[[0, 0], [0, 0], [0.3, 0]])
    m = run(g, IND)
    np.testing.assert_allclose(m.object_velocity, [0.3, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(m.contact_forces, [WEIGHT / 2, WEIGHT / 2, 0.0], atol=1e-9 * WEIGHT)


@pytest.mark.parametrize("floor", [False, True])
def test_box_squeezed_by_two_approaching_fingers_is_infeasible(floor):
    pts = [[-1.0, 0.5], [1.0, 0.5]]
    nrm = [[1.0, 0.0], [-1.0, 0.0]]
    hand = [[0.2, 0.0], [-0.1, 0.0]]
    if floor:
        pts += FLOOR2[0]
        nrm += FLOOR2[1]
        hand += [[0, 0], [0, 0]]
    g = qg.Grasp.planar(pts, nrm, gravity=qg.Gravity(MASS, [0.0, 1.0], [0, -G0]), hand_velocity=hand)
    m = run(g, INF)
    assert m.object_velocity is None
    check_crushing(g, m)


def groove(beta: float, com: list[float]) -> qg.Grasp:
    """V-groove: contacts at (-1, 0), (1, 0), faces tilted by beta; normals meet at (0, cot beta)."""
    n = [[math.sin(beta), math.cos(beta)], [-math.sin(beta), math.cos(beta)]]
    return qg.Grasp.planar([[-1.0, 0.0], [1.0, 0.0]], n, gravity=qg.Gravity(MASS, com, [0.0, -G0]))


@HYP
@given(beta=st.floats(0.2, 1.3), yc=st.floats(-1.0, 3.0))
def test_v_groove_centre_below_normals_intersection_is_indeterminate_rotation(beta, yc):
    g = groove(beta, [0.0, yc])
    m = run(g, IND)
    np.testing.assert_allclose(m.contact_forces, [WEIGHT / (2 * math.cos(beta))] * 2, rtol=1e-9)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    d = m.free_directions
    assert d is not None and d.shape[1] == 1
    # rotation about X = (0, cot beta): the reference point O moves with w x (O - X) = (w cot beta, 0)
    expected = np.array([1.0 / math.tan(beta), 0.0, 1.0])
    expected /= np.linalg.norm(expected)
    assert abs(abs(d[:, 0] @ expected) - 1.0) < 1e-9
    assert m.corollary_5_2 is True


@HYP
@given(beta=st.floats(0.2, 1.3), xc=st.sampled_from([-0.3, 0.05, 0.4]), yc=st.floats(-1.0, 3.0))
def test_v_groove_centre_beside_the_intersection_is_unstable(beta, xc, yc):
    g = groove(beta, [xc, yc])
    m = run(g, UNS)
    check_descent(g, m)


# ----------------------------------------------------------------- spatial situations
CUBE_FLOOR4 = [[0.5, 0.5, 0.0], [0.5, -0.5, 0.0], [-0.5, -0.5, 0.0], [-0.5, 0.5, 0.0]]
UP = [0.0, 0.0, 1.0]


def test_cube_on_floor_is_indeterminate_it_can_slide():
    g = qg.Grasp.spatial(CUBE_FLOOR4, [UP] * 4, gravity=qg.Gravity(MASS, [0, 0, 0.5], [0, 0, -G0]))
    m = run(g, IND, forces_unique=False)
    check_equilibrium(g, m)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    # free directions span null(W_ac^T) for the active contacts of the returned intensities
    # (eq 43): that always contains sliding (vx, vy) and spinning (wz); W_ac depends on which
    # optimal intensities come back (two diagonal corners carry everything at a vertex)
    d = m.free_directions
    w_ac = g.wrench_matrix[:, list(m.active_contacts)]
    np.testing.assert_allclose(w_ac.T @ d, 0.0, atol=1e-9)
    proj = d @ np.linalg.pinv(d)
    for k in (0, 1, 5):
        e = np.eye(6)[k]
        np.testing.assert_allclose(proj @ e, e, atol=1e-9)
    fa = force_indeterminacy(g, m)
    assert fa.unique is False
    # c = W/4 + t (1, -1, 1, -1), |t| <= W/4
    np.testing.assert_allclose(fa.lower, 0.0, atol=1e-9 * WEIGHT)
    np.testing.assert_allclose(fa.upper, [WEIGHT / 2] * 4, rtol=1e-7)


def test_cube_on_three_floor_contacts_has_unique_forces():
    pts = [[0.5, 0.5, 0.0], [0.5, -0.5, 0.0], [-0.5, 0.0, 0.0]]
    g = qg.Grasp.spatial(pts, [UP] * 3, gravity=qg.Gravity(MASS, [0.1, 0.05, 0.5], [0, 0, -G0]))
    m = run(g, IND)
    # fz, mx = sum y c, my = -sum x c against the weight at (0.1, 0.05)
    a = np.array([[1.0, 1.0, 1.0], [0.5, -0.5, 0.0], [-0.5, -0.5, 0.5]])
    rhs = np.array([WEIGHT, 0.05 * WEIGHT, -0.1 * WEIGHT])
    np.testing.assert_allclose(m.contact_forces, np.linalg.solve(a, rhs), rtol=1e-9)
    assert force_indeterminacy(g, m).unique is True


@HYP
@given(alpha=st.floats(0.05, 1.2), phi=st.floats(0, 2 * math.pi))
def test_cube_on_tilted_floor_is_unstable(alpha, phi):
    acc = -G0 * np.array([math.sin(alpha) * math.cos(phi), math.sin(alpha) * math.sin(phi), math.cos(alpha)])
    g = qg.Grasp.spatial(CUBE_FLOOR4, [UP] * 4, gravity=qg.Gravity(MASS, [0, 0, 0.5], acc))
    m = run(g, UNS)
    check_descent(g, m)


CORNER3_POINTS = [[0.2, 0.2, 0.0], [0.8, 0.3, 0.0], [0.4, 0.8, 0.0],  # floor z = 0
                  [0.0, 0.3, 0.3], [0.0, 0.7, 0.8],  # wall x = 0
                  [0.5, 0.0, 0.5]]  # wall y = 0
CORNER3_NORMALS = [UP] * 3 + [[1.0, 0, 0]] * 2 + [[0, 1.0, 0]]
CORNER3_ACC = -G0 * np.array([0.3, 0.2, 1.0]) / np.linalg.norm([0.3, 0.2, 1.0])  # into the corner


def cube_corner(hand=None, acc=CORNER3_ACC) -> qg.Grasp:
    return qg.Grasp.spatial(CORNER3_POINTS, CORNER3_NORMALS, gravity=qg.Gravity(MASS, [0.5, 0.5, 0.5], acc),
                            hand_velocity=hand)


def test_cube_in_tilted_corner_is_first_order_stable():
    g = cube_corner()
    w = gen.wrench_matrix(np.array(CORNER3_POINTS), np.array(CORNER3_NORMALS))
    f = MASS * CORNER3_ACC
    g_ext = np.concatenate([f, np.cross([0.5, 0.5, 0.5], f)])
    expected = np.linalg.solve(w, -g_ext)
    assert np.all(expected > 0.05 * WEIGHT)  # the configuration really holds with all six contacts
    m = run(g, FOS)
    np.testing.assert_allclose(m.contact_forces, expected, rtol=1e-9)
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    assert force_indeterminacy(g, m).unique is True


@pytest.mark.parametrize("v", [0.05, 2.0])
def test_cube_follows_retreating_finger_in_corner(v):
    hand = np.zeros((6, 3))
    hand[5] = [0.3, -v, 0.1]  # the y-wall is a finger moving away (tangential part irrelevant)
    m = run(cube_corner(hand), FOS)
    np.testing.assert_allclose(m.object_velocity, [0, -v, 0, 0, 0, 0], atol=1e-12, rtol=1e-9)
    hand[5] = [0.0, v, 0.0]  # pushing the cube into the x-wall side: it slides along +y
    m = run(cube_corner(hand), FOS)
    np.testing.assert_allclose(m.object_velocity, [0, v, 0, 0, 0, 0], atol=1e-12, rtol=1e-9)


def test_cube_squeezed_by_opposing_fingers_is_infeasible():
    pts = [*CUBE_FLOOR4, [-0.5, 0.1, 0.5], [0.5, 0.1, 0.5]]  # on one line
    nrm = [UP] * 4 + [[1, 0, 0], [-1, 0, 0]]
    hand = np.zeros((6, 3))
    hand[4] = [0.1, 0, 0]
    hand[5] = [-0.1, 0.2, 0]
    g = qg.Grasp.spatial(pts, nrm, gravity=qg.Gravity(MASS, [0, 0, 0.5], [0, 0, -G0]), hand_velocity=hand)
    m = run(g, INF)
    check_crushing(g, m)


# ----------------------------------------------------------------- units
L, F = 1000.0, 1e-3  # metres -> millimetres, newtons -> kilonewtons


def planar_in_units(case: str, length: float, force: float) -> qg.Grasp:
    a = 0.4
    pts = np.array([*FLOOR2[0], WALL[0]]) * length
    nrm = [*FLOOR2[1], WALL[1]]
    hand = np.zeros((3, 2))
    acc = tilted(a)
    if case == "push":
        hand[2] = [0.25 * length, 0.0]
    elif case == "level_push":
        hand[2] = [0.25 * length, 0.0]
        acc = np.array([0.0, -G0])
    elif case == "tilted_floor":
        pts, nrm, hand = pts[:2], nrm[:2], hand[:2]
    elif case == "squeeze":
        hand[2] = [0.25 * length, 0.0]
        pts = np.vstack([pts, [[1.0 * length, 0.5 * length]]])
        nrm = [*nrm, [-1.0, 0.0]]
        hand = np.vstack([hand, [[-0.1 * length, 0]]])
    return qg.Grasp.planar(pts, nrm, gravity=qg.Gravity(MASS * force, np.array([0.0, 1.0]) * length, acc),
                           hand_velocity=hand)


@pytest.mark.parametrize("case,status", [("push", FOS), ("corner", FOS), ("level_push", IND),
                                         ("tilted_floor", UNS), ("squeeze", INF)])
def test_units_mm_kn_vs_m_n_planar(case, status):
    base = qg.predict_motion(planar_in_units(case, 1.0, 1.0))
    scaled = qg.predict_motion(planar_in_units(case, L, F))
    assert base.status.value == scaled.status.value == status
    if status in (FOS, IND):
        # by hand, in metres and newtons: the wall finger pushes at 0.25 (uphill, or on the level floor where
        # 0.25 is the least-norm speed), or the box rests in the corner; forces of (5) or the level floor's
        speed = 0.0 if case == "corner" else 0.25
        np.testing.assert_allclose(base.object_velocity, [speed, 0.0, 0.0], atol=1e-9)
        forces = [WEIGHT / 2, WEIGHT / 2, 0.0] if case == "level_push" else corner_forces(0.4)
        np.testing.assert_allclose(base.contact_forces, forces, rtol=1e-9, atol=1e-9 * WEIGHT)
        np.testing.assert_allclose(scaled.object_velocity[:2], L * base.object_velocity[:2], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(scaled.object_velocity[2], base.object_velocity[2], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(scaled.contact_forces, F * base.contact_forces, rtol=1e-9, atol=1e-12 * F)
    elif status == UNS:  # in both units: a kinematically feasible twist that lowers the potential energy
        check_descent(planar_in_units(case, 1.0, 1.0), base)
        check_descent(planar_in_units(case, L, F), scaled)
    else:  # in both units: intensities that the two approaching fingers would have to exceed without bound
        check_crushing(planar_in_units(case, 1.0, 1.0), base)
        check_crushing(planar_in_units(case, L, F), scaled)


@pytest.mark.parametrize("with_finger", [False, True])
def test_units_mm_kn_vs_m_n_spatial_with_external_wrench(with_finger):
    pts = np.array(CORNER3_POINTS)
    f = MASS * CORNER3_ACC
    wrench = np.concatenate([f, np.cross([0.5, 0.5, 0.5], f)])
    hand = np.zeros((6, 3))
    if with_finger:
        hand[5] = [0.0, -0.3, 0.0]

    def build(length, force):
        w = wrench * np.repeat([force, force * length], 3)
        return qg.Grasp.spatial(pts * length, CORNER3_NORMALS, external_wrench=w, hand_velocity=hand * length)

    base, scaled = qg.predict_motion(build(1.0, 1.0)), qg.predict_motion(build(L, F))
    assert base.status.value == scaled.status.value == FOS
    np.testing.assert_allclose(scaled.object_velocity[:3], L * base.object_velocity[:3], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(scaled.object_velocity[3:], base.object_velocity[3:], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(scaled.contact_forces, F * base.contact_forces, rtol=1e-9)


# ----------------------------------------------------------------- rounding-size hand velocities
def fingers_on_floor(theta: float) -> qg.Grasp:
    """A box on a floor between two fingers that slide tangentially (upward) along its sides,
    the whole scene rotated by theta: J_n theta_dot is zero up to rounding (~1e-17)."""
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    pts = np.array([[-1, 0.5], [1, 0.5], [-0.5, 0], [0.5, 0]]) @ rot.T
    nrm = np.array([[1.0, 0], [-1, 0], [0, 1], [0, 1]]) @ rot.T
    hand = np.zeros((4, 2))
    hand[:2] = 0.7 * np.c_[-nrm[:2, 1], nrm[:2, 0]]
    return qg.Grasp.planar(pts, nrm, gravity=qg.Gravity(MASS, rot @ [0, 1], rot @ [0, -G0]), hand_velocity=hand)


def check_fingers_on_floor(m: qg.MotionResult) -> None:
    """b = 0: the box stays put (the fingers pin vx, the floor vy and w); the floor carries the weight
    evenly (COM midway); the opposing fingers press equally (c1 = c2, any size: their sum is not fixed)."""
    assert m.status.value == FOS
    np.testing.assert_allclose(m.object_velocity, 0.0, atol=1e-12)
    np.testing.assert_allclose(m.contact_forces[2:], [WEIGHT / 2, WEIGHT / 2], rtol=1e-9)
    assert m.contact_forces[0] == pytest.approx(m.contact_forces[1], abs=1e-9 * WEIGHT)
    assert m.contact_modes == ("maintained",) * 4
    assert m.power == pytest.approx(0.0, abs=1e-12) and m.hand_power == pytest.approx(0.0, abs=1e-12)


def test_tangential_finger_motion_is_first_order_stable_in_an_axis_aligned_frame():
    check_fingers_on_floor(qg.predict_motion(fingers_on_floor(0.0)))


@pytest.mark.parametrize("theta", [0.2, 0.3])
def test_tangential_finger_motion_status_does_not_depend_on_the_frame(theta):
    check_fingers_on_floor(qg.predict_motion(fingers_on_floor(theta)))
