"""Convex polyhedra and triangle meshes: nearest surface point and inward normal."""

import math

import numpy as np
import pytest

from quasigrasp.geometry import (
    ConvexPolyhedron,
    box_mesh,
    load_mesh,
    mesh_contact,
    nearest_surface_contact,
    pose_matrix,
)
from quasigrasp.validation import GraspInputError

CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
CUBE = ConvexPolyhedron(np.vstack([CORNERS, [[0, 0, 0], [0.5, 0.2, -0.1]]]))  # interior dropped
HALF = 1 / math.sqrt(2)


def rot_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_cube_structure_and_halfspace_form():
    assert (CUBE.n_vertices, CUBE.n_faces, len(CUBE.edges)) == (8, 6, 12)
    assert all(len(f) == 4 for f in CUBE.faces)
    np.testing.assert_allclose(np.sort(CUBE.face_offsets), np.ones(6))
    other = ConvexPolyhedron.from_halfspaces(np.vstack([np.eye(3), -np.eye(3)]), np.ones(6))
    assert (other.n_vertices, other.n_faces) == (8, 6)
    np.testing.assert_allclose(np.sort(other.vertices, axis=0), np.sort(CORNERS, axis=0))
    assert CUBE.contains([0.9, -0.9, 0.9]) and not CUBE.contains([1.1, 0, 0])
    # faces are counter-clockwise seen from outside
    for f, face in enumerate(CUBE.faces):
        a, b, c = CUBE.vertices[list(face[:3])]
        assert np.dot(np.cross(b - a, c - b), CUBE.face_normals[f]) > 0


def test_face_contact_on_the_cube():
    c = nearest_surface_contact(CUBE, None, [0.3, -0.2, 1.5])
    assert (c.kind, c.ambiguous) == ("face", False)
    np.testing.assert_allclose(c.point, [0.3, -0.2, 1])
    np.testing.assert_allclose(c.normal, [0, 0, -1])
    assert c.gap == pytest.approx(0.5)
    touching = nearest_surface_contact(CUBE, None, [0.3, -0.2, 1.0])
    assert touching.kind == "face" and touching.gap == pytest.approx(0.0)


def test_edge_and_vertex_regions_outside_push_along_the_approach_direction():
    c = nearest_surface_contact(CUBE, None, [2.0, 0.1, 2.0])  # nearest: edge x = z = 1
    assert c.kind == "edge" and not c.ambiguous
    np.testing.assert_allclose(c.point, [1, 0.1, 1])
    np.testing.assert_allclose(c.normal, [-HALF, 0, -HALF], atol=1e-15)
    assert c.gap == pytest.approx(math.sqrt(2))
    a, b = CUBE.edges[c.feature]
    np.testing.assert_allclose(sorted([CUBE.vertices[a][1], CUBE.vertices[b][1]]), [-1, 1])
    v = nearest_surface_contact(CUBE, None, [2.0, 2.0, 2.0])
    assert v.kind == "vertex"
    np.testing.assert_allclose(CUBE.vertices[v.feature], [1, 1, 1])
    np.testing.assert_allclose(v.normal, -np.ones(3) / math.sqrt(3), atol=1e-15)


def test_fingertip_exactly_on_an_edge_or_vertex_is_ambiguous():
    e = nearest_surface_contact(CUBE, None, [1.0, 0.1, 1.0])
    assert (e.kind, e.ambiguous, e.normal) == ("edge", True, None)
    np.testing.assert_allclose(sorted(map(tuple, e.normal_cone)), [(-1, 0, 0), (0, 0, -1)], atol=1e-15)
    assert e.admits([-1, 0, -1]) and not e.admits([0, -1, 0])
    # within tol of the edge (just inside the x face) still counts as on the edge
    near = nearest_surface_contact(CUBE, None, [1.0 - 1e-11, 0.1, 1.0], tol=1e-9)
    assert (near.kind, near.ambiguous) == ("edge", True)
    assert nearest_surface_contact(CUBE, None, [1.0 - 1e-6, 0.1, 1.0], tol=1e-9).kind == "face"
    v = nearest_surface_contact(CUBE, None, [1.0, 1.0, 1.0])
    assert (v.kind, v.ambiguous) == ("vertex", True) and v.normal_cone.shape == (3, 3)
    assert v.admits([-1, -2, -3]) and not v.admits([1, -1, -1])


def test_inside_is_penetrating_through_the_least_deep_face():
    c = nearest_surface_contact(CUBE, None, [0.2, 0.7, 0.1])
    assert c.kind == "face" and c.penetrating and c.gap == pytest.approx(-0.3)
    np.testing.assert_allclose(c.point, [0.2, 1, 0.1])
    np.testing.assert_allclose(c.normal, [0, -1, 0])


def test_posed_cube():
    pose = pose_matrix([5, 0, 0], rot_z(math.pi / 4))
    # the rotated cube's +x face normal points along (1, 1, 0)/sqrt2 in the world
    tip = np.array([5, 0, 0]) + 1.5 * np.array([HALF, HALF, 0])
    c = nearest_surface_contact(CUBE, pose, tip)
    assert c.kind == "face"
    np.testing.assert_allclose(c.normal, [-HALF, -HALF, 0], atol=1e-12)
    np.testing.assert_allclose(c.point, np.array([5, 0, 0]) + np.array([HALF, HALF, 0]), atol=1e-12)
    assert c.gap == pytest.approx(0.5)


def test_polyhedron_input_errors():
    with pytest.raises(GraspInputError) as info:
        ConvexPolyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert info.value.field == "vertices"
    with pytest.raises(GraspInputError) as info:
        ConvexPolyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    assert info.value.field == "vertices"
    with pytest.raises(GraspInputError) as info:
        ConvexPolyhedron.from_halfspaces(np.eye(3), np.ones(3))
    assert info.value.field == "halfspaces"
    with pytest.raises(GraspInputError) as info:
        ConvexPolyhedron.from_halfspaces([[1, 0, 0], [-1, 0, 0], [0, 1, 0]], [-1, -1, 1])
    assert info.value.field == "halfspaces"
    with pytest.raises(GraspInputError) as info:
        nearest_surface_contact(CUBE, np.eye(3), [0, 0, 0])
    assert info.value.field == "pose"


# ------------------------------------------------------------------ meshes
BOX = box_mesh([2.0, 4.0, 6.0])  # [-1, 1] x [-2, 2] x [-3, 3]


def test_box_mesh_face_contact():
    c = mesh_contact(BOX, [0.3, 2.5, -1.0])
    assert c.kind == "face" and not c.ambiguous
    np.testing.assert_allclose(c.point, [0.3, 2, -1])
    np.testing.assert_allclose(c.normal, [0, -1, 0])
    assert c.gap == pytest.approx(0.5)
    np.testing.assert_allclose(BOX.face_normals[c.feature], [0, 1, 0])


def test_box_mesh_point_on_a_face_diagonal_is_still_a_face():
    # the +z face is two triangles; its centre lies on their shared diagonal
    c = mesh_contact(BOX, [0.0, 0.0, 3.0])
    assert c.kind == "face" and not c.ambiguous and c.gap == pytest.approx(0.0)
    np.testing.assert_allclose(c.normal, [0, 0, -1])


def test_box_mesh_edges_vertices_and_inside():
    e = mesh_contact(BOX, [2.0, 0.5, 4.0])  # nearest: edge x = 1, z = 3
    assert e.kind == "edge" and not e.ambiguous
    np.testing.assert_allclose(e.point, [1, 0.5, 3])
    np.testing.assert_allclose(e.normal, [-HALF, 0, -HALF], atol=1e-15)
    on_edge = mesh_contact(BOX, [1.0, 0.5, 3.0])
    assert on_edge.ambiguous and on_edge.kind == "edge" and on_edge.normal_cone.shape == (2, 3)
    corner = mesh_contact(BOX, [1.0, 2.0, 3.0])
    assert corner.ambiguous and corner.kind == "vertex" and corner.normal_cone.shape == (3, 3)
    inside = mesh_contact(BOX, [0.0, 1.5, 0.0])
    assert inside.kind == "face" and inside.penetrating and inside.gap == pytest.approx(-0.5)
    np.testing.assert_allclose(inside.normal, [0, -1, 0])


def test_box_mesh_with_a_pose_and_the_polyhedron_agree():
    pose = pose_matrix([0, 0, 1], rot_z(0.3))
    poly = ConvexPolyhedron(np.asarray(BOX.vertices))
    rng = np.random.default_rng(1)
    for tip in rng.uniform(-5, 5, size=(20, 3)):
        a = mesh_contact(BOX, tip, pose)
        b = nearest_surface_contact(poly, pose, tip)
        np.testing.assert_allclose(a.point, b.point, atol=1e-9)
        assert a.gap == pytest.approx(b.gap, abs=1e-9)
        assert a.kind == b.kind
        np.testing.assert_allclose(a.normal, b.normal, atol=1e-9)


def test_load_mesh_round_trip_and_errors(tmp_path):
    path = tmp_path / "box.stl"
    BOX.export(path)
    mesh = load_mesh(path)
    np.testing.assert_allclose(mesh.bounds, BOX.bounds)
    np.testing.assert_allclose(mesh_contact(mesh, [0, 0, 4]).point, [0, 0, 3])
    with pytest.raises(GraspInputError) as info:
        load_mesh(tmp_path / "missing.obj")
    assert info.value.field == "path"
    with pytest.raises(GraspInputError) as info:
        box_mesh([1, 0, 1])
    assert info.value.field == "extents"
