"""Grasp files: the documented forms, JSON/YAML round trips, and bad input naming the field."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quasigrasp as qg
from quasigrasp.files.grasp_file import grasp_from_dict, grasp_to_dict, load_grasp, save_grasp
from quasigrasp.grasp import Grasp, Gravity

HYP = settings(derandomize=True, max_examples=30, deadline=None)

PLANAR = {
    "dimension": 2,
    "contacts": [
        {"point": [0, 0], "normal": [0, 2], "hand_velocity": [3, 4]},
        {"point": [1, 0], "normal": [0, 1]},
        {"point": [0, 0.5], "normal": [1, 0], "hand_velocity": [0.5, 0]},
    ],
    "external_wrench": [-0.5, -1, -0.5],
}
GRAVITY = {
    "dimension": 3,
    "contacts": [
        {"point": [0, 0, 0], "normal": [0, 0, 1]},
        {"point": [1, 0, 0], "normal": [0, 0, 1]},
        {"point": [0, 1, 0], "normal": [0, 0, 1]},
    ],
    "gravity": {"mass": 2.0, "center_of_mass": [0.25, 0.25, 0.5], "acceleration": [0, 0, -9.81]},
    "reference_point": [0.25, 0.25, 0],
    "name": "tripod",
}
MATRIX = {
    "wrench_matrix": [[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]],
    "external_wrench": [0, -1, 0],
    "hand_normal_velocity": [0, 0.1, 0, -0.2],
}


def same(a: Grasp, b: Grasp) -> None:
    np.testing.assert_array_equal(a.wrench_matrix, b.wrench_matrix)
    np.testing.assert_array_equal(a.external_wrench, b.external_wrench)
    np.testing.assert_array_equal(a.hand_normal_velocity, b.hand_normal_velocity)


# ---------------------------------------------------------------------------- the documented forms
def test_contact_form_with_hand_velocity():
    g = grasp_from_dict(PLANAR)
    ref = Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
                       external_wrench=[-0.5, -1, -0.5], hand_velocity=[[3, 4], [0, 0], [0.5, 0]])
    same(g, ref)
    np.testing.assert_allclose(g.hand_normal_velocity, [4, 0, 0.5])
    np.testing.assert_array_equal(g.wrench_matrix, [[0, 0, 1], [1, 1, 0], [0, 1, -0.5]])


def test_gravity_form():
    g = grasp_from_dict(GRAVITY)
    assert g.n_q == 6 and g.n_c == 3
    # weight (0, 0, -19.62) at com, about (0.25, 0.25, 0): rel (0, 0, 0.5) x f = 0
    np.testing.assert_allclose(g.external_wrench, [0, 0, -19.62, 0, 0, 0], atol=1e-12)
    assert g.gravity is not None and g.gravity.mass == 2.0
    np.testing.assert_allclose(g.wrench_matrix[3:, 0], np.cross([-0.25, -0.25, 0], [0, 0, 1]))


def test_matrix_form():
    g = grasp_from_dict(MATRIX)
    np.testing.assert_array_equal(g.wrench_matrix, MATRIX["wrench_matrix"])
    np.testing.assert_array_equal(g.external_wrench, [0, -1, 0])
    np.testing.assert_array_equal(g.hand_normal_velocity, [0, 0.1, 0, -0.2])
    g = grasp_from_dict({k: v for k, v in MATRIX.items() if k != "hand_normal_velocity"})
    np.testing.assert_array_equal(g.hand_normal_velocity, np.zeros(4))
    assert Grasp.from_dict(MATRIX).n_c == 4


def test_hand_form_with_jacobians():
    d = {
        "dimension": 2,
        "contacts": [{"point": [0, 0], "normal": [0, 1], "jacobian": [[1, 0], [0, 1]]},
                     {"point": [1, 0], "normal": [0, 1], "jacobian": [[0, 0], [2, 0]]}],
        "external_wrench": [0, -1, 0],
        "joint_velocity": [0.5, 0.25],
    }
    g = grasp_from_dict(d)
    np.testing.assert_allclose(g.hand_normal_velocity, [0.25, 1.0])
    same(g, grasp_from_dict(grasp_to_dict(g)))


# ---------------------------------------------------------------------------- round trips
@pytest.mark.parametrize("data", [PLANAR, GRAVITY, MATRIX], ids=["planar", "gravity", "matrix"])
@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_file_round_trip(tmp_path, data, suffix):
    g = grasp_from_dict(copy.deepcopy(data))
    path = tmp_path / f"grasp{suffix}"
    save_grasp(g, path)
    h = load_grasp(path)
    same(g, h)
    if g.gravity is not None:
        np.testing.assert_array_equal(h.gravity.center_of_mass, g.gravity.center_of_mass)
        assert h.gravity.mass == g.gravity.mass
    # and once more: saving what was loaded gives the same file
    save_grasp(h, tmp_path / f"again{suffix}")
    assert (tmp_path / f"again{suffix}").read_text() == path.read_text()


@HYP
@given(st.integers(0, 2**32 - 1), st.sampled_from([2, 3]), st.integers(1, 8),
       st.booleans(), st.booleans())
def test_random_round_trip(tmp_path_factory, seed, dim, n_c, use_gravity, hand):
    rng = np.random.default_rng(seed)
    kw = {"reference_point": rng.normal(size=dim)}
    if use_gravity:
        kw["gravity"] = Gravity(float(rng.uniform(0.1, 5)), rng.normal(size=dim),
                                rng.normal(size=dim))
    else:
        kw["external_wrench"] = rng.normal(size=3 * (dim - 1))
    if hand:
        kw["hand_velocity"] = rng.normal(size=(n_c, dim))
    factory = Grasp.planar if dim == 2 else Grasp.spatial
    g = factory(rng.normal(size=(n_c, dim)), rng.normal(size=(n_c, dim)) * 3, **kw)
    path = tmp_path_factory.mktemp("rt") / "g.json"
    save_grasp(g, path)
    h = load_grasp(path)
    np.testing.assert_allclose(h.wrench_matrix, g.wrench_matrix, rtol=0, atol=1e-15)
    np.testing.assert_allclose(h.external_wrench, g.external_wrench, rtol=0, atol=1e-15)
    np.testing.assert_allclose(h.hand_normal_velocity, g.hand_normal_velocity, rtol=0,
                               atol=1e-15)
    # the analyses agree exactly enough
    assert qg.form_closure(h).measure == pytest.approx(qg.form_closure(g).measure, abs=1e-12)


def test_to_dict_from_dict_identity():
    for data in (PLANAR, GRAVITY, MATRIX):
        g = grasp_from_dict(copy.deepcopy(data))
        same(g, Grasp.from_dict(g.to_dict()))
        d = g.to_dict()
        assert json.loads(json.dumps(d)) == d  # plain JSON types: a JSON round trip changes nothing


# ---------------------------------------------------------------------------- bad input
def _field_of(data) -> str:
    with pytest.raises(qg.GraspInputError) as exc:
        grasp_from_dict(data)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith(exc.value.field + ":")
    return exc.value.field


def _with(base, **changes):
    d = copy.deepcopy(base)
    d.update(changes)
    return d


def _contact(i, **changes):
    d = copy.deepcopy(PLANAR)
    d["contacts"][i].update(changes)
    return d


def _gravity_planar(**changes):
    grav = {"mass": 1.0, "center_of_mass": [0, 0.5], "acceleration": [0, -9.81]}
    grav.update(changes)
    d = {k: v for k, v in copy.deepcopy(PLANAR).items() if k != "external_wrench"}
    d["gravity"] = grav
    return d


BAD = {
    "point with 3 numbers (planar)": (_contact(1, point=[1, 0, 0]), "contacts[1].point"),
    "normal with 1 number": (_contact(0, normal=[1]), "contacts[0].normal"),
    "external_wrench of length 2": (_with(PLANAR, external_wrench=[0, 1]), "external_wrench"),
    "hand_velocity of length 3": (_contact(2, hand_velocity=[0, 0, 1]),
                                  "contacts[2].hand_velocity"),
    "unknown top-level key": (_with(PLANAR, frictoin=0.3), "frictoin"),
    "unknown contact key": (_contact(1, force=[1, 2]), "contacts[1].force"),
    "unknown gravity key": (_gravity_planar(g=9.81), "gravity.g"),
    "missing point": ({"dimension": 2, "contacts": [{"normal": [0, 1]}],
                       "external_wrench": [0, 0, 0]}, "contacts[0].point"),
    "NaN in point": (_contact(0, point=[float("nan"), 0]), "contacts[0].point"),
    "inf in external_wrench": (_with(PLANAR, external_wrench=[0, float("inf"), 0]),
                               "external_wrench"),
    "-inf in gravity": (_gravity_planar(acceleration=[0, float("-inf")]),
                        "gravity.acceleration"),
    "zero normal": (_contact(2, normal=[0, 0]), "contacts[2].normal"),
    "no contacts": (_with(PLANAR, contacts=[]), "contacts"),
    "contacts not a list": (_with(PLANAR, contacts={"point": [0, 0]}), "contacts"),
    "contact not an object": (_with(PLANAR, contacts=[[0, 0]]), "contacts[0]"),
    "both external_wrench and gravity": (
        _with(_gravity_planar(), external_wrench=[0, 0, 0]), "external_wrench"),
    "neither external_wrench nor gravity": (
        {k: v for k, v in PLANAR.items() if k != "external_wrench"}, "external_wrench"),
    "dimension 4": (_with(PLANAR, dimension=4), "dimension"),
    'dimension "2"': (_with(PLANAR, dimension="2"), "dimension"),
    "dimension true": (_with(PLANAR, dimension=True), "dimension"),
    "dimension missing": ({k: v for k, v in PLANAR.items() if k != "dimension"}, "dimension"),
    "mass 0": (_gravity_planar(mass=0), "gravity.mass"),
    "mass negative": (_gravity_planar(mass=-2.5), "gravity.mass"),
    "mass boolean": (_gravity_planar(mass=True), "gravity.mass"),
    "mass not a number": (_gravity_planar(mass="heavy"), "gravity.mass"),
    "gravity missing mass": ({**_gravity_planar(), "gravity": {
        "center_of_mass": [0, 0], "acceleration": [0, -1]}}, "gravity.mass"),
    "center_of_mass of length 3": (_gravity_planar(center_of_mass=[0, 0, 0]),
                                   "gravity.center_of_mass"),
    "jacobian on some contacts only": (_with(_contact(1, jacobian=[[1], [0]]),
                                             joint_velocity=[1.0]), "contacts[0].jacobian"),
    "jacobian without joint_velocity": (
        {"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1],
                                       "jacobian": [[1], [0]]}],
         "external_wrench": [0, 0, 0]}, "joint_velocity"),
    "ragged wrench_matrix": ({"wrench_matrix": [[0, 1], [1], [0, 0]],
                              "external_wrench": [0, 0, 0]}, "wrench_matrix"),
    "wrench_matrix with 4 rows": ({"wrench_matrix": [[1], [0], [0], [0]],
                                   "external_wrench": [0, 0, 0, 0]}, "wrench_matrix"),
    "wrench_matrix with no columns": ({"wrench_matrix": [[], [], []],
                                       "external_wrench": [0, 0, 0]}, "wrench_matrix"),
    "matrix form unknown key": (_with(MATRIX, contacts=[]), "contacts"),
    "matrix external_wrench length": (_with(MATRIX, external_wrench=[0, 1]), "external_wrench"),
    "matrix hand_normal_velocity length": (_with(MATRIX, hand_normal_velocity=[0]),
                                           "hand_normal_velocity"),
    "word in point": (_contact(0, point=["zero", 0]), "contacts[0].point"),
    "string as point": (_contact(0, point="0 0"), "contacts[0].point"),
    "booleans as point": (_contact(0, point=[True, False]), "contacts[0].point"),
    "boolean in wrench_matrix": ({"wrench_matrix": [[True], [False], [False]],
                                  "external_wrench": [0, 0, 0]}, "wrench_matrix"),
    "null in external_wrench": (_with(PLANAR, external_wrench=[0, None, 0]),
                                "external_wrench"),
    "name not a string": (_with(PLANAR, name=3), "name"),
    "top level not an object": ([1, 2, 3], "grasp"),
}


@pytest.mark.parametrize(("data", "field"), list(BAD.values()), ids=list(BAD))
def test_bad_dict_names_field(data, field):
    assert _field_of(data) == field



@pytest.mark.parametrize(
    ("data", "field"),
    [(_contact(0, point=[True, 0]), "contacts[0].point"),
     (_with(PLANAR, external_wrench=[0, True, 0]), "external_wrench")],
    ids=["point [true, 0]", "external_wrench [0, true, 0]"],
)
def test_mixed_boolean_number_rejected(data, field):
    assert _field_of(data) == field


# -------------------------------------------------------------------------- bad files
@pytest.mark.parametrize(
    "text",
    ['{"dimension": 2, "contacts": [', "{'dimension': 2}", "", '{"a": 1} trailing'],
    ids=["truncated", "single quotes", "empty", "trailing"],
)
def test_malformed_json_file(tmp_path, text):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(qg.GraspInputError) as exc:
        load_grasp(path)
    assert exc.value.field == "file"
    assert "malformed JSON" in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_constant_in_json_file(tmp_path, token):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(PLANAR).replace('"external_wrench": [-0.5',
                                               f'"external_wrench": [{token}'))
    assert token in path.read_text()
    with pytest.raises(qg.GraspInputError) as exc:
        load_grasp(path)
    # refused by the JSON reader, before the grasp is built
    assert exc.value.field == "file"
    assert str(exc.value) == f"file: {path}: non-finite number {token} is not allowed"


def test_overflowing_number_in_json_file(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(PLANAR).replace('"point": [1, 0]', '"point": [1e999, 0]'))
    with pytest.raises(qg.GraspInputError) as exc:
        load_grasp(path)
    assert exc.value.field == "contacts[1].point"


def test_malformed_yaml_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("dimension: 2\ncontacts: [\n  {point: [0, 0]\n")
    with pytest.raises(qg.GraspInputError) as exc:
        load_grasp(path)
    assert exc.value.field == "file"


def test_yaml_nan_rejected(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("dimension: 2\ncontacts:\n  - {point: [.nan, 0], normal: [0, 1]}\n"
                    "external_wrench: [0, 0, 0]\n")
    with pytest.raises(qg.GraspInputError) as exc:
        load_grasp(path)
    assert exc.value.field == "contacts[0].point"


def test_missing_file(tmp_path):
    with pytest.raises(qg.GraspInputError) as exc:
        load_grasp(tmp_path / "nope.json")
    assert exc.value.field == "file"
