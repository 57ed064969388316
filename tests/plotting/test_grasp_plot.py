"""plot_grasp / save_grasp_plot: the numbers behind the drawing (ICR, arrows, field) and valid image files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import quasigrasp as qg
from quasigrasp.geometry.polygon import ConvexPolygon
from quasigrasp.motion import MotionResult, MotionStatus
from quasigrasp.plotting import instantaneous_center, plot_grasp, save_grasp_plot, velocity_field
from quasigrasp.reproduction.paper import figure_five

BOX = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])


def box_grasp(reference: list[float] | None = None) -> qg.Grasp:
    """The unit box on a floor, pushed from the left: forces (0.25, 0.75, 0.5) (package docstring)."""
    return qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]],
                           external_wrench=[-0.5, -1, -0.5], reference_point=reference)


def motion_with(twist: list[float], forces: list[float] | None = None,
                status: MotionStatus = MotionStatus.FIRST_ORDER_STABLE) -> MotionResult:
    n = 3 if forces is None else len(forces)
    return MotionResult(status, np.array(twist, float), None if forces is None else np.array(forces, float),
                        ("maintained",) * n)


def test_box_rotating_about_a_corner_has_its_icr_there() -> None:
    # rotation at w = 2 about the corner (1, 0): the origin (reference) moves with w z x (0 - c) = (0, -2)
    data = plot_grasp(box_grasp(), motion_with([0.0, -2.0, 2.0]), polygon=BOX)
    np.testing.assert_allclose(data.icr, [1.0, 0.0], atol=1e-12)
    assert data.translation_direction is None
    assert data.twist_kind == "object_velocity"
    # the field: zero at the corner, perpendicular to p - ICR with speed |w| |p - ICR|
    rel = data.field_points - data.icr
    np.testing.assert_allclose(np.einsum("ij,ij->i", data.field_vectors, rel), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(data.field_vectors, axis=1), 2.0 * np.linalg.norm(rel, axis=1))
    np.testing.assert_allclose(velocity_field([0.0, -2.0, 2.0], [0, 0], [[1.0, 0.0]]), [[0.0, 0.0]], atol=1e-15)
    # the field covers the object
    assert data.field_points.min(axis=0)[0] < 0 and data.field_points.max(axis=0)[1] > 1


def test_icr_uses_the_grasps_reference_point() -> None:
    # twist of the reference point (0.5, 0.5) for a rotation about the corner (1, 1): v = w z x (r - c)
    r, c, w = np.array([0.5, 0.5]), np.array([1.0, 1.0]), -1.5
    v = w * np.array([-(r - c)[1], (r - c)[0]])
    data = plot_grasp(box_grasp([0.5, 0.5]), motion_with([v[0], v[1], w]), polygon=BOX)
    np.testing.assert_allclose(data.icr, c, atol=1e-12)
    np.testing.assert_allclose(data.reference_point, r)


def test_figure_five_free_direction_icr_at_the_normals_intersection() -> None:
    g = figure_five(0.0)
    m = qg.predict_motion(g)
    data = plot_grasp(g, m)
    assert data.status == "indeterminate" and "indeterminate" in data.title
    assert len(data.free_icrs) == 1
    np.testing.assert_allclose(data.free_icrs[0], [0.0, 1.0], atol=1e-9)
    # least-kinetic-energy velocity is zero: nothing but the free direction is drawn
    assert data.icr is None and data.translation_direction is None
    np.testing.assert_allclose(data.center_of_mass, [0.0, 0.5])
    # the weight (0, -9.81) drawn straight down from the COM, as long as the longest force arrow
    np.testing.assert_allclose(data.gravity_vector, [0.0, -data.arrow_length], rtol=1e-12, atol=1e-15)


def test_unstable_grasp_draws_its_falling_twist() -> None:
    g = figure_five(0.2)
    m = qg.predict_motion(g)
    assert m.status is MotionStatus.UNSTABLE
    data = plot_grasp(g, m)
    assert data.twist_kind == "unstable_twist" and "unstable" in data.title
    t = m.unstable_twist
    np.testing.assert_allclose(data.icr, [-t[1] / t[2], t[0] / t[2]])
    np.testing.assert_allclose(data.icr, [0.0, 1.0], atol=1e-9)  # it falls rotating about the COR
    # the field is the falling twist's: v + w z x (p - r), r = the origin
    p = data.field_points
    expected = np.column_stack([t[0] - t[2] * p[:, 1], t[1] + t[2] * p[:, 0]])
    np.testing.assert_allclose(data.field_vectors, expected, rtol=1e-12, atol=1e-12)


def test_arrow_lengths_are_proportional_to_contact_forces() -> None:
    g = box_grasp()
    m = qg.predict_motion(g)
    np.testing.assert_allclose(m.contact_forces, [0.25, 0.75, 0.5], atol=1e-9)
    data = plot_grasp(g, m, polygon=BOX)
    assert data.force_scaled and data.force_scale is not None
    lengths = np.linalg.norm(data.arrow_vectors, axis=1)
    np.testing.assert_allclose(lengths, data.force_scale * m.contact_forces, rtol=1e-12)
    np.testing.assert_allclose(lengths / lengths.max(), m.contact_forces / m.contact_forces.max(), rtol=1e-12)
    assert lengths.max() == pytest.approx(data.arrow_length)
    np.testing.assert_allclose(data.arrow_bases, g.points)
    unit = data.arrow_vectors / lengths[:, None]
    np.testing.assert_allclose(unit, g.normals, atol=1e-12)  # along the inward normals


def test_unknown_forces_give_equal_arrows() -> None:
    g = box_grasp()
    data = plot_grasp(g)
    assert not data.force_scaled and data.force_scale is None
    assert data.status is None and data.twist is None and data.icr is None
    np.testing.assert_allclose(np.linalg.norm(data.arrow_vectors, axis=1), data.arrow_length)
    assert "no motion" in data.title


@pytest.mark.parametrize("w", [0.0, 1e-14])
def test_translation_has_no_icr(w: float) -> None:
    data = plot_grasp(box_grasp(), motion_with([1.0, 0.5, w]), polygon=BOX)
    assert data.icr is None
    np.testing.assert_allclose(data.translation_direction, np.array([1.0, 0.5]) / np.hypot(1.0, 0.5))
    np.testing.assert_allclose(data.field_vectors, np.tile([1.0, 0.5], (len(data.field_points), 1)), atol=1e-12)
    assert instantaneous_center([1.0, 0.5, w], [0, 0]) is None


def test_zero_twist_draws_no_motion() -> None:
    data = plot_grasp(box_grasp(), motion_with([0.0, 0.0, 0.0]))
    assert data.icr is None and data.translation_direction is None and data.field_points is None


def test_polygon_outline_at_pose_and_hull_without_polygon() -> None:
    pose = (0.3, -0.2, 0.7)
    data = plot_grasp(box_grasp(), polygon=BOX, pose=pose)
    np.testing.assert_allclose(data.outline, BOX.world_vertices(pose))
    hull = plot_grasp(box_grasp()).outline
    assert hull is not None and {tuple(p) for p in hull.tolist()} == {(0.0, 0.0), (1.0, 0.0), (0.0, 0.5)}


def test_matrix_only_grasp_still_plots(tmp_path: Path) -> None:
    g = qg.Grasp.from_matrices([[0, 0, 1], [1, 1, 0], [-1, 0, 1.75]], [0, -1, 0])
    data = save_grasp_plot(g, tmp_path / "m.png", qg.predict_motion(g))
    assert data.arrow_bases.shape == (0, 2) and data.outline is None
    with Image.open(tmp_path / "m.png") as im:
        assert im.format == "PNG" and im.size == (768, 720)  # the 6.4 x 6 in default figure at 120 dpi


def test_png_is_a_valid_image_of_the_requested_size(tmp_path: Path) -> None:
    g = figure_five(0.0)
    out = tmp_path / "fig5.png"
    data = save_grasp_plot(g, out, qg.predict_motion(g), title="Fig. 5", dpi=50, figsize=(4.0, 3.0))
    assert data.title == "Fig. 5: indeterminate" and data.status == "indeterminate"
    with Image.open(out) as im:
        im.verify()
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size == (200, 150)
        assert len(np.unique(np.asarray(im.convert("L")))) > 10  # something was drawn


def test_svg_and_pdf_by_suffix_and_bad_suffix(tmp_path: Path) -> None:
    g = box_grasp()
    save_grasp_plot(g, tmp_path / "a.svg")
    save_grasp_plot(g, tmp_path / "a.PDF")
    assert (tmp_path / "a.svg").read_text().lstrip().startswith("<?xml")
    assert (tmp_path / "a.PDF").read_bytes().startswith(b"%PDF")
    with pytest.raises(qg.GraspInputError, match=r"^path: unsupported suffix"):
        save_grasp_plot(g, tmp_path / "a.jpg")
    assert not (tmp_path / "a.jpg").exists()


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
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 100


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
