"""Convex polygons, the C-functions of Fig. 1 and planar contact detection (hand-computed)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quasigrasp.geometry import (
    ConvexPolygon,
    c_function_edge_vertex,
    contact_with_disk,
    contact_with_point,
    edge_vertex_c_functions,
    polygon_polygon_contacts,
    random_convex_polygon,
    transform_points,
)
from quasigrasp.validation import GraspInputError

SQUARE = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
ORIGIN = (0.0, 0.0, 0.0)


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize(
    "vertices, problem",
    [
        ([[0, 0], [1, 0]], "at least 3"),
        ([[0, 0], [1, 0], [0.2, 0.2], [0, 1]], "not convex"),
        ([[0, 0], [1, 0], [2, 0], [0, 1]], "collinear"),
        ([[0, 0], [1, 0], [1, 0], [0, 1]], "coincide"),
        ([[0, 0], [0, 0], [0, 0]], "coincide"),
        # a pentagram: every turn is to the left but it winds twice
        ([[math.cos(a), math.sin(a)] for a in np.arange(5) * 4 * math.pi / 5], "self-intersecting"),
        ([[0, 0], [1, np.nan], [0, 1]], "non-finite"),
    ],
)
def test_bad_vertices_raise_naming_the_field(vertices, problem):
    with pytest.raises(GraspInputError) as info:
        ConvexPolygon(vertices)
    assert info.value.field == "vertices"
    assert problem in info.value.problem


def test_clockwise_input_is_reordered_keeping_vertex_zero():
    p = ConvexPolygon([[0, 0], [0, 1], [1, 1], [1, 0]])
    np.testing.assert_array_equal(p.vertices, [[0, 0], [1, 0], [1, 1], [0, 1]])
    assert p.area == pytest.approx(1.0)


def test_bad_center_of_mass_is_named():
    with pytest.raises(GraspInputError) as info:
        ConvexPolygon([[0, 0], [1, 0], [0, 1]], center_of_mass=[1, 2, 3])
    assert info.value.field == "center_of_mass"


def test_area_centroid_normals_contains():
    tri = ConvexPolygon([[0, 0], [3, 0], [0, 3]])
    assert tri.area == pytest.approx(4.5)
    np.testing.assert_allclose(tri.centroid, [1, 1])
    np.testing.assert_allclose(tri.center_of_mass, [1, 1])
    s = 1 / math.sqrt(2)
    np.testing.assert_allclose(tri.normals, [[0, -1], [s, s], [-1, 0]])
    assert tri.contains([1, 1]) and tri.contains([1.5, 1.5]) and not tri.contains([1.6, 1.6])
    assert tri.contains([1.5 + 1e-12, 1.5], tol=1e-9)
    edges = tri.edges
    assert len(edges) == 3 and edges[1].length == pytest.approx(3 * math.sqrt(2))


def test_pose_transform():
    world = SQUARE.transformed((2.0, 1.0, math.pi / 2))
    np.testing.assert_allclose(world.vertices, [[2, 1], [2, 2], [1, 2], [1, 1]], atol=1e-15)
    np.testing.assert_allclose(world.center_of_mass, [1.5, 1.5])
    np.testing.assert_allclose(world.normals[0], [1, 0], atol=1e-15)  # bottom edge now faces +x
    np.testing.assert_allclose(transform_points([[1, 0]], (0, 0, math.pi)), [[-1, 0]], atol=1e-15)


# ------------------------------------------------------------------ C-functions
def test_c_function_signs():
    top = SQUARE.edges[2]  # from (1, 1) to (0, 1), outward normal +y
    np.testing.assert_allclose(top.normal, [0, 1])
    assert c_function_edge_vertex(top, [0.5, 1.25]) == pytest.approx(0.25)  # outside
    assert c_function_edge_vertex(top, [0.5, 1.0]) == 0.0  # on the line
    assert c_function_edge_vertex(top, [7.0, 0.5]) == pytest.approx(-0.5)  # inside half-plane
    assert c_function_edge_vertex([[1, 1], [0, 1]], [0.5, 1.25]) == pytest.approx(0.25)
    with pytest.raises(GraspInputError) as info:
        c_function_edge_vertex([[1, 1], [1, 1]], [0, 0])
    assert info.value.field == "edge"


TRIANGLE_UP = ConvexPolygon([[0, 0], [1, 1], [-1, 1]])  # vertex 0 points down


def test_five_c_functions_of_fig1_for_a_valid_contact():
    # triangle vertex 0 resting on the top edge (edge 2) of the square, at x = 0.5
    cf = edge_vertex_c_functions(SQUARE, ORIGIN, 2, TRIANGLE_UP, (0.5, 1.0, 0.0), 0)
    assert cf.distance == pytest.approx(0.0)
    assert cf.previous_edge == pytest.approx(-0.5)  # right edge, x = 1
    assert cf.next_edge == pytest.approx(-0.5)  # left edge, x = 0
    # edge leaving v (towards (1.5, 2)) vs the top edge's start (1, 1); entering edge vs (0, 1)
    assert cf.leaving_edge_start == pytest.approx(0.5 / math.sqrt(2))
    assert cf.entering_edge_end == pytest.approx(0.5 / math.sqrt(2))
    assert cf.in_contact() and not cf.separated()


def test_c_functions_detect_each_violation():
    lifted = edge_vertex_c_functions(SQUARE, ORIGIN, 2, TRIANGLE_UP, (0.5, 1.2, 0.0), 0)
    assert lifted.separated() and not lifted.in_contact()
    assert lifted.distance == pytest.approx(0.2)
    beyond = edge_vertex_c_functions(SQUARE, ORIGIN, 2, TRIANGLE_UP, (1.3, 1.0, 0.0), 0)
    assert beyond.previous_edge == pytest.approx(0.3) and not beyond.in_contact()
    # a flat wide wedge pivoted so its leaving edge cuts below the square's top-right corner
    wedge = ConvexPolygon([[0, 0], [4, 0.1], [-4, 3]])
    cut = edge_vertex_c_functions(SQUARE, ORIGIN, 2, wedge, (0.5, 1.0, -0.2), 0)
    assert cut.distance == pytest.approx(0.0)
    assert cut.leaving_edge_start < 0.0 and not cut.in_contact()


def test_c_function_index_errors():
    with pytest.raises(GraspInputError) as info:
        edge_vertex_c_functions(SQUARE, ORIGIN, 4, TRIANGLE_UP, ORIGIN, 0)
    assert info.value.field == "edge"
    with pytest.raises(GraspInputError) as info:
        edge_vertex_c_functions(SQUARE, ORIGIN, 0, TRIANGLE_UP, ORIGIN, 3)
    assert info.value.field == "vertex"


# ------------------------------------------------------------------ fingertip contacts
def test_disk_on_an_edge_of_the_unit_square():
    c = contact_with_disk(SQUARE, ORIGIN, [1.2, 0.3], 0.2)
    assert (c.kind, c.feature) == ("edge", 1)
    np.testing.assert_allclose(c.point, [1, 0.3])
    np.testing.assert_allclose(c.normal, [-1, 0])  # into the square
    assert c.gap == pytest.approx(0.0, abs=1e-15) and not c.penetrating and not c.ambiguous


def test_disk_on_a_vertex_of_the_unit_square_normal_is_center_to_vertex():
    # centre at (1 + 0.3, -0.4), radius 0.5: touches vertex 1 = (1, 0)
    c = contact_with_disk(SQUARE, ORIGIN, [1.3, -0.4], 0.5)
    assert (c.kind, c.feature) == ("vertex", 1)
    np.testing.assert_allclose(c.point, [1, 0])
    np.testing.assert_allclose(c.normal, [-0.6, 0.8])
    assert c.gap == pytest.approx(0.0, abs=1e-15) and not c.ambiguous


def test_disk_gap_tolerance_and_penetration():
    assert contact_with_disk(SQUARE, ORIGIN, [1.2 + 1e-6, 0.3], 0.2) is None
    near = contact_with_disk(SQUARE, ORIGIN, [1.2 + 1e-6, 0.3], 0.2, tol=1e-5)
    assert near is not None and near.gap == pytest.approx(1e-6)
    deep = contact_with_disk(SQUARE, ORIGIN, [1.1, 0.3], 0.2)
    assert deep.penetrating and deep.gap == pytest.approx(-0.1)
    inside = contact_with_disk(SQUARE, ORIGIN, [0.9, 0.5], 0.2)  # centre inside
    assert inside.penetrating and inside.feature == 1
    np.testing.assert_allclose(inside.normal, [-1, 0])
    with pytest.raises(GraspInputError) as info:
        contact_with_disk(SQUARE, ORIGIN, [2, 2], 0.0)
    assert info.value.field == "radius"


def test_disk_on_a_rotated_moved_triangle():
    tri = ConvexPolygon([[0, 0], [2, 0], [0, 2]])
    pose = (1.0, 1.0, math.pi / 2)  # world vertices (1, 1), (1, 3), (-1, 1)
    # hypotenuse from (1, 3) to (-1, 1); outward normal (-1, 1)/sqrt2; midpoint (0, 2)
    s = 1 / math.sqrt(2)
    c = contact_with_disk(tri, pose, [-0.25, 2.25], 0.25 * math.sqrt(2))
    assert (c.kind, c.feature) == ("edge", 1)
    np.testing.assert_allclose(c.point, [0, 2], atol=1e-12)
    np.testing.assert_allclose(c.normal, [s, -s])


def test_point_fingertip_on_an_edge_and_on_a_vertex():
    c = contact_with_point(SQUARE, ORIGIN, [0.5, 1.0])
    assert (c.kind, c.feature, c.ambiguous) == ("edge", 2, False)
    np.testing.assert_allclose(c.normal, [0, -1])
    v = contact_with_point(SQUARE, ORIGIN, [1.0, 1.0])
    assert (v.kind, v.feature, v.ambiguous, v.normal) == ("vertex", 2, True, None)
    np.testing.assert_allclose(v.normal_cone, [[-1, 0], [0, -1]])  # inward normals of edges 1, 2
    assert v.admits([-1, -1]) and v.admits([-1, 0]) and not v.admits([1, -1])
    np.testing.assert_allclose(v.resolved([-1, -1]).normal, [-1 / math.sqrt(2)] * 2)
    with pytest.raises(GraspInputError) as info:
        v.resolved([1, 0])
    assert info.value.field == "normal"
    assert contact_with_point(SQUARE, ORIGIN, [0.5, 1.001]) is None


# ------------------------------------------------------------------ polygon-polygon
def test_box_on_floor_gives_the_two_end_contacts():
    box = ConvexPolygon([[-1, 0], [1, 0], [1, 1], [-1, 1]])
    floor = ConvexPolygon([[-3, -1], [3, -1], [3, 0], [-3, 0]])
    cs = polygon_polygon_contacts(box, ORIGIN, floor, ORIGIN)
    assert sorted(c.point[0] for c in cs) == pytest.approx([-1, 1])
    for c in cs:
        assert (c.kind, c.feature, c.other_kind, c.other_feature) == ("edge", 0, "edge", 2)
        np.testing.assert_allclose(c.normal, [0, 1])
    # a short floor under the box: the overlap ends are the floor's vertices
    short = ConvexPolygon([[-0.5, -1], [0.25, -1], [0.25, 0], [-0.5, 0]])
    cs = polygon_polygon_contacts(box, ORIGIN, short, ORIGIN)
    assert sorted(c.point[0] for c in cs) == pytest.approx([-0.5, 0.25])


def test_triangle_vertex_on_square_edge_both_ways():
    cs = polygon_polygon_contacts(SQUARE, ORIGIN, TRIANGLE_UP, (0.5, 1.0, 0.0))
    assert len(cs) == 1
    c = cs[0]
    assert (c.kind, c.feature, c.other_kind, c.other_feature) == ("edge", 2, "vertex", 0)
    np.testing.assert_allclose(c.point, [0.5, 1])
    np.testing.assert_allclose(c.normal, [0, -1])  # the triangle pushes down into the square
    # the triangle as the object: the square's edge pushes up on its vertex
    (d,) = polygon_polygon_contacts(TRIANGLE_UP, (0.5, 1.0, 0.0), SQUARE, ORIGIN)
    assert (d.kind, d.feature, d.other_kind, d.other_feature) == ("vertex", 0, "edge", 2)
    np.testing.assert_allclose(d.normal, [0, 1])


def test_vertex_vertex_is_reported_ambiguous_with_the_common_normals():
    diamond = ConvexPolygon([[0, -1], [1, 0], [0, 1], [-1, 0]])
    # diamond's bottom vertex on the square's top-right corner
    cs = polygon_polygon_contacts(SQUARE, ORIGIN, diamond, (1.0, 2.0, 0.0))
    assert len(cs) == 1
    c = cs[0]
    assert c.ambiguous and c.normal is None and (c.kind, c.feature) == ("vertex", 2)
    assert (c.other_kind, c.other_feature) == ("vertex", 0)
    # inward normals of the square at (1, 1): the arc from (-1, 0) to (0, -1); outward of the
    # diamond at its bottom: from (-1, -1)/sqrt2 to (1, -1)/sqrt2; common arc (-1,-1)/s..(0,-1)
    s = 1 / math.sqrt(2)
    np.testing.assert_allclose(c.normal_cone, [[-s, -s], [0, -1]], atol=1e-12)
    assert c.admits([-0.2, -1]) and not c.admits([-1, -0.2])


def test_interlocking_corners_have_no_admissible_normal():
    # a square corner pressed into the square's corner from the side
    other = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    cs = polygon_polygon_contacts(SQUARE, ORIGIN, other, (1.0, 1.0, math.pi / 4 + math.pi))
    vv = [c for c in cs if c.ambiguous]
    assert len(vv) == 1 and vv[0].normal_cone.shape == (0, 2)


def test_penetration_is_flagged():
    cs = polygon_polygon_contacts(SQUARE, ORIGIN, TRIANGLE_UP, (0.5, 0.9, 0.0))
    assert len(cs) == 1 and cs[0].penetrating and cs[0].gap == pytest.approx(-0.1)
    assert polygon_polygon_contacts(SQUARE, ORIGIN, TRIANGLE_UP, (0.5, 1.1, 0.0)) == ()


# ------------------------------------------------------------------ random polygons
def test_random_polygon_is_reproducible_and_valid():
    a = random_convex_polygon(np.random.default_rng(7), 8, radius=3.0)
    b = random_convex_polygon(np.random.default_rng(7), 8, radius=3.0)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    x, y = a.vertices[:, 0], a.vertices[:, 1]
    shoelace = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))  # > 0: counter-clockwise
    assert a.n_vertices == 8 and shoelace > 0 and a.area == pytest.approx(shoelace, rel=1e-12)
    assert np.all(np.linalg.norm(a.vertices, axis=1) <= 3.0 + 1e-12)
    with pytest.raises(GraspInputError) as info:
        random_convex_polygon(np.random.default_rng(0), 2)
    assert info.value.field == "n_vertices"


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    n=st.integers(3, 9),
    angle=st.floats(0, 2 * math.pi),
    radius=st.floats(0.05, 1.0),
)
def test_disk_touching_a_random_polygon(seed, n, angle, radius):
    """Place a disk just touching the polygon from direction ``angle``: one unit inward normal,
    the point on the boundary, the disk centre at point - radius * normal."""
    poly = random_convex_polygon(np.random.default_rng(seed), n)
    d = np.array([math.cos(angle), math.sin(angle)])
    # a far centre, moved along its normal until the disk touches
    far = poly.centroid + 10 * d
    c_far = contact_with_disk(poly, ORIGIN, far, radius, tol=100.0)
    center = far + c_far.gap * c_far.normal
    c = contact_with_disk(poly, ORIGIN, center, radius, tol=1e-9)
    assert c is not None and abs(c.gap) < 1e-9
    assert np.linalg.norm(c.normal) == pytest.approx(1.0)
    np.testing.assert_allclose(center, c.point - radius * c.normal, atol=1e-9)
    assert np.max(poly.c_functions(c.point)) == pytest.approx(0.0, abs=1e-9)  # on the boundary
    np.testing.assert_allclose(c.point, c_far.point, atol=1e-9)
