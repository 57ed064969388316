"""Friction in the grasp model (issue 10, item 1): ``mu`` on Grasp and in grasp files, the cones,
and every frictionless answer unchanged."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.friction import cones as fc
from quasigrasp.validation import GraspInputError

BOX = dict(points=[[-1, 0], [1, 0], [-1, 1]], normals=[[0, 1], [0, 1], [1, 0]],
           gravity=qg.Gravity(1.0, [0, 0.5], [0, -9.81]), hand_velocity=[[0, 0], [0, 0], [0.1, 0]])


def test_mu_scalar_or_per_contact_and_default_none() -> None:
    g = qg.Grasp.planar(**BOX)
    assert g.mu is None and not fc.has_friction(g)
    assert fc.friction_coefficients(g).tolist() == [0.0, 0.0, 0.0]
    g1 = qg.Grasp.planar(**BOX, mu=0.3)
    assert g1.mu.tolist() == [0.3, 0.3, 0.3] and not g1.mu.flags.writeable
    g2 = qg.Grasp.planar(**BOX, mu=[0.5, 0.5, 0.0])
    assert g2.mu.tolist() == [0.5, 0.5, 0.0] and fc.has_friction(g2)
    assert g2.permuted([2, 0, 1]).mu.tolist() == [0.0, 0.5, 0.5]
    assert qg.Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], external_wrench=np.zeros(6), mu=np.float64(1.0)).mu.tolist() \
        == [1.0]
    assert qg.Grasp.planar(**BOX, mu=np.array(0.25)).mu.tolist() == [0.25] * 3


@pytest.mark.parametrize(("mu", "message"), [
    (-0.1, "mu: must be >= 0, got -0.1"),
    ([0.1, -2, 0], "mu[1]: must be >= 0, got -2"),
    ([0.1], "mu: expected 3 numbers, got 1"),
    ("high", "mu: expected a number, got str"),
    (math.nan, "mu: is not finite"),
    ([0.1, math.inf, 0], "mu: "),
])
def test_bad_mu_names_the_field(mu: object, message: str) -> None:
    with pytest.raises(GraspInputError) as err:
        qg.Grasp.planar(**BOX, mu=mu)
    assert str(err.value).startswith(message)


def test_matrix_form_refuses_friction() -> None:
    w = [[0, 0, 1], [1, 1, 0], [-1, 0, 1.75]]
    assert qg.Grasp.from_matrices(w, [0, -1, 0], mu=0.0).mu.tolist() == [0.0] * 3
    with pytest.raises(GraspInputError, match=r"^mu: friction needs contact points"):
        qg.Grasp.from_matrices(w, [0, -1, 0], mu=0.5)
    with pytest.raises(GraspInputError, match=r"^mu: friction needs the contact form"):
        qg.Grasp.from_dict({"wrench_matrix": w, "external_wrench": [0, -1, 0], "mu": 0.5})


def test_grasp_file_mu_top_level_and_per_contact_round_trip(tmp_path) -> None:
    d = {"dimension": 2, "mu": 0.2, "external_wrench": [0, -1, 0],
         "contacts": [{"point": [0, 0], "normal": [0, 1], "mu": 0.7}, {"point": [1, 0], "normal": [0, 1]}]}
    g = qg.Grasp.from_dict(d)
    assert g.mu.tolist() == [0.7, 0.2]
    out = g.to_dict()
    assert "mu" not in out and [c["mu"] for c in out["contacts"]] == [0.7, 0.2]
    assert qg.Grasp.from_dict(out).mu.tolist() == [0.7, 0.2]
    same = qg.Grasp.planar([[0, 0], [1, 0]], [[0, 1], [0, 1]], external_wrench=[0, -1, 0], mu=0.4)
    assert same.to_dict()["mu"] == 0.4 and "mu" not in same.to_dict()["contacts"][0]
    path = tmp_path / "g.json"
    qg.save_grasp(same, path)
    assert json.loads(path.read_text())["mu"] == 0.4
    assert qg.load_grasp(path).mu.tolist() == [0.4, 0.4]
    assert "mu" not in qg.Grasp.planar(**BOX, mu=0.0).to_dict()  # zero friction is the frictionless model


@pytest.mark.parametrize(("record", "message"), [
    ({"mu": -1}, "mu: must be >= 0, got -1"),
    ({"mu": "x"}, "mu: expected a number, got str"),
    ({"contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1], "mu": -0.5}]},
     "contacts[1].mu: must be >= 0, got -0.5"),
    ({"contacts": [{"point": [0, 0], "normal": [0, 1], "mu": [0.1]}]}, "contacts[0].mu: expected a number"),
])
def test_grasp_file_bad_mu_names_the_field(record: dict, message: str) -> None:
    d = {"dimension": 2, "external_wrench": [0, -1, 0],
         "contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]}]}
    d.update(record)
    with pytest.raises(GraspInputError) as err:
        qg.Grasp.from_dict(d)
    assert str(err.value).startswith(message)


def test_planar_cone_is_exact_two_edges() -> None:
    g = qg.Grasp.planar([[0, 0], [2, 1]], [[0, 2], [-1, 0]], external_wrench=[0, 0, 0], mu=[0.5, 0.0])
    cones = fc.contact_cones(g)
    assert cones.per_contact.tolist() == [2, 1] and cones.contact.tolist() == [0, 0, 1]
    np.testing.assert_allclose(cones.forces, [[-0.5, 1.0], [0.5, 1.0], [-1.0, 0.0]])
    # the half-angle of the cone is atan(mu)
    a, b = cones.forces[0], cones.forces[1]
    angle = math.atan2(abs(a[0] * b[1] - a[1] * b[0]), a @ b) / 2
    assert angle == pytest.approx(math.atan(0.5), abs=1e-15)


@pytest.mark.parametrize("edges", [3, 4, 8, 16])
def test_spatial_pyramid_is_inscribed(edges: int) -> None:
    rng = np.random.default_rng(edges)
    pts, nrm = rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
    g = qg.Grasp.spatial(pts, nrm, external_wrench=np.zeros(6), mu=0.6)
    cones = fc.contact_cones(g, edges=edges)
    assert cones.per_contact.tolist() == [edges] * 4
    for i in range(4):
        f = cones.forces[cones.contact == i]
        n = g.normals[i]
        np.testing.assert_allclose(f @ n, 1.0, rtol=0, atol=1e-15)  # unit normal component
        tangential = np.linalg.norm(f - np.outer(f @ n, n), axis=1)
        np.testing.assert_allclose(tangential, 0.6, rtol=1e-14)  # the edges lie on the cone: inscribed
        bases = fc.tangent_bases(g)[i]
        np.testing.assert_allclose(bases @ bases.T, np.eye(2), atol=1e-15)
        np.testing.assert_allclose(bases @ n, 0.0, atol=1e-15)


def test_pyramid_turns_with_the_grasp() -> None:
    rng = np.random.default_rng(3)
    pts, nrm = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    g = qg.Grasp.spatial(pts, nrm, external_wrench=np.zeros(6), mu=0.5)
    moved = qg.Grasp.spatial(pts @ q.T + [3, -2, 7], nrm @ q.T, external_wrench=np.zeros(6), mu=0.5)
    np.testing.assert_allclose(fc.contact_cones(moved).forces, fc.contact_cones(g).forces @ q.T, atol=1e-12)
    order = [3, 1, 4, 0, 2]
    np.testing.assert_allclose(fc.tangent_bases(g.permuted(order)), fc.tangent_bases(g)[order], atol=1e-15)


def test_symmetric_pyramids_do_not_depend_on_contact_order() -> None:
    # the centroid is on every normal's line: the tie between the farthest contacts is broken by geometry
    pts = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
    g = qg.Grasp.spatial(pts, -pts, external_wrench=np.zeros(6), mu=0.3)
    for order in ([5, 4, 3, 2, 1, 0], [2, 0, 4, 1, 5, 3]):
        np.testing.assert_array_equal(fc.tangent_bases(g.permuted(order)), fc.tangent_bases(g)[order])


def test_frictionless_answers_unchanged_by_mu() -> None:
    g = qg.Grasp.planar(**BOX)
    with_mu = qg.Grasp.planar(**BOX, mu=0.8)
    plain, rough = qg.analyze(g).to_dict(), qg.analyze(with_mu).to_dict()
    assert "friction" not in plain
    assert "friction" in rough
    rough.pop("friction")
    assert rough == plain
    assert qg.analyze(qg.Grasp.planar(**BOX, mu=0.0)).to_dict() == plain
