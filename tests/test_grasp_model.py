"""The grasp model: W_n columns (n_i, p_i x n_i), gravity wrench, derived quantities."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quasigrasp as qg
from quasigrasp.grasp import Grasp, Gravity

HYP = settings(derandomize=True, max_examples=50, deadline=None)


def test_planar_columns_by_hand():
    g = Grasp.planar([[1, 2], [-3, 0.5]], [[0, -3], [2, 0]], external_wrench=[0, 0, 0])
    # contact 0: n = (0, -1), p x n = 1*(-1) - 2*0 = -1
    # contact 1: n = (1, 0),  p x n = -3*0 - 0.5*1 = -0.5
    np.testing.assert_array_equal(g.wrench_matrix, [[0, 1], [-1, 0], [-1, -0.5]])
    np.testing.assert_array_equal(g.normals, [[0, -1], [1, 0]])
    assert (g.n_q, g.n_c, g.dimension) == (3, 2, 2)


def test_planar_columns_about_reference_point():
    g = Grasp.planar([[1, 2]], [[0, -1]], external_wrench=[0, 0, 0], reference_point=[1, 0])
    # p - r = (0, 2): moment 0*(-1) - 2*0 = 0
    np.testing.assert_array_equal(g.wrench_matrix[:, 0], [0, -1, 0])


def test_spatial_columns_by_hand():
    g = Grasp.spatial([[1, 2, 3], [0, 1, 0]], [[0, 0, 2], [1, 0, 0]],
                      external_wrench=np.zeros(6))
    # (1,2,3) x (0,0,1) = (2, -1, 0);  (0,1,0) x (1,0,0) = (0, 0, -1)
    np.testing.assert_array_equal(g.wrench_matrix[:, 0], [0, 0, 1, 2, -1, 0])
    np.testing.assert_array_equal(g.wrench_matrix[:, 1], [1, 0, 0, 0, 0, -1])
    r = Grasp.spatial([[1, 2, 3]], [[0, 0, 1]], external_wrench=np.zeros(6),
                      reference_point=[1, 0, 0])
    np.testing.assert_array_equal(r.wrench_matrix[:, 0], [0, 0, 1, 2, 0, 0])  # (0,2,3) x z


@HYP
@given(st.integers(0, 2**32 - 1), st.sampled_from([2, 3]), st.integers(1, 8))
def test_columns_are_unit_force_and_moment(seed, dim, n_c):
    rng = np.random.default_rng(seed)
    p = rng.uniform(-5, 5, (n_c, dim))
    n = rng.normal(size=(n_c, dim)) * rng.uniform(0.1, 10, (n_c, 1))
    ref = rng.uniform(-1, 1, dim)
    factory = Grasp.planar if dim == 2 else Grasp.spatial
    g = factory(p, n, external_wrench=np.zeros(3 * (dim - 1)), reference_point=ref)
    u = n / np.linalg.norm(n, axis=1, keepdims=True)
    rel = p - ref
    mom = (rel[:, 0] * u[:, 1] - rel[:, 1] * u[:, 0])[None] if dim == 2 else np.cross(rel, u).T
    np.testing.assert_allclose(g.wrench_matrix, np.vstack([u.T, mom]), atol=1e-12)


def test_gravity_wrench_planar():
    grav = Gravity(2.0, [1.0, 0.5], [0.0, -9.81])
    g = Grasp.planar([[0, 0]], [[0, 1]], gravity=grav)
    np.testing.assert_allclose(g.external_wrench, [0, -19.62, -19.62])  # x fy - y fx
    g = Grasp.planar([[0, 0]], [[0, 1]], gravity=Gravity(2.0, [1.0, 0.5], [3.0, 0.0]),
                     reference_point=[1, 0])
    np.testing.assert_allclose(g.external_wrench, [6, 0, -3.0])  # rel (0, .5): -0.5*6


def test_gravity_wrench_spatial():
    g = Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], gravity=Gravity(2.0, [1, 2, 3], [0, 0, -10]))
    # f = (0,0,-20); (1,2,3) x f = (2*-20 - 0, 0 - 1*-20, 0) = (-40, 20, 0)
    np.testing.assert_allclose(g.external_wrench, [0, 0, -20, -40, 20, 0])
    g = Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], gravity=Gravity(2.0, [1, 2, 3], [0, 0, -10]),
                      reference_point=[1, 2, 0])
    np.testing.assert_allclose(g.external_wrench, [0, 0, -20, 0, 0, 0])


@HYP
@given(st.integers(0, 2**32 - 1), st.sampled_from([2, 3]))
def test_gravity_wrench_is_m_a_and_moment_about_reference(seed, dim):
    rng = np.random.default_rng(seed)
    m, com, acc, ref = rng.uniform(0.1, 10), rng.normal(size=dim), rng.normal(size=dim), \
        rng.normal(size=dim)
    factory = Grasp.planar if dim == 2 else Grasp.spatial
    g = factory(rng.normal(size=(2, dim)), rng.normal(size=(2, dim)),
                gravity=Gravity(m, com, acc), reference_point=ref)
    f = m * acc
    rel = com - ref
    mom = [rel[0] * f[1] - rel[1] * f[0]] if dim == 2 else np.cross(rel, f)
    np.testing.assert_allclose(g.external_wrench, np.concatenate([f, mom]), atol=1e-12)


def test_hand_velocity_gives_normal_component():
    g = Grasp.planar([[0, 0], [1, 0]], [[0, 2], [-1, 0]], external_wrench=[0, 0, 0],
                     hand_velocity=[[3, 4], [1, 5]])
    np.testing.assert_allclose(g.hand_normal_velocity, [4, -1])
    assert np.all(Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, 0, 0])
                  .hand_normal_velocity == 0)


def test_from_matrices_and_rank_null_spaces():
    w = [[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0]]
    g = Grasp.from_matrices(w, [0, -1, 0])
    assert g.rank == 3 and g.n_c == 4
    ns = g.null_space
    assert ns.shape == (4, 1)
    np.testing.assert_allclose(np.asarray(w) @ ns, 0, atol=1e-12)
    np.testing.assert_allclose(np.abs(ns[:, 0]) / np.abs(ns[:, 0]).max(), [0, 0.5, 0.5, 1],
                               atol=1e-12)
    assert g.left_null_space.shape == (3, 0)
    np.testing.assert_array_equal(g.hand_normal_velocity, np.zeros(4))


def test_left_null_space_of_opposing_fingers():
    g = Grasp.planar([[0, 0], [1, 0]], [[1, 0], [-1, 0]], external_wrench=[0, 0, 0])
    assert g.rank == 1
    z = g.left_null_space
    assert z.shape == (3, 2)
    np.testing.assert_allclose(g.wrench_matrix.T @ z, 0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(z, axis=0), 1)


def test_normalized_is_unit_free():
    rng = np.random.default_rng(3)
    p, n, w = rng.uniform(-1, 1, (5, 3)), rng.normal(size=(5, 3)), rng.normal(size=6)
    a = Grasp.spatial(p, n, external_wrench=w).normalized()
    # the same grasp in mm and mN: lengths x1e3, forces x1e3, moments x1e6
    b = Grasp.spatial(1000 * p, n, external_wrench=np.r_[1e3 * w[:3], 1e6 * w[3:]]).normalized()
    np.testing.assert_allclose(b.wrench_matrix, a.wrench_matrix, atol=1e-12)
    np.testing.assert_allclose(b.external_wrench, a.external_wrench, atol=1e-12)
    assert b.length_scale == pytest.approx(1000 * a.length_scale)


def test_permuted_reorders_everything():
    g = Grasp.planar([[0, 0], [1, 0], [0, 1]], [[0, 1], [0, 1], [1, 0]],
                     external_wrench=[0, -1, 0], hand_velocity=[[0, 1], [0, 2], [3, 0]])
    h = g.permuted([2, 0, 1])
    np.testing.assert_array_equal(h.wrench_matrix, g.wrench_matrix[:, [2, 0, 1]])
    np.testing.assert_array_equal(h.hand_normal_velocity, [3, 1, 2])
    np.testing.assert_array_equal(h.points, g.points[[2, 0, 1]])
    np.testing.assert_array_equal(h.external_wrench, g.external_wrench)
    with pytest.raises(qg.GraspInputError) as exc:
        g.permuted([0, 0, 1])
    assert exc.value.field == "order"


def test_matrices_are_read_only():
    g = Grasp.from_matrices([[1, 0], [0, 1], [0, 0]], [0, 0, 0])
    with pytest.raises(ValueError, match=r"^assignment destination is read-only$"):
        g.wrench_matrix[0, 0] = 5.0
    assert g.wrench_matrix[0, 0] == 1.0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"points": [[0, 0]], "normals": [[0, 0]], "external_wrench": [0, 0, 0]},
         "contacts[0].normal"),
        ({"points": [[0, 0, 0]], "normals": [[0, 1, 0]], "external_wrench": [0, 0, 0]},
         "contacts.point"),
        ({"points": [[0, 0]], "normals": [[0, 1]], "external_wrench": [0, 0]},
         "external_wrench"),
        ({"points": [[0, 0]], "normals": [[0, 1]]}, "external_wrench"),
        ({"points": [[0, 0]], "normals": [[0, 1]], "external_wrench": [0, 0, 0],
          "gravity": Gravity(1, [0, 0], [0, -1])}, "external_wrench"),
        ({"points": [[0, np.nan]], "normals": [[0, 1]], "external_wrench": [0, 0, 0]},
         "contacts.point"),
        ({"points": [[0, 0]], "normals": [[0, 1]], "external_wrench": [0, np.inf, 0]},
         "external_wrench"),
        ({"points": np.zeros((0, 2)), "normals": np.zeros((0, 2)),
          "external_wrench": [0, 0, 0]}, "contacts"),
    ],
)
def test_planar_bad_input_names_field(kwargs, field):
    with pytest.raises(qg.GraspInputError) as exc:
        Grasp.planar(kwargs.pop("points"), kwargs.pop("normals"), **kwargs)
    assert exc.value.field == field
    assert str(exc.value).startswith(field + ":")


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((0.0, [0, 0], [0, -1]), "gravity.mass"),
        ((-1.0, [0, 0], [0, -1]), "gravity.mass"),
        ((True, [0, 0], [0, -1]), "gravity.mass"),
        (("1", [0, 0], [0, -1]), "gravity.mass"),
        ((1.0, [0, 0, 0, 0], [0, -1]), "gravity.center_of_mass"),
        ((1.0, [0, 0], [0, -1, 0]), "gravity.acceleration"),
        ((1.0, [0, 0], [0, np.nan]), "gravity.acceleration"),
    ],
)
def test_gravity_bad_input(args, field):
    with pytest.raises(qg.GraspInputError) as exc:
        Gravity(*args)
    assert exc.value.field == field


def test_from_matrices_bad_input():
    with pytest.raises(qg.GraspInputError) as exc:
        Grasp.from_matrices([[1, 0], [0, 1]], [0, 0])
    assert exc.value.field == "wrench_matrix"
    with pytest.raises(qg.GraspInputError) as exc:
        Grasp.from_matrices([[0, 1], [0, 0], [0, 0]], [0, 0, 0])
    assert exc.value.field == "wrench_matrix column 0"
    assert str(exc.value) == "wrench_matrix column 0: has a zero force part (zero normal)"
    with pytest.raises(qg.GraspInputError) as exc:
        Grasp.from_matrices([[1, 0], [0, 1], [0, 0]], [0, 0, 0], [0, 0, 0])
    assert exc.value.field == "hand_normal_velocity"
