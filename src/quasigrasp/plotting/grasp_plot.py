"""A picture of a grasp and of its predicted instantaneous motion.

Planar grasps (n_q = 3): the object (a polygon outline when given, else the convex hull of
the contact points, lightly), the contacts, the inward normals as arrows whose length is
proportional to the contact force c_n (all the same length when the forces are unknown), the
centre of mass and the gravity arrow when the grasp has gravity, and the motion: for a twist
``(vx, vy, w)`` of the reference point ``r`` the instantaneous centre of rotation

    ICR = r + (-vy, vx) / w        (the point of zero velocity)

or, for ``w ~ 0``, an arrow along the translation, and the velocity field
``v(p) = (vx, vy) + w z x (p - r)`` on a grid over the object. Unstable grasps show their
``unstable_twist`` (the falling motion) in the same way; indeterminate ones also show the ICR
of each free direction (eq 43), lightly. The status is in the title.

Spatial grasps (n_q = 6): a 3-D view of the contacts, the force-scaled normals, the linear
velocity of the reference point and the instantaneous screw axis (through
``r + w x v / |w|^2`` along ``w``).

The functions return a :class:`PlotData` holding the numbers behind the drawing, so they can
be checked without looking at pixels. Drawing is headless: figures are plain
:class:`matplotlib.figure.Figure` objects with an Agg canvas (no pyplot window, nothing kept
in pyplot's figure list).

>>> instantaneous_center([0.0, 1.0, 1.0], [0.0, 0.0])   # rotating about (-1, 0)
array([-1.,  0.])
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

if "matplotlib.pyplot" not in sys.modules:  # headless unless the caller chose a backend already
    matplotlib.use("Agg")

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from numpy.typing import NDArray

from ..atomic import check_output_target, write_atomic
from ..geometry.polygon import as_pose
from ..grasp import Grasp
from ..motion import MotionResult, MotionStatus
from ..tolerances import DISPLAY_TOLERANCES
from ..validation import GraspInputError

__all__ = [
    "IMAGE_SUFFIXES",
    "PlotData",
    "check_image_path",
    "convex_hull_2d",
    "instantaneous_center",
    "plot_grasp",
    "save_grasp_plot",
    "screw_axis_point",
    "velocity_field",
]

FloatArray = NDArray[np.float64]

#: file suffixes :func:`save_grasp_plot` writes
IMAGE_SUFFIXES = (".png", ".svg", ".pdf")

#: a twist with ``|w| * L <= TRANSLATION_RTOL * |v|`` is drawn as a pure translation
#: (:attr:`quasigrasp.tolerances.DisplayTolerances.translation`)
TRANSLATION_RTOL = DISPLAY_TOLERANCES.translation

_FORCE_COLOR = "tab:blue"
_MOTION_COLOR = "tab:orange"
_UNSTABLE_COLOR = "tab:red"
_FREE_COLOR = "tab:purple"
_GRAVITY_COLOR = "tab:green"


# ------------------------------------------------------------------------------ the numbers
@dataclass(frozen=True, eq=False)
class PlotData:
    """The numbers behind a drawing of a grasp (world = the grasp's frame).

    ``arrow_bases``/``arrow_vectors`` (n_c x d): the contact arrows, based at the contact
    points along the inward normals; ``force_scaled`` says whether their lengths are
    ``force_scale * c_n`` (forces known) or all ``arrow_length`` (forces unknown).
    ``twist`` is the twist drawn (``twist_kind`` "object_velocity" or "unstable_twist", None
    when no motion is drawn); planar: ``icr`` its instantaneous centre of rotation (None for a
    translation or no motion) and ``translation_direction`` the unit direction of a pure
    translation (else None); ``free_icrs``/``free_translation_directions`` the same for each
    free direction of an indeterminate grasp; ``field_points``/``field_vectors`` the velocity
    field (true velocities; drawn scaled). Spatial: ``linear_velocity``, ``angular_velocity``
    and ``axis_point`` (a point on the screw axis, None when ``w = 0``). ``ax`` is the
    matplotlib axes drawn on.
    """

    dimension: int
    status: str | None
    title: str
    reference_point: FloatArray
    arrow_bases: FloatArray
    arrow_vectors: FloatArray
    force_scaled: bool
    force_scale: float | None
    arrow_length: float
    twist: FloatArray | None = None
    twist_kind: str | None = None
    icr: FloatArray | None = None
    translation_direction: FloatArray | None = None
    free_icrs: tuple[FloatArray | None, ...] = ()
    free_translation_directions: tuple[FloatArray | None, ...] = ()
    outline: FloatArray | None = None
    field_points: FloatArray | None = None
    field_vectors: FloatArray | None = None
    center_of_mass: FloatArray | None = None
    gravity_vector: FloatArray | None = None
    linear_velocity: FloatArray | None = None
    angular_velocity: FloatArray | None = None
    axis_point: FloatArray | None = None
    ax: Any = field(default=None, repr=False)


# ------------------------------------------------------------------------------ kinematics
def instantaneous_center(twist: Any, reference: Any, length_scale: float = 1.0) -> FloatArray | None:
    """The ICR ``r + (-vy, vx) / w`` of a planar twist ``(vx, vy, w)`` of the point ``r``.

    None when the twist is (to ``TRANSLATION_RTOL``, with lengths measured by
    ``length_scale``) a pure translation or zero.

    >>> instantaneous_center([0.5, 0.0, 0.5], [0.0, 0.0])
    array([0., 1.])
    >>> instantaneous_center([1.0, 0.0, 0.0], [0, 0]) is None
    True
    """
    t = np.asarray(twist, dtype=float)
    r = np.asarray(reference, dtype=float)
    v, w = t[:2], float(t[2])
    if w == 0.0 or abs(w) * length_scale <= TRANSLATION_RTOL * float(np.linalg.norm(v)):
        return None
    return r + np.array([-v[1], v[0]]) / w


def _translation_direction(twist: FloatArray, length_scale: float) -> FloatArray | None:
    """The unit direction of a (numerically) pure planar translation, else None."""
    v = twist[:2]
    speed = float(np.linalg.norm(v))
    if speed == 0.0 or abs(float(twist[2])) * length_scale > TRANSLATION_RTOL * speed:
        return None
    return v / speed


def velocity_field(twist: Any, reference: Any, points: Any) -> FloatArray:
    """Velocities ``v + w z x (p - r)`` of the object points ``p`` (rows) for a planar twist.

    >>> velocity_field([0.0, 0.0, 1.0], [0.0, 0.0], [[1.0, 0.0], [0.0, 2.0]])
    array([[ 0.,  1.],
           [-2.,  0.]])
    """
    t = np.asarray(twist, dtype=float)
    rel = np.asarray(points, dtype=float) - np.asarray(reference, dtype=float)
    return t[:2] + t[2] * np.column_stack([-rel[:, 1], rel[:, 0]]) + 0.0


def screw_axis_point(twist: Any, reference: Any) -> FloatArray | None:
    """A point ``r + w x v / |w|^2`` of the instantaneous screw axis of a spatial twist.

    >>> screw_axis_point([0.0, 1.0, 0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    array([-1.,  0.,  0.])
    """
    t = np.asarray(twist, dtype=float)
    v, w = t[:3], t[3:]
    ww = float(w @ w)
    if ww == 0.0:
        return None
    return np.asarray(reference, dtype=float) + np.cross(w, v) / ww + 0.0


def convex_hull_2d(points: Any) -> FloatArray:
    """Counter-clockwise convex hull of planar points (Andrew's monotone chain).

    Returns the hull vertices (rows); 1 or 2 rows for coincident or collinear points.

    >>> convex_hull_2d([[0, 0], [1, 0], [1, 1], [0.5, 0.5], [0, 1]])
    array([[0., 0.],
           [1., 0.],
           [1., 1.],
           [0., 1.]])
    """
    pts = np.unique(np.asarray(points, dtype=float).reshape(-1, 2), axis=0)
    if len(pts) <= 2:
        return pts

    def half(seq: FloatArray) -> list[FloatArray]:
        out: list[FloatArray] = []
        for p in seq:
            while len(out) >= 2:
                a, b = out[-2], out[-1]
                if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0.0:
                    break
                out.pop()
            out.append(p)
        return out

    lower = half(pts)
    upper = half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


# ------------------------------------------------------------------------------ helpers
def _new_axes(dimension: int, figsize: tuple[float, float] = (6.4, 6.0)) -> Any:
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    if dimension == 3:
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)

        return fig.add_subplot(projection="3d")
    return fig.add_subplot()


def _status_of(motion: MotionResult | None) -> str | None:
    if motion is None:
        return None
    status = motion.status
    return status.value if isinstance(status, MotionStatus) else str(status)


def _drawn_twist(motion: MotionResult | None) -> tuple[FloatArray | None, str | None]:
    if motion is None:
        return None, None
    if motion.object_velocity is not None:
        return np.asarray(motion.object_velocity, dtype=float), "object_velocity"
    if motion.unstable_twist is not None:
        return np.asarray(motion.unstable_twist, dtype=float), "unstable_twist"
    return None, None


def _contact_arrows(
    grasp: Grasp, motion: MotionResult | None, arrow_length: float
) -> tuple[FloatArray, FloatArray, bool, float | None]:
    d = grasp.dimension
    if grasp.points is None or grasp.normals is None:
        return np.zeros((0, d)), np.zeros((0, d)), False, None
    bases = np.asarray(grasp.points, dtype=float)
    normals = np.asarray(grasp.normals, dtype=float)
    normals = normals / np.linalg.norm(normals, axis=1)[:, None]
    forces = None if motion is None or motion.contact_forces is None else np.asarray(motion.contact_forces, float)
    if forces is None or forces.shape != (grasp.n_c,) or not np.all(np.isfinite(forces)):
        return bases, normals * arrow_length, False, None
    biggest = float(np.max(np.abs(forces)))
    scale = arrow_length / biggest if biggest > 0.0 else 0.0
    return bases, normals * (scale * forces)[:, None], True, scale


def _format_point(p: FloatArray | None) -> str:
    if p is None:
        return "none"
    return "(" + ", ".join(f"{x:.3g}" for x in p) + ")"


def _title(base: str | None, status: str | None) -> str:
    text = base if base else "grasp"
    if status is None:
        return f"{text}: no motion prediction"
    return f"{text}: {status.replace('_', ' ')}"


def _in_view(p: FloatArray, centre: FloatArray, size: float) -> bool:
    return bool(np.linalg.norm(p - centre) <= 4.0 * size)


# ------------------------------------------------------------------------------ planar
def _plot_planar(
    grasp: Grasp, motion: MotionResult | None, ax: Any, polygon: Any, pose: Any, title: str
) -> PlotData:
    ref = np.zeros(2) if grasp.reference_point is None else np.asarray(grasp.reference_point, float)
    outline: FloatArray | None = None
    hull_only = False
    if polygon is not None:
        outline = polygon.world_vertices(pose) if pose is not None else np.asarray(polygon.vertices, float)
    elif grasp.points is not None:
        outline = convex_hull_2d(grasp.points)
        hull_only = True

    # the extent of the picture
    cloud, lo, hi, size, com = _extent(grasp, ref, outline)
    centre = 0.5 * (lo + hi)
    arrow_length = 0.25 * size

    # object
    if outline is not None:
        if len(outline) >= 3:
            closed = np.vstack([outline, outline[:1]])
            if hull_only:
                ax.fill(outline[:, 0], outline[:, 1], color="0.9", zorder=0)
                ax.plot(closed[:, 0], closed[:, 1], color="0.6", lw=1.0, ls="--", zorder=1, label="contact hull")
            else:
                ax.fill(outline[:, 0], outline[:, 1], color="0.85", zorder=0)
                ax.plot(closed[:, 0], closed[:, 1], color="0.2", lw=1.5, zorder=1, label="object")
        else:
            ax.plot(outline[:, 0], outline[:, 1], color="0.6", lw=1.0, ls="--", zorder=1)

    # contacts and force-scaled normals
    bases, vectors, scaled, force_scale = _contact_arrows(grasp, motion, arrow_length)
    if len(bases):
        ax.plot(bases[:, 0], bases[:, 1], "ko", ms=5, zorder=4, label="contacts")
        ax.quiver(bases[:, 0], bases[:, 1], vectors[:, 0], vectors[:, 1], angles="xy", scale_units="xy",
                  scale=1.0, color=_FORCE_COLOR, width=0.006, zorder=5,
                  label="contact forces" if scaled else "normals")
        for i, p in enumerate(bases):
            ax.annotate(str(i), p, textcoords="offset points", xytext=(4, -10), fontsize=8, color="0.3")
        cloud.append(bases + vectors)

    # centre of mass and gravity
    gravity_vector = None
    if com is not None and grasp.gravity is not None:
        f = np.asarray(grasp.gravity.force, float)
        fn = float(np.linalg.norm(f))
        ax.plot(com[0], com[1], marker="o", mfc="white", mec="k", ms=8, zorder=6, label="centre of mass")
        if fn > 0.0:
            gravity_vector = f / fn * arrow_length
            ax.quiver([com[0]], [com[1]], [gravity_vector[0]], [gravity_vector[1]], angles="xy",
                      scale_units="xy", scale=1.0, color=_GRAVITY_COLOR, width=0.006, zorder=6, label="gravity")
            cloud.append((com + gravity_vector)[None, :])

    # the motion
    twist, kind = _drawn_twist(motion)
    icr = direction = None
    field_points = field_vectors = None
    if twist is not None:
        color = _UNSTABLE_COLOR if kind == "unstable_twist" else _MOTION_COLOR
        icr = instantaneous_center(twist, ref, size)
        direction = _translation_direction(twist, size)
        if icr is not None or direction is not None:
            gx = np.linspace(lo[0] - 0.1 * size, hi[0] + 0.1 * size, 9)
            gy = np.linspace(lo[1] - 0.1 * size, hi[1] + 0.1 * size, 9)
            mx, my = np.meshgrid(gx, gy)
            field_points = np.column_stack([mx.ravel(), my.ravel()])
            field_vectors = velocity_field(twist, ref, field_points)
            fmax = float(np.max(np.linalg.norm(field_vectors, axis=1)))
            spacing = 0.9 * min(gx[1] - gx[0], gy[1] - gy[0])
            if fmax > 0.0:
                ax.quiver(field_points[:, 0], field_points[:, 1], field_vectors[:, 0], field_vectors[:, 1],
                          angles="xy", scale_units="xy", scale=fmax / spacing, color=color, alpha=0.45,
                          width=0.004, zorder=2, label="velocity field")
        label = "falling motion" if kind == "unstable_twist" else "motion"
        if icr is not None:
            sense = "ccw" if twist[2] > 0 else "cw"
            ax.plot(icr[0], icr[1], marker="X", color=color, ms=11, mec="k", zorder=7, label=f"ICR ({label})")
            ax.annotate(f"ICR {_format_point(icr)} {sense}", icr, textcoords="offset points", xytext=(6, 6),
                        fontsize=8, color=color)
            if _in_view(icr, centre, size):
                cloud.append(icr[None, :])
        elif direction is not None:
            start = outline.mean(axis=0) if outline is not None else ref
            vec = direction * arrow_length * 1.5
            ax.quiver([start[0]], [start[1]], [vec[0]], [vec[1]], angles="xy", scale_units="xy", scale=1.0,
                      color=color, width=0.012, zorder=7, label=f"translation ({label})")

    free_icrs: list[FloatArray | None] = []
    free_dirs: list[FloatArray | None] = []
    if motion is not None and motion.status is MotionStatus.INDETERMINATE and motion.free_directions is not None:
        free = np.asarray(motion.free_directions, float)
        start = outline.mean(axis=0) if outline is not None else ref
        for k in range(free.shape[1]):
            col = free[:, k]
            c = instantaneous_center(col, ref, size)
            dvec = _translation_direction(col, size)
            free_icrs.append(c)
            free_dirs.append(dvec)
            lab = "free direction ICR" if k == 0 else None
            if c is not None:
                ax.plot(c[0], c[1], marker="P", color=_FREE_COLOR, alpha=0.5, ms=10, zorder=6, label=lab)
                ax.annotate(f"free {k}: ICR {_format_point(c)}", c, textcoords="offset points", xytext=(6, -12),
                            fontsize=7, color=_FREE_COLOR, alpha=0.7)
                if _in_view(c, centre, size):
                    cloud.append(c[None, :])
            elif dvec is not None:
                vec = dvec * arrow_length
                ax.quiver([start[0]], [start[1]], [vec[0]], [vec[1]], angles="xy", scale_units="xy", scale=1.0,
                          color=_FREE_COLOR, alpha=0.5, width=0.008, zorder=6,
                          label="free translation" if k == 0 else None)

    everything = np.vstack(cloud)
    lo2, hi2 = everything.min(axis=0), everything.max(axis=0)
    pad = 0.12 * max(float(np.max(hi2 - lo2)), DISPLAY_TOLERANCES.extent)
    ax.set_xlim(lo2[0] - pad, hi2[0] + pad)
    ax.set_ylim(lo2[1] - pad, hi2[1] + pad)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(title, fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=7, framealpha=0.6)
    ax.grid(True, alpha=0.2)

    return PlotData(
        dimension=2, status=_status_of(motion), title=title, reference_point=ref,
        arrow_bases=bases, arrow_vectors=vectors, force_scaled=scaled, force_scale=force_scale,
        arrow_length=arrow_length, twist=twist, twist_kind=kind, icr=icr, translation_direction=direction,
        free_icrs=tuple(free_icrs), free_translation_directions=tuple(free_dirs), outline=outline,
        field_points=field_points, field_vectors=field_vectors, center_of_mass=com,
        gravity_vector=gravity_vector, ax=ax,
    )


def _extent(grasp: Grasp, ref: FloatArray, outline: FloatArray | None
            ) -> tuple[list[FloatArray], FloatArray, FloatArray, float, FloatArray | None]:
    """The points a picture must show (the reference point, the outline, the contacts, the
    centre of mass; the caller appends arrows to the list), their bounding box (lo, hi), its
    diagonal, and the centre of mass."""
    cloud = [ref[None, :]]
    if outline is not None:
        cloud.append(outline)
    if grasp.points is not None:
        cloud.append(np.asarray(grasp.points, float))
    com = None if grasp.gravity is None else np.asarray(grasp.gravity.center_of_mass, float)
    if com is not None:
        cloud.append(com[None, :])
    pts = np.vstack(cloud)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return cloud, lo, hi, float(np.linalg.norm(hi - lo)) or 1.0, com


# ------------------------------------------------------------------------------ spatial
def _plot_spatial(grasp: Grasp, motion: MotionResult | None, ax: Any, title: str) -> PlotData:
    ref = np.zeros(3) if grasp.reference_point is None else np.asarray(grasp.reference_point, float)
    cloud, lo, hi, size, com = _extent(grasp, ref, None)
    arrow_length = 0.25 * size

    bases, vectors, scaled, force_scale = _contact_arrows(grasp, motion, arrow_length)
    if len(bases):
        ax.scatter(bases[:, 0], bases[:, 1], bases[:, 2], color="k", s=20, label="contacts")
        ax.quiver(bases[:, 0], bases[:, 1], bases[:, 2], vectors[:, 0], vectors[:, 1], vectors[:, 2],
                  color=_FORCE_COLOR, label="contact forces" if scaled else "normals")
        cloud.append(bases + vectors)

    gravity_vector = None
    if com is not None and grasp.gravity is not None:
        ax.scatter([com[0]], [com[1]], [com[2]], color="white", edgecolors="k", s=50, label="centre of mass")
        f = np.asarray(grasp.gravity.force, float)
        fn = float(np.linalg.norm(f))
        if fn > 0.0:
            gravity_vector = f / fn * arrow_length
            ax.quiver([com[0]], [com[1]], [com[2]], [gravity_vector[0]], [gravity_vector[1]], [gravity_vector[2]],
                      color=_GRAVITY_COLOR, label="gravity")
            cloud.append((com + gravity_vector)[None, :])

    twist, kind = _drawn_twist(motion)
    lin = ang = axis_point = None
    if twist is not None:
        color = _UNSTABLE_COLOR if kind == "unstable_twist" else _MOTION_COLOR
        lin, ang = twist[:3].copy(), twist[3:].copy()
        vn, wn = float(np.linalg.norm(lin)), float(np.linalg.norm(ang))
        if vn > 0.0:
            vec = lin / vn * arrow_length * 1.5
            ax.quiver([ref[0]], [ref[1]], [ref[2]], [vec[0]], [vec[1]], [vec[2]], color=color, linewidth=2.5,
                      label="linear velocity")
            cloud.append((ref + vec)[None, :])
        axis_point = screw_axis_point(twist, ref)
        if axis_point is not None and wn > 0.0:
            u = ang / wn
            # the point of the axis nearest the picture's centre
            centre = 0.5 * (lo + hi)
            foot = axis_point + u * float(u @ (centre - axis_point))
            seg = np.vstack([foot - 0.6 * size * u, foot + 0.6 * size * u])
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=color, ls="--", lw=1.5, label="screw axis")
            vec = u * arrow_length
            ax.quiver([foot[0]], [foot[1]], [foot[2]], [vec[0]], [vec[1]], [vec[2]], color=color,
                      label="angular velocity")
            if np.linalg.norm(foot - centre) <= 4.0 * size:
                cloud.append(seg)

    everything = np.vstack(cloud)
    lo2, hi2 = everything.min(axis=0), everything.max(axis=0)
    half = 0.5 * max(float(np.max(hi2 - lo2)), DISPLAY_TOLERANCES.extent) * 1.1
    mid = 0.5 * (lo2 + hi2)
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(title, fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper left", fontsize=7, framealpha=0.6)

    return PlotData(
        dimension=3, status=_status_of(motion), title=title, reference_point=ref,
        arrow_bases=bases, arrow_vectors=vectors, force_scaled=scaled, force_scale=force_scale,
        arrow_length=arrow_length, twist=twist, twist_kind=kind, center_of_mass=com,
        gravity_vector=gravity_vector, linear_velocity=lin, angular_velocity=ang, axis_point=axis_point, ax=ax,
    )


# ------------------------------------------------------------------------------ public
def plot_grasp(
    grasp: Grasp,
    motion: MotionResult | None = None,
    ax: Any = None,
    polygon: Any = None,
    pose: Any = None,
    title: str | None = None,
) -> PlotData:
    """Draw ``grasp`` (and ``motion``, a :func:`~quasigrasp.predict_motion` result) on ``ax``.

    ``ax``: a matplotlib axes (3-D for spatial grasps); by default a new headless figure is
    made (``PlotData.ax.figure``). ``polygon``: a
    :class:`~quasigrasp.geometry.polygon.ConvexPolygon` in its body frame, drawn at ``pose``
    ``(x, y, theta)`` in the grasp's frame (as given when ``pose`` is None); planar only.
    ``title``: prefix of the title, which always names the status.
    With ``motion=None`` no motion is drawn and the arrows are unit normals.

    >>> from quasigrasp.reproduction.paper import figure_five
    >>> from quasigrasp import predict_motion
    >>> g = figure_five(0.0)
    >>> data = plot_grasp(g, predict_motion(g))
    >>> data.status, data.free_icrs[0].round(9).tolist()
    ('indeterminate', [0.0, 1.0])
    """
    if not isinstance(grasp, Grasp):
        raise GraspInputError("grasp", f"expected a quasigrasp.Grasp, got {type(grasp).__name__}")
    if motion is not None and not isinstance(motion, MotionResult):
        raise GraspInputError("motion", f"expected a quasigrasp.MotionResult, got {type(motion).__name__}")
    if pose is not None:
        pose = as_pose(pose)
    status = _status_of(motion)
    full_title = _title(title, status)
    if ax is None:
        ax = _new_axes(grasp.dimension)
    if grasp.dimension == 3:
        if polygon is not None:
            raise GraspInputError("polygon", "only planar grasps can be drawn with a polygon")
        if getattr(ax, "name", "") != "3d":
            raise GraspInputError("ax", "a spatial grasp needs a 3-D axes (projection='3d')")
        return _plot_spatial(grasp, motion, ax, full_title)
    return _plot_planar(grasp, motion, ax, polygon, pose, full_title)


def check_image_path(path: str | Path, field: str = "path") -> Path:
    """``path`` as a :class:`~pathlib.Path` if its suffix is one of ``IMAGE_SUFFIXES`` and its
    directory exists; else :class:`GraspInputError` naming ``field``.

    >>> check_image_path("grasp.jpg", "-o")
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: -o: unsupported suffix '.jpg' (use .png, .svg or .pdf)
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in IMAGE_SUFFIXES:
        shown = repr(suffix) if suffix else "none"
        raise GraspInputError(field, f"unsupported suffix {shown} (use .png, .svg or .pdf)")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise GraspInputError(field, f"directory {str(parent)!r} does not exist")
    return p


def save_grasp_plot(
    grasp: Grasp,
    path: str | Path,
    motion: MotionResult | None = None,
    polygon: Any = None,
    pose: Any = None,
    title: str | None = None,
    dpi: int = 120,
    figsize: tuple[float, float] = (6.4, 6.0),
    force: bool = False,
) -> PlotData:
    """:func:`plot_grasp` on a new figure, written to ``path`` (PNG, SVG or PDF by suffix) in
    one piece (:func:`quasigrasp.atomic.write_atomic`); an existing file is replaced only with
    ``force``."""
    p = check_image_path(path)
    check_output_target(p, "path", force)
    ax = _new_axes(grasp.dimension if isinstance(grasp, Grasp) else 2, figsize)
    data = plot_grasp(grasp, motion, ax=ax, polygon=polygon, pose=pose, title=title)
    fig = ax.figure
    fig.tight_layout()
    write_atomic(p, lambda target: fig.savefig(target, dpi=dpi, format=p.suffix.lower().lstrip(".")), force)
    return data

