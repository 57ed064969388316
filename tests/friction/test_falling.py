"""The falling motion of unstable grasps by Gauss's principle (issue 10, item 4): known answers and
an independent rigid-body simulator (MuJoCo, frictionless contacts) on random unstable grasps."""

from __future__ import annotations

import math

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.motion.falling import falling_applies, falling_motion


def tilted_box(theta: float, inertia: float | None = 0.5, reference=(0.0, 0.0)) -> qg.Grasp:
    g = 9.81
    return qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], reference_point=reference,
                           gravity=qg.Gravity(2.0, [0, 1], [-g * math.sin(theta), -g * math.cos(theta)], inertia))


@pytest.mark.parametrize("theta", [0.05, 0.3, 0.8, 1.2])
def test_box_on_a_tilted_frictionless_plane_slides_at_g_sin_theta(theta: float) -> None:
    m = qg.predict_motion(tilted_box(theta))
    assert m.status.value == "unstable"
    f = m.falling_acceleration
    assert f is not None
    np.testing.assert_allclose(f.acceleration, [-9.81 * math.sin(theta), 0, 0], atol=1e-12)
    assert f.staying_contacts == (0, 1) and f.breaking_contacts == ()
    # the plane carries the weight's normal part, m g cos theta, shared by the two corners
    np.testing.assert_allclose(f.contact_forces, [9.81 * math.cos(theta)] * 2, rtol=1e-12)
    np.testing.assert_allclose(f.normal_accelerations, 0.0, atol=0)
    assert f.direction @ tilted_box(theta).mass_matrix @ f.direction == pytest.approx(1.0)
    d = m.to_dict()["falling_acceleration"]
    assert d["staying_contacts"] == [0, 1] and d["acceleration"][0] == pytest.approx(-9.81 * math.sin(theta))


def test_reference_point_moves_the_twist_not_the_motion() -> None:
    a = falling_motion(tilted_box(0.3)).acceleration
    b = falling_motion(tilted_box(0.3, reference=(3.0, -2.0))).acceleration
    np.testing.assert_allclose(a, b, atol=1e-12)  # a translation: the same everywhere


def test_a_box_on_one_corner_tips_and_leaves_the_other() -> None:
    # a unit-square box resting on its left corner only, centre of mass to the right: it turns clockwise
    box = qg.Grasp.planar([[0, 0]], [[0, 1]], gravity=qg.Gravity(1.0, [0.5, 0.5], [0, -9.81], 1 / 6))
    f = falling_motion(box)
    # about the corner: I_corner = 1/6 + 0.5 = 2/3; torque -0.5 g; the corner's vertical
    # acceleration stays 0 and its horizontal one follows from the constraint (the force is normal)
    assert f.acceleration[2] < 0 and f.staying_contacts == (0,)
    m = box.mass_matrix
    # Newton-Euler with the contact force: M a = g + W c
    np.testing.assert_allclose(m @ f.acceleration, box.external_wrench + box.wrench_matrix @ f.contact_forces,
                               atol=1e-12)
    assert abs(box.wrench_matrix[:, 0] @ f.acceleration) <= 1e-12


def test_only_unstable_grasps_with_inertia_and_the_hand_at_rest() -> None:
    stable = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], gravity=qg.Gravity(1.0, [0, 1], [0, -9.81], 0.5))
    assert qg.predict_motion(stable).falling_acceleration is None
    np.testing.assert_array_equal(falling_motion(stable).acceleration, 0.0)  # it stays
    assert qg.predict_motion(tilted_box(0.3, inertia=None)).falling_acceleration is None
    assert falling_applies(tilted_box(0.3, inertia=None)) is not None
    moving = tilted_box(0.3).with_changes(hand_normal_velocity=np.array([0.1, 0.0]))
    assert falling_applies(moving) == "needs the hand at rest (J_n theta_dot = 0)"
    with pytest.raises(qg.GraspInputError, match=r"^gravity.inertia: "):
        falling_motion(tilted_box(0.3, inertia=None))


# ------------------------------------------------------------------------------ MuJoCo
def _mujoco_model(g: qg.Grasp, dt: float, timeconst: float, rho: float = 1e-3) -> str:
    """The grasp as a MuJoCo scene: the object a free body (planar: two slides and a hinge) with the
    grasp's mass and inertia, each contact a small sphere on the object touching a fixed plane of
    the hand (the contact normal), frictionless (condim 1), nothing else colliding."""
    gv = g.gravity
    ref = g.reference_point
    com = gv.center_of_mass - ref

    def pos3(v: np.ndarray) -> np.ndarray:
        return np.array([v[0], v[1], 0.0]) if len(v) == 2 else np.asarray(v, dtype=float)

    if g.dimension == 2:
        joints = ('<joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 1 0"/>'
                  '<joint type="hinge" axis="0 0 1"/>')
        i = gv.inertia
        inertial = f'<inertial pos="{com[0]} {com[1]} 0" mass="{gv.mass}" diaginertia="{i} {i} {i}"/>'
    else:
        joints = "<freejoint/>"
        i = np.asarray(gv.inertia)
        inertial = (f'<inertial pos="{com[0]} {com[1]} {com[2]}" mass="{gv.mass}" fullinertia="{i[0, 0]} '
                    f'{i[1, 1]} {i[2, 2]} {i[0, 1]} {i[0, 2]} {i[1, 2]}"/>')
    acc = pos3(gv.acceleration)
    spheres, planes, pairs = [], [], []
    for k, (p, n) in enumerate(zip(g.points, g.normals, strict=True)):
        c = pos3(p - ref) + rho * pos3(n)
        spheres.append(f'<geom name="s{k}" type="sphere" size="{rho}" pos="{c[0]} {c[1]} {c[2]}" '
                       'contype="0" conaffinity="0"/>')
        z = pos3(n)
        x = np.cross([1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0], z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        w = pos3(p)
        planes.append(f'<geom name="p{k}" type="plane" size="0 0 1" pos="{w[0]} {w[1]} {w[2]}" '
                      f'xyaxes="{x[0]} {x[1]} {x[2]} {y[0]} {y[1]} {y[2]}" contype="0" conaffinity="0"/>')
        pairs.append(f'<pair geom1="p{k}" geom2="s{k}" condim="1" solref="{timeconst} 1"/>')
    r = pos3(ref)
    return (f'<mujoco><option timestep="{dt}" gravity="{acc[0]} {acc[1]} {acc[2]}" integrator="Euler"/>'
            f'<worldbody>{"".join(planes)}<body pos="{r[0]} {r[1]} {r[2]}">{joints}{inertial}{"".join(spheres)}'
            f'</body></worldbody><contact>{"".join(pairs)}</contact></mujoco>')


def _simulated_velocity(g: qg.Grasp, duration: float = 2e-3, dt: float = 1e-6) -> np.ndarray:
    """The object's twist (about the reference point) after ``duration`` from rest, by MuJoCo with
    stiff contacts (time constant 20 dt)."""
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_string(_mujoco_model(g, dt, 20 * dt))
    data = mujoco.MjData(model)
    for _ in range(round(duration / dt)):
        mujoco.mj_step(model, data)
    v = data.qvel.copy()
    if g.dimension == 3:  # a free joint's angular velocity is in the body frame
        v[3:] = data.xmat[1].reshape(3, 3) @ v[3:]
    return v


def _random_unstable(rng: np.random.Generator, dim: int) -> qg.Grasp:
    while True:
        n_c = int(rng.integers(1, 5 if dim == 2 else 7))
        pts, nrm = [], []
        for _ in range(n_c):  # contacts on the faces of the box [-1, 1]^dim, inward normals
            axis, side = rng.integers(dim), float(rng.choice([-1.0, 1.0]))
            p = rng.uniform(-1, 1, dim)
            p[axis] = side
            n = np.zeros(dim)
            n[axis] = -side
            pts.append(p)
            nrm.append(n)
        acc = rng.normal(size=dim)
        acc *= 9.81 / np.linalg.norm(acc)
        if dim == 2:
            inertia: object = rng.uniform(0.2, 1.0)
        else:  # a box's principal moments, turned
            s = rng.uniform(0.3, 1.5, 3)
            principal = np.array([s[1] ** 2 + s[2] ** 2, s[0] ** 2 + s[2] ** 2, s[0] ** 2 + s[1] ** 2]) / 12
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            inertia = q @ np.diag(principal) @ q.T
        gravity = qg.Gravity(rng.uniform(0.5, 2.0), rng.uniform(-0.5, 0.5, dim), acc, inertia)
        make = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
        g = make(pts, nrm, gravity=gravity, reference_point=rng.uniform(-1, 1, dim))
        if qg.predict_motion(g).status.value == "unstable":
            return g


def _cosine(g: qg.Grasp, a: np.ndarray, b: np.ndarray) -> float:
    m = g.mass_matrix  # the kinetic-energy inner product: independent of units and reference point
    return float(a @ m @ b / math.sqrt((a @ m @ a) * (b @ m @ b)))


@pytest.mark.parametrize("dim", [2, 3])
def test_falling_direction_agrees_with_mujoco(dim: int) -> None:
    pytest.importorskip("mujoco")
    rng = np.random.default_rng(2024 + dim)
    cosines, certificate = [], []
    for _ in range(20):
        g = _random_unstable(rng, dim)
        m = qg.predict_motion(g)
        v = _simulated_velocity(g)
        cosines.append(_cosine(g, m.falling_acceleration.acceleration, v))
        if m.unstable_twist is not None:
            certificate.append(_cosine(g, m.unstable_twist, v))
    cosines_arr = np.array(cosines)
    # Gauss's principle is the motion: the velocity after 2 ms points along the acceleration
    assert cosines_arr.min() > 0.99999, np.sort(cosines_arr)[:5]
    # the LP's certificate is only a descent direction
    assert min(certificate) < 0.999
