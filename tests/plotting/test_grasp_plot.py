"""plot_grasp / save_grasp_plot: the numbers behind the drawing (ICR, arrows on one force scale, the object,
labels, legend, framing) and valid image files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import quasigrasp as qg
from quasigrasp.files.grasp_file import grasp_from_dict
from quasigrasp.geometry.polygon import ConvexPolygon
from quasigrasp.motion import MotionResult, MotionStatus
from quasigrasp.plotting import instantaneous_center, plot_grasp, save_grasp_plot, velocity_field
from quasigrasp.plotting.grasp_plot import MATRIX_FORM_PROBLEM, external_force_point
from quasigrasp.reproduction.paper import figure_five

BOX = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def box_grasp(reference: list[float] | None = None) -> qg.Grasp:
    """The unit box on a floor, pushed from the left: forces (0.25, 0.75, 0.5) (package docstring)."""
    return qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
                           external_wrench=[-0.5, -1, -0.5], reference_point=reference)


def motion_with(twist: list[float], forces: list[float] | None = None,
                status: MotionStatus = MotionStatus.FIRST_ORDER_STABLE) -> MotionResult:
    n = 3 if forces is None else len(forces)
    return MotionResult(status, np.array(twist, float), None if forces is None else np.array(forces, float),
                        ("maintained",) * n)


def drawn_extent(ax: object) -> tuple[object, object]:
    fig = ax.figure  # type: ignore[attr-defined]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return ax.get_window_extent(renderer), ax.get_legend().get_window_extent(renderer)  # type: ignore[attr-defined]


# ------------------------------------------------------------------------------ the motion
def test_box_rotating_about_a_corner_has_its_icr_there() -> None:
    # rotation at w = 2 about the corner (1, 0): the origin (reference) moves with w z x (0 - c) = (0, -2)
    data = plot_grasp(box_grasp(), motion_with([0.0, -2.0, 2.0]), polygon=BOX)
    np.testing.assert_allclose(data.icr, [1.0, 0.0], atol=1e-12)
    assert data.icr_sense == "ccw" and data.translation_direction is None
    assert data.twist_kind == "object_velocity"
    # the field: zero at the corner, perpendicular to p - ICR with speed |w| |p - ICR|
    rel = data.field_points - data.icr
    np.testing.assert_allclose(np.einsum("ij,ij->i", data.field_vectors, rel), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(data.field_vectors, axis=1), 2.0 * np.linalg.norm(rel, axis=1))
    np.testing.assert_allclose(velocity_field([0.0, -2.0, 2.0], [0, 0], [[1.0, 0.0]]), [[0.0, 0.0]], atol=1e-15)
    # the field covers the object, and only the object
    lo, hi = data.field_points.min(axis=0), data.field_points.max(axis=0)
    assert np.all(lo >= 0.0) and np.all(hi <= 1.0) and np.all(lo < 0.1) and np.all(hi > 0.9)
    assert data.field_scale is not None and data.field_scale > 0.0
    assert "cw" in plot_grasp(box_grasp(), motion_with([0.0, 2.0, -2.0]), polygon=BOX).icr_sense


def test_icr_uses_the_grasps_reference_point() -> None:
    # twist of the reference point (0.5, 0.5) for a rotation about the corner (1, 1): v = w z x (r - c)
    r, c, w = np.array([0.5, 0.5]), np.array([1.0, 1.0]), -1.5
    v = w * np.array([-(r - c)[1], (r - c)[0]])
    data = plot_grasp(box_grasp([0.5, 0.5]), motion_with([v[0], v[1], w]), polygon=BOX)
    np.testing.assert_allclose(data.icr, c, atol=1e-12)
    np.testing.assert_allclose(data.reference_point, r)
    assert data.icr_sense == "cw"


def test_figure_five_free_direction_icr_and_gravity_on_the_force_scale() -> None:
    g = figure_five(0.0)
    m = qg.predict_motion(g)
    data = plot_grasp(g, m)
    assert data.status == "indeterminate" and "indeterminate" in data.title
    assert len(data.free_icrs) == 1
    np.testing.assert_allclose(data.free_icrs[0], [0.0, 1.0], atol=1e-9)
    # least-kinetic-energy velocity is zero: nothing but the free direction is drawn
    assert data.icr is None and data.translation_direction is None
    np.testing.assert_allclose(data.center_of_mass, [0.0, 0.5])
    # the weight on the contact forces' scale: its arrow is force_scale * m g, the longest arrow here
    assert data.force_scaled
    np.testing.assert_allclose(data.gravity_force, [0.0, -9.81])
    np.testing.assert_allclose(data.gravity_vector, data.force_scale * data.gravity_force, rtol=1e-12)
    assert np.linalg.norm(data.gravity_vector) == pytest.approx(data.force_scale * 9.81)
    assert np.linalg.norm(data.gravity_vector) == pytest.approx(data.arrow_length)
    # equilibrium, visibly: the force arrows add up to zero
    np.testing.assert_allclose(data.arrow_vectors.sum(axis=0) + data.gravity_vector, 0.0, atol=1e-9)


def test_unstable_grasp_draws_how_it_falls() -> None:
    g = figure_five(0.2)
    m = qg.predict_motion(g)
    assert m.status is MotionStatus.UNSTABLE and m.falling_acceleration is not None
    data = plot_grasp(g, m)
    assert data.twist_kind == "falling_acceleration" and "unstable" in data.title
    t = m.falling_acceleration.direction
    np.testing.assert_allclose(data.twist, t, atol=1e-14)
    np.testing.assert_allclose(data.icr, [0.0, 1.0], atol=1e-12)  # it falls turning about the COR
    # the field is the fall's: v + w z x (p - r), r = the origin
    p = data.field_points
    expected = np.column_stack([t[0] - t[2] * p[:, 1], t[1] + t[2] * p[:, 0]])
    np.testing.assert_allclose(data.field_vectors, expected, rtol=1e-12, atol=1e-12)
    # no forces: only the normals, and the weight's arrow at a fixed length, not to scale
    assert not data.force_scaled and data.force_scale is None
    assert np.linalg.norm(data.gravity_vector) == pytest.approx(data.arrow_length)
    assert any("not to scale" in label for label in data.ax.get_legend_handles_labels()[1])
    # without inertia, the paper's unstable twist
    plain = g.with_changes(gravity=qg.Gravity(1.0, [0.2, 0.5], [0, -9.81]))
    m2 = qg.predict_motion(plain)
    d2 = plot_grasp(plain, m2)
    assert d2.twist_kind == "unstable_twist"
    np.testing.assert_allclose(d2.twist, m2.unstable_twist)


# ------------------------------------------------------------------------------ forces on one scale
def test_arrows_and_the_load_share_one_force_scale() -> None:
    g = box_grasp()
    m = qg.predict_motion(g)
    np.testing.assert_allclose(m.contact_forces, [0.25, 0.75, 0.5], atol=1e-9)
    data = plot_grasp(g, m, polygon=BOX)
    assert data.force_scaled and data.force_scale is not None
    lengths = np.linalg.norm(data.arrow_vectors, axis=1)
    np.testing.assert_allclose(lengths, data.force_scale * m.contact_forces, rtol=1e-12)
    np.testing.assert_allclose(data.arrow_bases, g.points)
    unit = data.arrow_vectors / lengths[:, None]
    np.testing.assert_allclose(unit, g.normals, atol=1e-12)  # along the inward normals
    # the external wrench's force (-0.5, -1), the largest, on the same scale, on its line of action
    f = np.array([-0.5, -1.0])
    np.testing.assert_allclose(data.external_force, f)
    np.testing.assert_allclose(data.external_force_vector, data.force_scale * f)
    assert np.linalg.norm(data.external_force_vector) == pytest.approx(data.arrow_length)
    p = data.external_force_point
    assert p[0] * f[1] - p[1] * f[0] == pytest.approx(-0.5)  # (p - r) x f = m_z about the origin
    np.testing.assert_allclose(data.arrow_vectors.sum(axis=0) + data.external_force_vector, 0.0, atol=1e-9)
    assert data.gravity_vector is None and data.gravity_force is None
    np.testing.assert_allclose(external_force_point([0.0, -1.0, 2.0], [0.0, 0.0], [0.0, 5.0]), [-2.0, 5.0])
    assert external_force_point([0.0, 0.0, 1.0], [0.0, 0.0], [0.0, 0.0]) is None


def test_normals_are_drawn_also_without_force() -> None:
    g = box_grasp()
    data = plot_grasp(g, motion_with([0.0, 0.0, 0.0], forces=[0.0, 1.5, 0.0]))
    np.testing.assert_allclose(np.linalg.norm(data.normal_vectors, axis=1), data.normal_length)
    np.testing.assert_allclose(data.normal_vectors / data.normal_length, g.normals, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(data.arrow_vectors, axis=1), [0.0, data.arrow_length, 0.0])


def test_unknown_forces_give_equal_arrows() -> None:
    g = box_grasp()
    data = plot_grasp(g)
    assert not data.force_scaled and data.force_scale is None
    assert data.status is None and data.twist is None and data.icr is None
    np.testing.assert_allclose(np.linalg.norm(data.arrow_vectors, axis=1), data.normal_length)
    assert "no motion" in data.title


def test_pure_moment_load_is_named() -> None:
    g = qg.Grasp.planar([[0, 0], [1, 0]], [[0, 1], [0, 1]], external_wrench=[0, 0, 1.0])
    data = plot_grasp(g, motion_with([0.0, 0.0, 0.0], forces=[1.0, 1.0]))
    assert data.external_force_vector is None and data.external_force_point is None
    assert any(label.startswith("external moment") for label in data.ax.get_legend_handles_labels()[1])


@pytest.mark.parametrize("w", [0.0, 1e-14])
def test_translation_has_no_icr(w: float) -> None:
    data = plot_grasp(box_grasp(), motion_with([1.0, 0.5, w]), polygon=BOX)
    assert data.icr is None and data.field_points is None
    np.testing.assert_allclose(data.translation_direction, np.array([1.0, 0.5]) / np.hypot(1.0, 0.5))
    assert instantaneous_center([1.0, 0.5, w], [0, 0]) is None


def test_zero_twist_draws_no_motion() -> None:
    data = plot_grasp(box_grasp(), motion_with([0.0, 0.0, 0.0]))
    assert data.icr is None and data.translation_direction is None and data.field_points is None
    assert "at rest (zero twist)" in data.ax.get_legend_handles_labels()[1]


# ------------------------------------------------------------------------------ the hand and its velocities
def test_hand_velocities_on_the_velocity_scale() -> None:
    g = qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]], external_wrench=[-0.5, -1, -0.5],
                        hand_velocity=[[0, 0], [0, 0], [0.4, 0.1]])
    m = qg.predict_motion(g)
    data = plot_grasp(g, m, polygon=BOX)
    np.testing.assert_allclose(data.hand_velocity_vectors, data.velocity_scale * g.hand_velocity)
    assert "hand velocity" in data.ax.get_legend_handles_labels()[1]


def test_hand_section_is_drawn_with_its_velocities() -> None:
    g = qg.load_grasp(EXAMPLES / "finger_pushes_box.json")
    data = plot_grasp(g, qg.predict_motion(g))
    np.testing.assert_allclose(data.palm_outline, g.hand.model.palm.world_shape().vertices)
    assert len(data.finger_polylines) == 1
    np.testing.assert_allclose(data.finger_polylines[0][-1], g.hand.model.fingers[0].fingertip([np.pi / 2, -np.pi / 2]),
                               atol=1e-12)
    # contact 2 is on the finger's last link: the velocity of that material point, J(p) theta_dot
    j = g.hand.model.point_jacobian(g.points[2], 0, 1, g.hand.joint_angles)
    np.testing.assert_allclose(data.hand_velocity_vectors[2], data.velocity_scale * (j @ g.hand.joint_velocities))
    np.testing.assert_allclose(data.hand_velocity_vectors[:2], 0.0)  # the palm is still
    labels = data.ax.get_legend_handles_labels()[1]
    assert "palm" in labels and "fingers" in labels


# ------------------------------------------------------------------------------ the object, labels, legend, framing
def test_polygon_outline_at_pose_and_labelled_hull_without_polygon() -> None:
    pose = (0.3, -0.2, 0.7)
    data = plot_grasp(box_grasp(), polygon=BOX, pose=pose)
    np.testing.assert_allclose(data.outline, BOX.world_vertices(pose))
    assert data.object_kind == "object" and "object" in data.ax.get_legend_handles_labels()[1]
    hull = plot_grasp(box_grasp())
    assert hull.object_kind == "contact hull"
    assert {tuple(p) for p in hull.outline.tolist()} == {(0.0, 0.0), (1.0, 0.0), (0.0, 0.5)}
    assert "contact hull (no object given)" in hull.ax.get_legend_handles_labels()[1]


def test_the_grasps_object_is_drawn_with_its_fingertips() -> None:
    g = qg.load_grasp(EXAMPLES / "pentagon_with_object.json")
    data = plot_grasp(g, qg.predict_motion(g))
    assert data.object_kind == "object"
    np.testing.assert_allclose(data.outline, g.object.vertices)
    assert [i for i, _, _ in data.fingertips] == [0, 1, 2, 3]
    for i, centre, radius in data.fingertips:  # each fingertip touches its contact
        assert np.linalg.norm(g.points[i] - centre) == pytest.approx(radius, abs=2e-6)
    assert "fingertips" in data.ax.get_legend_handles_labels()[1]
    assert data.closure == "force" and data.closure_measure == 0.0
    assert data.title.endswith("\nno form or strong force closure, d = 0")


def test_contacts_are_numbered() -> None:
    g = box_grasp()
    data = plot_grasp(g, qg.predict_motion(g), polygon=BOX)
    assert data.contact_labels == ("0", "1", "2")
    texts = {t.get_text(): np.asarray(t.xy, float) for t in data.ax.texts}
    for i, p in enumerate(g.points):
        np.testing.assert_allclose(texts[str(i)], p)


def test_legend_outside_the_axes_and_data_filling_them() -> None:
    for g in (box_grasp(), figure_five(0.0), qg.load_grasp(EXAMPLES / "pentagon_with_object.json")):
        data = plot_grasp(g, qg.predict_motion(g))
        axes, legend = drawn_extent(data.ax)
        assert legend.x0 >= axes.x1 or legend.y1 <= axes.y0, (legend, axes)  # beside or below: covers nothing
        (x0, x1), (y0, y1) = data.limits
        lo, hi = data.data_bounds
        assert (hi[0] - lo[0]) / (x1 - x0) > 0.8 and (hi[1] - lo[1]) / (y1 - y0) > 0.8
        assert x0 < lo[0] and hi[0] < x1 and y0 < lo[1] and hi[1] < y1
        got = data.ax.get_xlim(), data.ax.get_ylim()
        np.testing.assert_allclose(got, data.limits)


def test_title_names_the_closure_and_d() -> None:
    g = qg.Grasp.planar([[1, 0], [0, 1], [-1, 0], [0, -1], [1, 0.5], [-1, 0.5]],
                        [[-1, 0], [0, -1], [1, 0], [0, 1], [-1, 0], [1, 0]], external_wrench=[0, 0, 0])
    a = qg.analyze(g)
    assert a.closure == "form" and a.form.measure > 0
    data = plot_grasp(g, analysis=a)
    assert data.closure == "form" and data.closure_measure == pytest.approx(a.form.measure)
    assert data.title == f"grasp: {a.motion.status.value.replace('_', ' ')}\nform closure, d = {a.form.measure:.3g}"
    assert plot_grasp(g, closure=False).closure is None


# ------------------------------------------------------------------------------ files
def test_matrix_form_grasp_has_nothing_to_draw(tmp_path: Path) -> None:
    g = qg.Grasp.from_matrices([[0, 0, 1], [1, 1, 0], [-1, 0, 1.75]], [0, -1, 0])
    with pytest.raises(qg.GraspInputError) as info:
        save_grasp_plot(g, tmp_path / "m.png", qg.predict_motion(g))
    assert str(info.value) == f"grasp: {MATRIX_FORM_PROBLEM}"
    assert "nothing to draw: the grasp is given in matrix form" in MATRIX_FORM_PROBLEM
    assert not (tmp_path / "m.png").exists()
    with pytest.raises(qg.GraspInputError, match="nothing to draw"):
        plot_grasp(g)


def test_png_is_a_valid_image_cropped_to_the_drawing(tmp_path: Path) -> None:
    g = figure_five(0.0)
    out = tmp_path / "fig5.png"
    data = save_grasp_plot(g, out, qg.predict_motion(g), title="Fig. 5", dpi=60)
    assert data.title.startswith("Fig. 5: indeterminate\n") and data.status == "indeterminate"
    with Image.open(out) as im:
        im.verify()
    with Image.open(out) as im:
        assert im.format == "PNG"
        pixels = np.asarray(im.convert("L"))
    assert len(np.unique(pixels)) > 10  # something was drawn
    # cropped: few blank rows or columns; the legend (on the right) is in the image
    blank_rows = np.mean(np.all(pixels > 250, axis=1))
    blank_cols = np.mean(np.all(pixels > 250, axis=0))
    assert blank_rows < 0.15 and blank_cols < 0.15, (blank_rows, blank_cols)
    fig = data.ax.figure
    legend = data.ax.get_legend().get_window_extent(fig.canvas.get_renderer())
    axes = data.ax.get_window_extent(fig.canvas.get_renderer())
    assert pixels.shape[1] > (legend.x1 - axes.x0) * 60 / fig.dpi * 0.95


def test_svg_and_pdf_by_suffix_and_bad_suffix(tmp_path: Path) -> None:
    g = box_grasp()
    save_grasp_plot(g, tmp_path / "a.svg")
    save_grasp_plot(g, tmp_path / "a.PDF", figsize=(5.0, 4.0))
    assert (tmp_path / "a.svg").read_text().lstrip().startswith("<?xml")
    assert (tmp_path / "a.PDF").read_bytes().startswith(b"%PDF")
    with pytest.raises(qg.GraspInputError, match=r"^path: unsupported suffix"):
        save_grasp_plot(g, tmp_path / "a.jpg")
    assert not (tmp_path / "a.jpg").exists()


# ------------------------------------------------------------------------------ spatial
def test_spatial_plot_screw_axis_and_forces(tmp_path: Path) -> None:
    g = qg.Grasp.spatial([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 1]] * 3, external_wrench=[0, 0, -1, 0, 0, 0])
    # rotation about the vertical line through (-1, 0, z) plus a lift: v = (0, 1, 0.5), w = (0, 0, 1)
    m = motion_with([0.0, 1.0, 0.5, 0.0, 0.0, 1.0], forces=[1.0, 2.0, 3.0])
    out = tmp_path / "spatial.png"
    data = save_grasp_plot(g, out, m, dpi=40)
    assert data.dimension == 3 and data.ax.name == "3d" and data.icr is None
    np.testing.assert_allclose(data.axis_point, [-1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(data.linear_velocity, [0.0, 1.0, 0.5])
    np.testing.assert_allclose(data.angular_velocity, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(np.linalg.norm(data.arrow_vectors, axis=1), data.force_scale * np.array([1, 2, 3.0]))
    np.testing.assert_allclose(data.external_force_vector, data.force_scale * np.array([0, 0, -1.0]))
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 100


def test_spatial_object_equal_axes_and_labels() -> None:
    g = grasp_from_dict({
        "dimension": 3, "object": {"polyhedron": [[x, y, z] for x in (0, 2) for y in (0, 1) for z in (0, 0.5)],
                                   "density": 1.0},
        "contacts": [{"fingertip": [0.2, 0.2, 0]}, {"fingertip": [1.8, 0.2, 0]}, {"fingertip": [1, 0.8, 0]},
                     {"fingertip": [-0.1, 0.5, 0.25], "radius": 0.1}],
        "gravity": {"acceleration": [0, 0, -9.81]}})
    data = plot_grasp(g, qg.predict_motion(g))
    assert data.object_kind == "object" and len(data.object_faces) == 6
    assert data.contact_labels == ("0", "1", "2", "3")
    assert sorted(t.get_text() for t in data.ax.texts) == ["0", "1", "2", "3"]
    # one scale on the three axes: the box's sides in proportion to the ranges
    ranges = np.array([hi - lo for lo, hi in data.limits])
    np.testing.assert_allclose(np.array(data.ax.get_box_aspect()) / np.array(data.ax.get_box_aspect())[0],
                               ranges / ranges[0], rtol=1e-9)
    np.testing.assert_allclose([data.ax.get_xlim(), data.ax.get_ylim(), data.ax.get_zlim()], data.limits)
    np.testing.assert_allclose(data.gravity_vector, data.force_scale * data.gravity_force)
    np.testing.assert_allclose(data.arrow_vectors.sum(axis=0) + data.gravity_vector, 0.0, atol=1e-9)
    assert [i for i, _, _ in data.fingertips] == [0, 1, 2, 3]
    axes, legend = drawn_extent(data.ax)
    assert legend.x0 >= axes.x1 - 1e-6 * axes.width or legend.x0 > axes.x0 + 0.9 * axes.width


def test_spatial_predicted_motion_plots() -> None:
    g = qg.Grasp.spatial([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 1]] * 3,
                         gravity=qg.Gravity(1.0, [2.0, 2.0, 0.5], [0, 0, -9.81]))
    m = qg.predict_motion(g)
    assert m.status is MotionStatus.UNSTABLE  # centre of mass outside the support triangle
    data = plot_grasp(g, m)
    assert data.twist_kind == "unstable_twist" and data.status == "unstable"
    t = m.unstable_twist
    np.testing.assert_allclose(data.linear_velocity, t[:3])
    np.testing.assert_allclose(data.angular_velocity, t[3:])
    # the drawn twist tips the object over: it keeps every contact (W^T t >= 0) and lowers the COM
    w = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0], [0, 0, 1, 1, 0, 0]], float).T  # (n, p x n), n = z
    assert np.all(w.T @ t >= -1e-9), w.T @ t
    com_velocity = t[:3] + np.cross(t[3:], [2.0, 2.0, 0.5])
    assert com_velocity[2] < -1e-3 * np.linalg.norm(t)
    assert data.object_kind == "contact hull" or data.object_kind is None
    with pytest.raises(qg.GraspInputError, match=r"^polygon:"):
        plot_grasp(g, polygon=BOX)


def test_bad_arguments_name_the_field() -> None:
    with pytest.raises(qg.GraspInputError, match=r"^grasp:"):
        plot_grasp("not a grasp")  # type: ignore[arg-type]
    with pytest.raises(qg.GraspInputError, match=r"^motion:"):
        plot_grasp(box_grasp(), motion={"status": "unstable"})  # type: ignore[arg-type]


def test_importing_quasigrasp_does_not_import_matplotlib() -> None:
    code = ("import sys, quasigrasp, quasigrasp.cli, quasigrasp.plotting, quasigrasp.cli.commands.plot\n"
            "assert 'matplotlib' not in sys.modules, 'matplotlib imported'\n"
            "quasigrasp.plotting.plot_grasp\n"
            "assert 'matplotlib' in sys.modules\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
