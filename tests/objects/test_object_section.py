"""The ``object`` section of grasp files: shapes, fingertips, surface checks, mass properties, round trips."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.files.grasp_file import grasp_from_dict, grasp_to_dict
from quasigrasp.files.object_section import object_from_dict, object_to_dict
from quasigrasp.geometry import ConvexPolygon, ConvexPolyhedron, contact_with_disk, contact_with_point
from quasigrasp.geometry.mesh import mesh_contact
from quasigrasp.geometry.polyhedron import nearest_surface_contact
from quasigrasp.geometry.shape import GraspObject, polygon_mass_properties, surface_mass_properties
from quasigrasp.simulation.scene import polygon_inertia
from quasigrasp.tolerances import GEOMETRY_TOLERANCES

SQUARE = [[0, 0], [2, 0], [2, 2], [0, 2]]
PENTAGON = [[-0.6, 0], [0.6, 0], [0.9, 0.5], [0, 1.1], [-0.9, 0.5]]
BOX = [[x, y, z] for x in (0, 3) for y in (0, 2) for z in (0, 1)]  # 3 x 2 x 1


def planar(contacts: list[dict], obj: dict | None = None, **extra: object) -> dict:
    return {"dimension": 2, "object": {"polygon": SQUARE} if obj is None else obj, "contacts": contacts,
            "external_wrench": [0, -1, 0], **extra}


def spatial(contacts: list[dict], obj: dict | None = None, **extra: object) -> dict:
    return {"dimension": 3, "object": {"polyhedron": BOX} if obj is None else obj, "contacts": contacts,
            "external_wrench": [0, 0, -1, 0, 0, 0], **extra}


def error_of(data: dict) -> str:
    with pytest.raises(qg.GraspInputError) as info:
        grasp_from_dict(data)
    return str(info.value)


# ------------------------------------------------------------------------------ polygons
def test_polygon_fingertips_give_the_geometry_functions_contacts() -> None:
    poly = ConvexPolygon(PENTAGON)
    edge = np.array([-0.6, 0.0]) - np.array([-0.9, 0.5])
    outward = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
    disk = (np.array([-0.75, 0.25]) + 0.1 * outward).tolist()  # a disk of radius 0.1 touching that edge
    g = grasp_from_dict(planar([{"fingertip": [0.3, 0.0]}, {"fingertip": disk, "radius": 0.1},
                                {"fingertip": [0.9 + 0.2, 0.5], "radius": 0.2}], {"polygon": PENTAGON}))
    tol = g.object.contact_tolerance
    expected = [contact_with_point(poly, (0, 0, 0), [0.3, 0.0], tol),
                contact_with_disk(poly, (0, 0, 0), disk, 0.1, tol),
                contact_with_disk(poly, (0, 0, 0), [1.1, 0.5], 0.2, tol)]
    for i, c in enumerate(expected):
        np.testing.assert_allclose(g.points[i], c.point, atol=1e-15)
        np.testing.assert_allclose(g.normals[i], c.normal, atol=1e-15)
    assert expected[2].kind == "vertex"  # a disk on a vertex: its normal points from the centre to it
    np.testing.assert_allclose(g.normals[2], [-1.0, 0.0])
    np.testing.assert_allclose(g.normals[1], -outward, atol=1e-12)
    assert [t[0] for t in g.object.fingertips] == [0, 1, 2]


def test_point_contacts_are_checked_and_get_the_surface_normal() -> None:
    g = grasp_from_dict(planar([{"point": [1, 0]}, {"point": [2, 1], "normal": [-1, 0]}, {"point": [0, 0.5]}]))
    np.testing.assert_allclose(g.normals, [[0, 1], [-1, 0], [1, 0]])
    assert g.object.kind == "polygon" and g.object.dimension == 2


def test_off_surface_contact_names_the_contact_and_the_distance() -> None:
    msg = error_of(planar([{"point": [1, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]},
                           {"point": [2.013, 1], "normal": [-1, 0]}]))
    tol = GEOMETRY_TOLERANCES.contact * np.sqrt(8.0)  # the default: the contact tolerance times the size
    assert msg == f"contacts[2].point: 0.013 from the object's surface (tolerance {tol:.3g})"
    msg = error_of(planar([{"point": [1, 0.5], "normal": [0, 1]}], {"polygon": SQUARE, "tolerance": 1e-6}))
    assert msg == "contacts[0].point: 0.5 inside the object's surface (tolerance 1e-06)"
    # within a given tolerance it passes
    g = grasp_from_dict(planar([{"point": [1, 1e-7]}], {"polygon": SQUARE, "tolerance": 1e-6}))
    np.testing.assert_allclose(g.normals, [[0, 1]])


def test_wrong_normals_and_vertices() -> None:
    msg = error_of(planar([{"point": [1, 0], "normal": [1, 0]}]))
    assert msg.startswith("contacts[0].normal: (1, 0) is not the object's inward normal at the contact "
                          "(the inward normal there is (0, 1))")
    assert error_of(planar([{"point": [0, 0]}])) == (
        "contacts[0].normal: is required: the point is on a vertex of the object, where the normal is not unique")
    g = grasp_from_dict(planar([{"point": [0, 0], "normal": [1, 1]}]))  # one of the vertex's admissible normals
    np.testing.assert_allclose(g.normals, [[2 ** -0.5, 2 ** -0.5]])
    assert error_of(planar([{"point": [0, 0], "normal": [-1, 1]}])).startswith("contacts[0].normal: (-1, 1) is not")
    assert error_of(planar([{"fingertip": [0, 0]}])) == (
        "contacts[0].fingertip: touches a vertex of the object at (0, 0), where the normal is not unique: "
        "give a radius or a normal")
    g = grasp_from_dict(planar([{"fingertip": [0, 0], "normal": [0, 1]}]))
    np.testing.assert_allclose(g.normals, [[0, 1]])


def test_fingertip_errors() -> None:
    tol = GEOMETRY_TOLERANCES.contact * np.sqrt(8.0)
    assert error_of(planar([{"fingertip": [1, -0.3], "radius": 0.1}])) == (
        f"contacts[0].fingertip: 0.2 from the object's surface (tolerance {tol:.3g}): it does not touch the object")
    assert error_of(planar([{"fingertip": [1, 0.05], "radius": 0.1}])) == (
        f"contacts[0].fingertip: overlaps the object by 0.15 (tolerance {tol:.3g})")
    assert error_of(planar([{"fingertip": [1, -0.1], "radius": -0.1}])) == "contacts[0].radius: must be >= 0, got -0.1"
    assert error_of(planar([{"fingertip": [1, 0], "point": [1, 0]}])) == (
        "contacts[0].point: give point (and normal) or fingertip, not both")
    assert error_of(planar([{"fingertip": [1, 0], "spin": 1}])).startswith("contacts[0].spin: unknown key")
    assert error_of(planar([{"fingertip": [1, "a"]}])).startswith("contacts[0].fingertip:")


@pytest.mark.parametrize(("vertices", "field", "problem"), [
    ([[0, 0], [1, 0], [0.2, 0.2], [0, 1]], "object.polygon[2]", "not convex (turns the wrong way at this vertex)"),
    ([[0, 0], [0, 1], [0.2, 0.2], [1, 0]], "object.polygon[2]", "not convex (turns the wrong way at this vertex)"),
    ([[0, 0], [1, 0], [1, 0], [0, 1]], "object.polygon[2]", "coincides with object.polygon[1]"),
    ([[0, 0], [1, 0], [1, "x"], [0, 1]], "object.polygon[2]", None),
    ([[0, 0], [1, 0]], "object.polygon", "a polygon needs at least 3 vertices, got 2"),
    ("square", "object.polygon", None),
])
def test_bad_polygons_name_the_vertex(vertices: object, field: str, problem: str | None) -> None:
    msg = error_of(planar([{"point": [0.5, 0], "normal": [0, 1]}], {"polygon": vertices}))
    assert msg.startswith(field + ": "), msg
    if problem is not None:
        assert msg == f"{field}: {problem}"


def test_bad_sections() -> None:
    assert error_of(planar([{"point": [1, 0]}], {"polygon": SQUARE, "polyhedron": BOX})) == (
        "object: give exactly one of polygon, polyhedron and mesh")
    assert error_of(planar([{"point": [1, 0]}], {})) == "object: give exactly one of polygon, polyhedron and mesh"
    assert error_of(planar([{"point": [1, 0]}], {"polyhedron": BOX})) == (
        "object.polyhedron: a polyhedron needs dimension 3 (the grasp has dimension 2)")
    assert error_of(spatial([{"point": [1, 0, 0]}], {"polygon": SQUARE})) == (
        "object.polygon: a polygon needs dimension 2 (the grasp has dimension 3)")
    assert error_of(planar([{"point": [1, 0]}], {"polygon": SQUARE, "density": -1})) == (
        "object.density: must be positive, got -1")
    assert error_of(planar([{"point": [1, 0]}], {"polygon": SQUARE, "colour": "red"})).startswith(
        "object.colour: unknown key")
    assert error_of(planar([{"point": [1, 0]}], [1, 2])).startswith("object: expected an object")
    assert error_of(spatial([{"point": [0, 0, 0]}], {"polyhedron": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]})) \
        == "object.polyhedron: degenerate (all points coplanar or coincident)"
    with pytest.raises(qg.GraspInputError, match=r"^object: unknown key"):
        grasp_from_dict({"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0], "object": {}})


# ------------------------------------------------------------------------------ mass properties
def test_uniform_square_mass_properties_against_hand_values() -> None:
    data = planar([{"point": [1, 0]}], {"polygon": SQUARE, "density": 3.0})
    data.pop("external_wrench")
    data["gravity"] = {"acceleration": [0, -9.81]}
    g = grasp_from_dict(data)
    gv = g.gravity
    assert gv.mass == pytest.approx(12.0)  # 3 * 2 * 2
    np.testing.assert_allclose(gv.center_of_mass, [1.0, 1.0])
    assert gv.inertia == pytest.approx(12.0 * (4 + 4) / 12)  # m (a^2 + b^2) / 12
    assert gv.inertia == pytest.approx(polygon_inertia(ConvexPolygon(SQUARE), 12.0))
    np.testing.assert_allclose(g.external_wrench, [0, -12 * 9.81, -12 * 9.81 * 1.0])


def test_given_values_win_and_fill_in_the_rest() -> None:
    base = planar([{"point": [1, 0]}], {"polygon": SQUARE})
    base.pop("external_wrench")
    g = grasp_from_dict({**base, "gravity": {"mass": 2.0, "acceleration": [0, -1]}})  # no density: the mass given
    assert g.gravity.mass == 2.0 and g.gravity.inertia == pytest.approx(2.0 * 8 / 12)
    g = grasp_from_dict({**base, "gravity": {"mass": 2.0, "center_of_mass": [1.5, 1.0], "acceleration": [0, -1]}})
    assert g.gravity.inertia == pytest.approx(2.0 * 8 / 12 + 2.0 * 0.25)  # moved by the parallel-axis theorem
    g = grasp_from_dict({**base, "gravity": {"mass": 2.0, "center_of_mass": [1, 1], "acceleration": [0, -1],
                                             "inertia": 5.0}})
    assert g.gravity.inertia == 5.0
    assert error_of({**base, "gravity": {"acceleration": [0, -1]}}) == (
        "gravity.mass: is required (or give the object a density: object.density)")
    assert error_of({**base, "gravity": {"mass": 1, "center_of_mass": [3, 1], "acceleration": [0, -1]}}) == (
        "gravity.center_of_mass: (3, 1) lies outside the object")
    assert error_of({**base, "gravity": {"mass": 0, "acceleration": [0, -1]}}) == (
        "gravity.mass: must be positive, got 0")


def test_uniform_box_mass_properties_against_hand_values() -> None:
    data = spatial([{"point": [1, 1, 0]}], {"polyhedron": BOX, "density": 2.0})
    data.pop("external_wrench")
    data["gravity"] = {"acceleration": [0, 0, -9.81]}
    gv = grasp_from_dict(data).gravity
    m = 2.0 * 6.0
    assert gv.mass == pytest.approx(m)
    np.testing.assert_allclose(gv.center_of_mass, [1.5, 1.0, 0.5], atol=1e-12)
    np.testing.assert_allclose(gv.inertia, np.diag([m * (4 + 1) / 12, m * (9 + 1) / 12, m * (9 + 4) / 12]),
                               atol=1e-12)


def test_mass_integrals_of_a_triangle_and_a_tetrahedron() -> None:
    area, c, j = polygon_mass_properties(ConvexPolygon([[0, 0], [3, 0], [0, 3]]))
    assert area == pytest.approx(4.5)
    np.testing.assert_allclose(c, [1.0, 1.0])
    # polar moment of a right triangle of legs a about its centroid: A a^2 / 9
    assert j == pytest.approx(4.5 * 9 / 9)
    tet = ConvexPolyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    v, c3, inertia = surface_mass_properties(GraspObject(tet).triangles)
    assert v == pytest.approx(1 / 6)
    np.testing.assert_allclose(c3, [0.25, 0.25, 0.25])
    # the unit right tetrahedron's inertia about its centroid (unit density): diag 1/80, products 1/480
    np.testing.assert_allclose(inertia, np.full((3, 3), 1 / 480) + np.eye(3) * (1 / 80 - 1 / 480), atol=1e-15)


# ------------------------------------------------------------------------------ polyhedra
def test_polyhedron_fingertips_give_the_geometry_functions_contacts() -> None:
    poly = ConvexPolyhedron(BOX)
    g = grasp_from_dict(spatial([{"fingertip": [1, 1, -0.25], "radius": 0.25}, {"fingertip": [3, 0.5, 0.5]},
                                 {"fingertip": [3.3, 2.4, 0.5], "radius": 0.5}, {"point": [2, 1, 1]}]))
    for i, (x, r) in enumerate([([1, 1, -0.25], 0.25), ([3, 0.5, 0.5], 0.0), ([3.3, 2.4, 0.5], 0.5)]):
        c = nearest_surface_contact(poly, None, x, g.object.contact_tolerance)
        np.testing.assert_allclose(g.points[i], c.point, atol=1e-15)
        np.testing.assert_allclose(g.normals[i], c.normal, atol=1e-15)
        assert abs(c.gap - r) <= g.object.contact_tolerance
    np.testing.assert_allclose(g.normals[:2], [[0, 0, 1], [-1, 0, 0]])
    np.testing.assert_allclose(g.normals[2], [-0.6, -0.8, 0.0])  # a sphere on an edge: towards its centre
    np.testing.assert_allclose(g.normals[3], [0, 0, -1])
    assert error_of(spatial([{"fingertip": [3, 2, 0.5]}])).startswith(
        "contacts[0].fingertip: touches an edge of the object at (3, 2, 0.5)")
    assert error_of(spatial([{"point": [1, 1, 1.5]}])).startswith("contacts[0].point: 0.5 from the object's surface")


# ------------------------------------------------------------------------------ meshes
@pytest.fixture
def box_stl(tmp_path: Path) -> Path:
    trimesh = pytest.importorskip("trimesh")
    mesh = trimesh.creation.box(extents=[0.3, 0.2, 0.1])
    mesh.apply_translation([0.15, 0.1, 0.05])
    path = tmp_path / "part.stl"
    mesh.export(path)
    return path


def mesh_grasp(**extra: object) -> dict:
    return {"dimension": 3, "object": {"mesh": "part.stl", "density": 1000.0},
            "gravity": {"acceleration": [0, 0, -9.81]},
            "contacts": [{"point": [0.05, 0.05, 0]}, {"point": [0.25, 0.05, 0]}, {"point": [0.15, 0.15, 0]},
                         {"fingertip": [0.1, 0.1, 0.11], "radius": 0.01}], **extra}


def test_mesh_object_beside_the_grasp_file(box_stl: Path) -> None:
    path = box_stl.parent / "grasp.json"
    path.write_text(json.dumps(mesh_grasp()))
    g = qg.load_grasp(path)
    assert g.object.kind == "mesh" and g.object.path == box_stl.resolve()
    for i, x in enumerate([[0.05, 0.05, 0], [0.25, 0.05, 0], [0.15, 0.15, 0]]):
        c = mesh_contact(g.object.shape, x, None, g.object.contact_tolerance)
        np.testing.assert_allclose(g.points[i], x)
        np.testing.assert_allclose(g.normals[i], c.normal)
    tip = mesh_contact(g.object.shape, [0.1, 0.1, 0.11], None, g.object.contact_tolerance)
    np.testing.assert_allclose(g.points[3], tip.point)
    np.testing.assert_allclose(g.normals[3], [0, 0, -1])
    # uniform density 1000 over 0.3 x 0.2 x 0.1 (single-precision STL coordinates)
    gv = g.gravity
    m = 1000.0 * 0.006
    assert gv.mass == pytest.approx(m, rel=1e-6)
    np.testing.assert_allclose(gv.center_of_mass, [0.15, 0.1, 0.05], atol=1e-7)
    np.testing.assert_allclose(gv.inertia, np.diag([m * 0.05 / 12, m * 0.1 / 12, m * 0.13 / 12]), rtol=1e-5,
                               atol=1e-9)
    assert g.object.contact_tolerance > GEOMETRY_TOLERANCES.contact  # the STL's single-precision resolution
    # relative to the working directory without a file, an error naming object.mesh
    with pytest.raises(qg.GraspInputError, match=r"^object\.mesh: no such file: .*part\.stl$"):
        grasp_from_dict(mesh_grasp())


def test_mesh_round_trip_and_bad_mesh(box_stl: Path, tmp_path: Path) -> None:
    path = box_stl.parent / "grasp.json"
    path.write_text(json.dumps(mesh_grasp()))
    g = qg.load_grasp(path)
    d = grasp_to_dict(g)
    assert d["object"] == {"mesh": str(box_stl.resolve()), "density": 1000.0}
    h = grasp_from_dict(json.loads(json.dumps(d)))  # the absolute path: from anywhere
    for field in ("wrench_matrix", "external_wrench", "points", "normals"):
        np.testing.assert_array_equal(getattr(g, field), getattr(h, field), err_msg=field)
    np.testing.assert_array_equal(g.gravity.inertia, h.gravity.inertia)
    (tmp_path / "bad.stl").write_text("solid nothing\nendsolid nothing\n")
    (tmp_path / "g2.json").write_text(json.dumps({**mesh_grasp(), "object": {"mesh": "bad.stl"}}))
    with pytest.raises(qg.GraspInputError, match=r"^object\.mesh: "):
        qg.load_grasp(tmp_path / "g2.json")
    with pytest.raises(qg.GraspInputError, match=r"^object\.mesh: expected the name of a mesh file"):
        grasp_from_dict({**mesh_grasp(), "object": {"mesh": 3}})


# ------------------------------------------------------------------------------ round trips and commands
def test_round_trip_polygon_and_polyhedron(tmp_path: Path) -> None:
    for data in (planar([{"fingertip": [1, -0.1], "radius": 0.1}, {"point": [2, 1]}],
                        {"polygon": SQUARE, "density": 2.0, "tolerance": 1e-6}),
                 spatial([{"fingertip": [1, 1, -0.25], "radius": 0.25}, {"point": [3, 1, 0.5]}],
                         {"polyhedron": [*BOX, [1, 1, 0.5]], "density": 1.0})):  # an interior point is dropped
        g = grasp_from_dict(data)
        d = grasp_to_dict(g)
        assert set(d["object"]) == set(data["object"])
        h = grasp_from_dict(d)
        for field in ("wrench_matrix", "external_wrench", "points", "normals"):
            np.testing.assert_array_equal(getattr(g, field), getattr(h, field), err_msg=field)
        np.testing.assert_array_equal(h.object.vertices, g.object.vertices)
        assert h.object.density == g.object.density and h.object.tolerance == g.object.tolerance
        assert object_to_dict(object_from_dict(d["object"], g.dimension)) == d["object"]
        path = tmp_path / f"g{g.dimension}.yaml"
        qg.save_grasp(g, path)
        np.testing.assert_array_equal(qg.load_grasp(path).wrench_matrix, g.wrench_matrix)
    assert len(ConvexPolyhedron([*BOX, [1, 1, 0.5]]).vertices) == 8


def test_the_example_and_the_commands_accept_objects(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from quasigrasp.cli import main

    example = Path(__file__).resolve().parents[2] / "examples" / "pentagon_with_object.json"
    g = qg.load_grasp(example)
    assert g.object.kind == "polygon" and g.gravity.mass == pytest.approx(2.0 * ConvexPolygon(PENTAGON).area)
    result = qg.analyze(g)
    assert result.motion.status.value == "first_order_stable"
    assert main(["analyze", str(example)]) == 0
    assert main(["plot", str(example), "-o", str(tmp_path / "p.png"), "--dpi", "30"]) == 0
    batch_in = tmp_path / "in.jsonl"
    batch_in.write_text(json.dumps(json.loads(example.read_text())) + "\n")
    capsys.readouterr()
    assert main(["batch", str(batch_in), "--quiet"]) == 0
    out = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert out[0]["ok"] and out[0]["motion"]["status"] == "first_order_stable"


def test_cube_object_section_box_helper() -> None:
    cube = [list(p) for p in itertools.product((0, 1), repeat=3)]
    g = grasp_from_dict(spatial([{"point": [0.5, 0.5, 0]}], {"polyhedron": cube}))
    assert g.object.kind == "polyhedron" and len(g.object.faces) == 6 and g.object.edges.shape == (12, 2, 3)


def test_a_finger_of_the_hand_section_is_a_fingertip() -> None:
    data = {"dimension": 2, "object": {"polygon": [[-1, 0], [1, 0], [1, 1], [-1, 1]], "density": 1.0},
            "hand": {"palm": {"start": [-3, 0], "end": [3, 0], "thickness": 0.05},
                     "fingers": [{"base_pose": [-2.1, 0.5, 0], "link_lengths": [0.5, 0.5], "fingertip_radius": 0.1}],
                     "joint_angles": [0.0, 0.0], "joint_velocities": [0.2, 0.0]},
            "contacts": [{"point": [-0.8, 0], "finger": "palm"}, {"point": [0.8, 0], "finger": "palm"},
                         {"finger": 0}],
            "gravity": {"acceleration": [0, -9.81]}}
    g = grasp_from_dict(data)
    np.testing.assert_allclose(g.points[2], [-1.0, 0.5], atol=1e-15)  # the tip (-1.1, 0.5) less its radius
    np.testing.assert_allclose(g.normals[2], [1.0, 0.0])
    assert g.hand.contact_links[2] == (0, 1)
    np.testing.assert_allclose(g.normal_jacobian[2], [0.0, 0.0], atol=1e-15)  # the tip moves along the face
    np.testing.assert_allclose(g.object.fingertips[0][1], [-1.1, 0.5])
    data["contacts"][2] = {"finger": 0, "link": 0}
    assert error_of(data) == "contacts[2].point: is required for a contact on a link other than the last"
