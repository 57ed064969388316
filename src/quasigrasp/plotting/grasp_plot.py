"""A picture of a grasp, of the forces that hold it and of its predicted instantaneous motion.

Planar grasps (n_q = 3):

* the object: its outline when the grasp has one (a grasp file's ``object`` section, or the
  ``polygon`` argument), else the convex hull of the contact points, dashed and labelled
  "contact hull" so that it is not mistaken for the object;
* the hand, when the grasp has one from a hand section: the palm and each finger's links,
  joints and fingertip;
* the contacts, numbered as in the grasp, and their inward normals (thin, all one length, so
  that a contact carrying no force still shows its normal);
* the contact forces ``c_n`` as arrows along the normals and the load - gravity ``m g`` at the
  centre of mass, or the external wrench's force on its line of action - on **one** force
  scale (``PlotData.force_scale``, length per unit force): the arrows of an equilibrium add up
  to zero in the picture. When the forces are unknown (no prediction, an unstable or infeasible
  grasp) only the normals are drawn and the load's arrow has a fixed length;
* the hand's velocities at the contacts and the object's velocity field on one velocity scale;
* the motion: for a twist ``(vx, vy, w)`` of the reference point ``r`` the instantaneous
  centre of rotation

      ICR = r + (-vy, vx) / w        (the point of zero velocity)

  with an arc showing its sense, or an arrow along a pure translation. An unstable grasp shows
  how it falls (Gauss's principle, ``MotionResult.falling_acceleration``, when the inertia is
  known; else the paper's ``unstable_twist``); an indeterminate one the ICR of each free
  direction (eq 43);
* the title: the status, and the closure class with the form-closure measure d.

Spatial grasps (n_q = 6): a 3-D view with equal scales on the three axes: the object's faces
(or the contact hull), the numbered contacts, normals, forces and load on one scale, the linear
velocity of the reference point and the instantaneous screw axis (through ``r + w x v / |w|^2``
along ``w``), and the screw axes of the free directions.

The legend sits outside the axes, and the limits hug what is drawn. A grasp in matrix form has
no points to draw: :func:`plot_grasp` refuses it (``nothing to draw: the grasp is given in matrix
form``).

The functions return a :class:`PlotData` holding the numbers behind the drawing, so they can
be checked without looking at pixels. Drawing is headless: figures are plain
:class:`matplotlib.figure.Figure` objects with an Agg canvas (no pyplot window, nothing kept
in pyplot's figure list).

>>> instantaneous_center([0.0, 1.0, 1.0], [0.0, 0.0])   # rotating about (-1, 0)
array([-1.,  0.])
"""

from __future__ import annotations

import math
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
from matplotlib.patches import Arc, Circle, FancyArrowPatch
from matplotlib.patches import Polygon as PolygonPatch
from numpy.typing import NDArray

from ..atomic import check_output_target, write_atomic
from ..geometry.polygon import as_pose
from ..grasp import Grasp
from ..motion import MotionResult, MotionStatus
from ..normalization import drop_roundoff
from ..tolerances import DISPLAY_TOLERANCES
from ..validation import GraspInputError

__all__ = [
    "IMAGE_SUFFIXES",
    "MATRIX_FORM_PROBLEM",
    "PlotData",
    "check_drawable",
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

#: the problem :func:`plot_grasp` reports for a grasp without contact points
MATRIX_FORM_PROBLEM = "nothing to draw: the grasp is given in matrix form (W_n without contact points)"

_FORCE_COLOR = "tab:blue"
_NORMAL_COLOR = "0.25"
_MOTION_COLOR = "tab:orange"
_UNSTABLE_COLOR = "tab:red"
_FREE_COLOR = "tab:purple"
_GRAVITY_COLOR = "tab:green"
_HAND_VELOCITY_COLOR = "tab:pink"
_OBJECT_FACE = "#f2d7a6"
_HAND_FACE = "0.6"

#: the longest force arrow, the normals and the motion arrows, as fractions of the grasp's size
_ARROW = 0.3
_NORMAL = 0.12
_SENSE_ARC = 0.06


# ------------------------------------------------------------------------------ the numbers
@dataclass(frozen=True, eq=False)
class PlotData:
    """The numbers behind a drawing of a grasp (world = the grasp's frame).

    Arrows. ``arrow_bases``/``arrow_vectors`` (n_c x d): the contact-force arrows, based at the
    contact points along the inward normals; ``force_scaled`` says whether their lengths are
    ``force_scale * c_n`` (forces known) or, forces unknown, the normals themselves.
    ``force_scale`` is the length per unit force of every force arrow - the contacts' and the
    load's: ``gravity_vector = force_scale * gravity_force`` (``m g``), and likewise
    ``external_force_vector`` drawn at ``external_force_point`` on the line of action of a load
    given as an external wrench (``external_force``). ``arrow_length`` is the longest force
    arrow (the load's arrow when the forces are unknown). ``normal_vectors`` the inward normals
    as drawn, all ``normal_length`` long. ``hand_velocity_vectors`` (at the contacts, or None)
    and the velocity field are drawn ``velocity_scale`` long per unit speed.

    Motion. ``twist`` the twist drawn (``twist_kind`` "object_velocity", "falling_acceleration"
    (the direction of Gauss's fall) or "unstable_twist"; None when no motion is drawn); planar:
    ``icr`` its instantaneous centre of rotation (None for a translation or no motion),
    ``icr_sense`` "ccw" or "cw", ``translation_direction`` the unit direction of a pure
    translation (else None); ``free_icrs``/``free_translation_directions`` the same for each free
    direction of an indeterminate grasp; ``field_points``/``field_vectors`` the velocity field
    (true velocities) at points of the object. Spatial: ``linear_velocity``,
    ``angular_velocity``, ``axis_point`` (a point on the screw axis, None when ``w = 0``) and
    ``free_axis_points``.

    The picture. ``object_kind`` "object" (the grasp's object, or the ``polygon`` argument),
    "contact hull" or None; ``outline`` the planar object's (or hull's) vertices;
    ``object_faces`` a spatial object's faces (each a polygon of rows); ``palm_outline`` and
    ``finger_polylines`` (joints to fingertip) of the hand; ``contact_labels`` the contacts'
    numbers as written; ``title`` (with ``closure`` "form", "strong_force" or "force" and
    ``closure_measure`` d when known); ``limits`` the axis limits ((xmin, xmax), (ymin, ymax)[,
    (zmin, zmax)]) and ``data_bounds`` the box (lo, hi) of what is drawn. ``ax`` is the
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
    icr_sense: str | None = None
    translation_direction: FloatArray | None = None
    free_icrs: tuple[FloatArray | None, ...] = ()
    free_translation_directions: tuple[FloatArray | None, ...] = ()
    free_axis_points: tuple[FloatArray | None, ...] = ()
    outline: FloatArray | None = None
    object_kind: str | None = None
    object_faces: tuple[FloatArray, ...] = ()
    field_points: FloatArray | None = None
    field_vectors: FloatArray | None = None
    center_of_mass: FloatArray | None = None
    gravity_force: FloatArray | None = None
    gravity_vector: FloatArray | None = None
    external_force: FloatArray | None = None
    external_force_point: FloatArray | None = None
    external_force_vector: FloatArray | None = None
    normal_vectors: FloatArray | None = None
    normal_length: float = 0.0
    hand_velocity_vectors: FloatArray | None = None
    velocity_scale: float | None = None
    field_scale: float | None = None
    fingertips: tuple[tuple[int, FloatArray, float], ...] = ()
    palm_outline: FloatArray | None = None
    finger_polylines: tuple[FloatArray, ...] = ()
    contact_labels: tuple[str, ...] = ()
    closure: str | None = None
    closure_measure: float | None = None
    limits: tuple[tuple[float, float], ...] = ()
    data_bounds: tuple[FloatArray, FloatArray] | None = None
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


def external_force_point(wrench: Any, reference: Any, near: Any) -> FloatArray | None:
    """The point nearest ``near`` on the line of action of the force of ``wrench`` (about
    ``reference``): ``(p - r) x f = m``. None when the force is zero (a pure moment).

    >>> external_force_point([0.0, -1.0, 2.0], [0.0, 0.0], [0.0, 5.0])   # (p - r) x f = 2
    array([-2.,  5.])
    """
    w = np.asarray(wrench, dtype=float)
    r = np.asarray(reference, dtype=float)
    c = np.asarray(near, dtype=float)
    dim = r.shape[0]
    f = w[:dim]
    ff = float(f @ f)
    if ff == 0.0:
        return None
    if dim == 2:
        p0 = r + w[2] * np.array([f[1], -f[0]]) / ff
    else:
        p0 = r + np.cross(f, w[3:]) / ff
    return p0 + f * float((c - p0) @ f) / ff + 0.0


def check_drawable(grasp: Any) -> Grasp:
    """``grasp`` if it can be drawn (a :class:`Grasp` with contact points); else
    :class:`GraspInputError` naming ``grasp`` (:data:`MATRIX_FORM_PROBLEM` for the matrix form)."""
    if not isinstance(grasp, Grasp):
        raise GraspInputError("grasp", f"expected a quasigrasp.Grasp, got {type(grasp).__name__}")
    if grasp.points is None or grasp.normals is None:
        raise GraspInputError("grasp", MATRIX_FORM_PROBLEM)
    return grasp


# ------------------------------------------------------------------------------ helpers
def _new_axes(dimension: int, figsize: tuple[float, float] = (8.4, 6.0)) -> Any:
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
    falling = getattr(motion, "falling_acceleration", None)
    direction = getattr(falling, "direction", None)
    if direction is not None and np.all(np.isfinite(direction)) and np.any(direction):
        return drop_roundoff(np.asarray(direction, dtype=float)), "falling_acceleration"
    if motion.unstable_twist is not None:
        return np.asarray(motion.unstable_twist, dtype=float), "unstable_twist"
    return None, None


def _unit_normals(grasp: Grasp) -> FloatArray:
    normals = np.asarray(grasp.normals, dtype=float)
    return normals / np.linalg.norm(normals, axis=1)[:, None]


def _load(grasp: Grasp, centre: FloatArray) -> tuple[FloatArray | None, FloatArray | None, str]:
    """(the load's force, the point it is drawn at, its legend label); a pure moment: (None, None, label)."""
    ref = np.zeros(grasp.dimension) if grasp.reference_point is None else np.asarray(grasp.reference_point, float)
    if grasp.gravity is not None:
        f = np.asarray(grasp.gravity.force, float)
        return f, np.asarray(grasp.gravity.center_of_mass, float), f"gravity m g ({_norm_text(f)})"
    g = np.asarray(grasp.external_wrench, float)
    point = external_force_point(g, ref, centre)
    f = g[: grasp.dimension]
    if point is None:
        return None, None, "external moment " + _format_point(g[grasp.dimension:])
    return f, point, f"external force ({_norm_text(f)})"


def _norm_text(v: FloatArray) -> str:
    return f"|f| = {float(np.linalg.norm(v)):.3g}"


def _force_arrows(
    grasp: Grasp, motion: MotionResult | None, load: FloatArray | None, arrow_length: float, normal_length: float
) -> tuple[FloatArray, FloatArray, bool, float | None, FloatArray | None]:
    """(bases, force vectors, forces known, force scale, the load's vector)."""
    bases = np.asarray(grasp.points, dtype=float)
    normals = _unit_normals(grasp)
    forces = None if motion is None or motion.contact_forces is None else np.asarray(motion.contact_forces, float)
    load_size = 0.0 if load is None else float(np.linalg.norm(load))
    if forces is None or forces.shape != (grasp.n_c,) or not np.all(np.isfinite(forces)):
        load_vec = None if load is None or load_size == 0.0 else load / load_size * arrow_length
        return bases, normals * normal_length, False, None, load_vec
    biggest = max(float(np.max(np.abs(forces))), load_size)
    scale = arrow_length / biggest if biggest > 0.0 else 0.0
    load_vec = None if load is None or load_size == 0.0 else load * scale
    return bases, normals * (scale * forces)[:, None], True, scale, load_vec


def _hand_velocities(grasp: Grasp) -> tuple[FloatArray | None, str]:
    """The hand's velocity at each contact (rows) and how it is known, or (None, "")."""
    if grasp.hand_velocity is not None:
        return np.asarray(grasp.hand_velocity, float), "hand velocity"
    hand = grasp.hand
    model = getattr(hand, "model", None)
    links = getattr(hand, "contact_links", None)
    if model is not None and links is not None and len(links) == grasp.n_c:
        theta, theta_dot = hand.joint_angles, hand.joint_velocities
        rows = []
        for p, (finger, link) in zip(np.asarray(grasp.points, float), links, strict=True):
            if finger is None:
                rows.append(model.palm.point_velocity(p) if model.palm is not None else np.zeros(2))
            else:
                rows.append(model.point_jacobian(p, finger, link, theta) @ theta_dot)
        return np.array(rows, float).reshape(grasp.n_c, grasp.dimension), "hand velocity"
    if np.any(grasp.hand_normal_velocity):
        return _unit_normals(grasp) * np.asarray(grasp.hand_normal_velocity, float)[:, None], \
            "hand velocity (normal part)"
    return None, ""


def _hand_parts(grasp: Grasp) -> tuple[FloatArray | None, list[tuple[FloatArray, float]]]:
    """(palm vertices, [(finger joints to fingertip, fingertip radius)]) of a planar grasp's hand."""
    hand = grasp.hand
    if hand is None or grasp.dimension != 2:
        return None, []
    model = getattr(hand, "model", hand)
    palm = getattr(model, "palm", None)
    palm_v = None if palm is None else np.asarray(palm.world_shape().vertices, float)
    fingers: list[tuple[FloatArray, float]] = []
    theta = getattr(hand, "joint_angles", None)
    if theta is not None:
        for i, finger in enumerate(getattr(model, "fingers", ())):
            joints = np.asarray(finger.joint_positions(model.finger_theta(theta, i)), float)
            fingers.append((joints, float(finger.fingertip_radius)))
    return palm_v, fingers


def _fingertips(grasp: Grasp) -> tuple[tuple[int, FloatArray, float], ...]:
    """(contact, centre, radius) of the fingertips an object section placed (those whose contact
    is still the grasp's contact of that number)."""
    obj = grasp.object
    out = []
    pts = np.asarray(grasp.points, float)
    for i, centre, radius in getattr(obj, "fingertips", ()):
        c = np.asarray(centre, float)
        if 0 <= i < len(pts) and abs(float(np.linalg.norm(pts[i] - c)) - radius) <= 2.0 * obj.contact_tolerance:
            out.append((int(i), c, float(radius)))
    return tuple(out)


def _format_point(p: FloatArray | None) -> str:
    if p is None:
        return "none"
    return "(" + ", ".join(f"{x:.3g}" for x in p) + ")"


def _closure_of(grasp: Grasp, analysis: Any, closure: bool) -> tuple[str | None, float | None]:
    if analysis is not None:
        return str(analysis.closure), float(analysis.form.measure)
    if not closure:
        return None, None
    from ..closure import closure_type, form_closure, strong_force_closure

    try:
        form = form_closure(grasp)
        strong = strong_force_closure(grasp, form=form)
    except (GraspInputError, ArithmeticError, RuntimeError):  # an analysis that fails leaves the title as it is
        return None, None
    return closure_type(form, strong), float(form.measure)


_CLOSURE_TEXT = {"form": "form closure", "strong_force": "strong force closure",
                 "force": "no form or strong force closure"}


def _title(base: str | None, status: str | None, closure: str | None, measure: float | None) -> str:
    text = base if base else "grasp"
    text += ": no motion prediction" if status is None else f": {status.replace('_', ' ')}"
    if closure is not None:
        text += f"\n{_CLOSURE_TEXT.get(closure, closure)}"
        if measure is not None:
            text += f", d = {measure:.3g}"
    return text


def _legend(ax: Any, below: bool = False, right: float = 1.02) -> None:
    """The legend outside the axes, on the right (``below``: under the x label, in columns):
    it covers nothing drawn."""
    handles = ax.get_legend_handles_labels()[0]
    if not handles:
        return
    if below:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), borderaxespad=4.6, fontsize=8, framealpha=0.9,
                  handlelength=1.6, ncols=min(3, len(handles)))
    else:
        ax.legend(loc="upper left", bbox_to_anchor=(right, 1.0), borderaxespad=0.0, fontsize=8, framealpha=0.9,
                  handlelength=1.6)


#: a planar picture flatter than this (height / width) has its legend below it
_FLAT = 0.55


def _load_notes(ax: Any, grasp: Grasp, load: Any, load_vec: FloatArray | None, load_label: str, scaled: bool,
                force_scale: float | None) -> tuple[FloatArray | None, FloatArray | None]:
    """The notes of the load's arrow (no load; the force scale) and the drawn arrow's vector
    (``load_vec``, None when none was drawn) as ``(gravity_vector, external_vector)`` for
    :class:`PlotData`, 2-D and 3-D alike."""
    if load_vec is None and load is None:
        _note(ax, load_label)
    if scaled and force_scale:
        _note(ax, f"force scale: 1 unit = {force_scale:.3g} long")
    if load_vec is None:
        return None, None
    return (load_vec, None) if grasp.gravity is not None else (None, load_vec)


def _note(ax: Any, text: str) -> None:
    """A legend entry with no symbol (a scale, a value)."""
    ax.plot([], [], " ", label=text)


def _points_inside(outline: FloatArray, pts: FloatArray) -> FloatArray:
    """Rows of ``pts`` inside the convex CCW ``outline`` (all of them when it has < 3 vertices)."""
    if len(outline) < 3:
        return pts
    edges = np.roll(outline, -1, axis=0) - outline
    rel = pts[:, None, :] - outline[None, :, :]
    cross = edges[None, :, 0] * rel[:, :, 1] - edges[None, :, 1] * rel[:, :, 0]
    return pts[np.all(cross >= 0.0, axis=1)]


def _sense_arc(ax: Any, centre: FloatArray, radius: float, w: float, color: str, zorder: float = 7) -> None:
    """An arc of 300 degrees about ``centre`` with an arrowhead in the sense of ``w`` (the pictures
    and the GIF frames)."""
    start, sweep = 60.0, 300.0
    ax.add_patch(Arc(tuple(centre), 2 * radius, 2 * radius, theta1=start, theta2=start + sweep, color=color,
                     lw=1.6, zorder=zorder))
    end = math.radians(start + sweep) if w > 0 else math.radians(start)
    tip = centre + radius * np.array([math.cos(end), math.sin(end)])
    tangent = np.array([-math.sin(end), math.cos(end)]) * (1.0 if w > 0 else -1.0)
    ax.add_patch(FancyArrowPatch(tuple(tip - 0.35 * radius * tangent), tuple(tip + 0.05 * radius * tangent),
                                 arrowstyle="-|>", mutation_scale=12, color=color, lw=1.6, zorder=zorder))


# ------------------------------------------------------------------------------ planar
def _plot_planar(grasp: Grasp, motion: MotionResult | None, ax: Any, polygon: Any, pose: Any, title: str,
                 closure: tuple[str | None, float | None]) -> PlotData:
    ref = np.zeros(2) if grasp.reference_point is None else np.asarray(grasp.reference_point, float)
    pts = np.asarray(grasp.points, float)
    shape = getattr(grasp.object, "shape", None) if polygon is None else polygon
    if shape is not None and hasattr(shape, "world_vertices"):
        outline = shape.world_vertices(pose) if pose is not None else np.asarray(shape.vertices, float)
        kind = "object"
    else:
        outline, kind = convex_hull_2d(pts), "contact hull"
    com = None if grasp.gravity is None else np.asarray(grasp.gravity.center_of_mass, float)

    core = np.vstack([outline, pts, ref[None, :]] + ([] if com is None else [com[None, :]]))
    lo, hi = core.min(axis=0), core.max(axis=0)
    size = float(np.linalg.norm(hi - lo)) or 1.0
    centre = 0.5 * (lo + hi)
    arrow_length, normal_length = _ARROW * size, _NORMAL * size
    cloud: list[FloatArray] = [core]

    # the object, or the contacts' hull
    if len(outline) >= 3:
        if kind == "object":
            ax.add_patch(PolygonPatch(outline, closed=True, facecolor=_OBJECT_FACE, edgecolor="0.15", lw=1.5,
                                      zorder=1, label="object"))
        else:
            ax.add_patch(PolygonPatch(outline, closed=True, facecolor="0.93", edgecolor="0.55", lw=1.0, ls="--",
                                      zorder=1, label="contact hull (no object given)"))
    elif len(outline) == 2:
        ax.plot(outline[:, 0], outline[:, 1], color="0.55", lw=1.0, ls="--", zorder=1,
                label="contact hull (no object given)")

    # the hand
    palm, fingers = _hand_parts(grasp)
    if palm is not None:
        ax.add_patch(PolygonPatch(palm, closed=True, facecolor=_HAND_FACE, edgecolor="0.2", lw=1.0, zorder=1,
                                  label="palm"))
        reach = 0.15 * size  # a long palm is shown near the object only
        cloud.append(np.clip(palm, lo - reach, hi + reach))
    polylines = []
    for k, (joints, radius) in enumerate(fingers):
        polylines.append(joints)
        ax.plot(joints[:, 0], joints[:, 1], color="0.35", lw=5, solid_capstyle="round", zorder=3,
                label="fingers" if k == 0 else None)
        ax.plot(joints[:-1, 0], joints[:-1, 1], "o", color="0.1", ms=4, zorder=3)
        if radius > 0.0:
            ax.add_patch(Circle(tuple(joints[-1]), radius, facecolor="0.5", edgecolor="0.1", zorder=3))
        cloud.append(np.vstack([joints, joints[-1:] + radius, joints[-1:] - radius]))
    tips = _fingertips(grasp)
    label = "fingertips"
    for _, centre_i, radius in tips:
        if radius > 0.0:
            ax.add_patch(Circle(tuple(centre_i), radius, facecolor="0.75", edgecolor="0.2", lw=1.0, zorder=3,
                                label=label))
            label = None
        cloud.append(np.vstack([centre_i - radius, centre_i + radius]))

    # contacts, normals, forces and the load, on one force scale
    load, load_point, load_label = _load(grasp, pts.mean(axis=0))
    bases, vectors, scaled, force_scale, load_vec = _force_arrows(grasp, motion, load, arrow_length, normal_length)
    normals = _unit_normals(grasp) * normal_length
    ax.quiver(bases[:, 0], bases[:, 1], normals[:, 0], normals[:, 1], angles="xy", scale_units="xy", scale=1.0,
              color=_NORMAL_COLOR, width=0.0025, headwidth=4, zorder=5, label="inward normals")
    if scaled:
        ax.quiver(bases[:, 0], bases[:, 1], vectors[:, 0], vectors[:, 1], angles="xy", scale_units="xy", scale=1.0,
                  color=_FORCE_COLOR, width=0.007, zorder=6, alpha=0.85, label="contact forces c_n")
        cloud.append(bases + vectors)
    cloud.append(bases + normals)
    ax.plot(bases[:, 0], bases[:, 1], "ko", ms=5, zorder=8, label="contacts")
    labels = tuple(str(i) for i in range(grasp.n_c))
    unit = _unit_normals(grasp)
    for i, p in enumerate(bases):
        ax.annotate(labels[i], p, textcoords="offset points", xytext=tuple(-12.0 * unit[i]), ha="center",
                    va="center", fontsize=9, fontweight="bold", color="0.1", zorder=9)
    if com is not None:
        ax.plot(com[0], com[1], marker="o", mfc="white", mec="k", ms=8, zorder=8, label="centre of mass")
    if load_vec is not None and load_point is not None:
        ax.quiver([load_point[0]], [load_point[1]], [load_vec[0]], [load_vec[1]], angles="xy", scale_units="xy",
                  scale=1.0, color=_GRAVITY_COLOR, width=0.007, zorder=7,
                  label=load_label if scaled else f"{load_label}, not to scale")
        cloud.append(np.vstack([load_point, load_point + load_vec]))
    drawn = load_vec if load_vec is not None and load_point is not None else None
    gravity_vector, external_vector = _load_notes(ax, grasp, load, drawn, load_label, scaled, force_scale)

    # the motion
    twist, kind_t = _drawn_twist(motion)
    icr = direction = sense = None
    field_points = field_vectors = None
    field_scale = None
    hand_v, hand_label = _hand_velocities(grasp)
    # one velocity scale for the hand's velocities, the object's at the contacts and a translation
    speeds = [] if hand_v is None else [float(np.max(np.linalg.norm(hand_v, axis=1)))]
    if twist is not None:
        icr = instantaneous_center(twist, ref, size)
        direction = _translation_direction(twist, size)
        speeds.append(float(np.max(np.linalg.norm(velocity_field(twist, ref, bases), axis=1))))
        if icr is not None:  # the field, on its own scale (a translation's field is its arrow, everywhere)
            n = 11
            mx, my = np.meshgrid(np.linspace(lo[0], hi[0], n), np.linspace(lo[1], hi[1], n))
            grid = np.column_stack([mx.ravel(), my.ravel()])
            field_points = _points_inside(outline, grid)
            if len(field_points) == 0:
                field_points = grid
            field_vectors = velocity_field(twist, ref, field_points)
            top = float(np.max(np.linalg.norm(field_vectors, axis=1)))
            field_scale = 0.9 * float(np.max(hi - lo)) / (n - 1) / top if top > 0.0 else None
    top_speed = max(speeds, default=0.0)
    velocity_scale = 0.6 * arrow_length / top_speed if top_speed > 0.0 else None
    color = _UNSTABLE_COLOR if kind_t in ("unstable_twist", "falling_acceleration") else _MOTION_COLOR
    what = {"object_velocity": "motion", "falling_acceleration": "fall",
            "unstable_twist": "fall (unstable twist)"}.get(kind_t or "", "motion")
    if field_vectors is not None and field_scale is not None:
        ax.quiver(field_points[:, 0], field_points[:, 1], field_vectors[:, 0], field_vectors[:, 1], angles="xy",
                  scale_units="xy", scale=1.0 / field_scale, color=color, alpha=0.5, width=0.0035, zorder=2,
                  label=f"velocity field ({what})")
    if hand_v is not None and velocity_scale is not None:
        moving = np.linalg.norm(hand_v, axis=1) > 0.0
        hv = hand_v * velocity_scale
        ax.quiver(bases[moving, 0], bases[moving, 1], hv[moving, 0], hv[moving, 1], angles="xy", scale_units="xy",
                  scale=1.0, color=_HAND_VELOCITY_COLOR, width=0.006, zorder=7, label=hand_label)
        cloud.append(bases[moving] + hv[moving])
    if icr is not None:
        assert twist is not None
        sense = "ccw" if twist[2] > 0 else "cw"
        ax.plot(icr[0], icr[1], marker="X", color=color, ms=11, mec="k", ls="none", zorder=8,
                label=f"ICR of the {what} {_format_point(icr)}, {sense}")
        _sense_arc(ax, icr, _SENSE_ARC * size, float(twist[2]), color)
        if np.linalg.norm(icr - centre) <= 2.0 * size:
            cloud.append(icr[None, :] + _SENSE_ARC * size * np.array([[1, 1], [-1, -1]]))
    elif direction is not None:  # on the velocity scale, beside the hand's velocities
        start = outline.mean(axis=0)
        vec = direction * arrow_length if velocity_scale is None else np.asarray(twist)[:2] * velocity_scale
        ax.quiver([start[0]], [start[1]], [vec[0]], [vec[1]], angles="xy", scale_units="xy", scale=1.0,
                  color=color, width=0.012, zorder=7, label=f"translation ({what})")
        cloud.append(np.vstack([start, start + vec]))
    elif twist is not None:
        _note(ax, "at rest (zero twist)")

    free_icrs: list[FloatArray | None] = []
    free_dirs: list[FloatArray | None] = []
    if motion is not None and motion.status is MotionStatus.INDETERMINATE and motion.free_directions is not None:
        free = np.asarray(motion.free_directions, float)
        start = outline.mean(axis=0)
        for k in range(free.shape[1]):
            col = free[:, k]
            c = instantaneous_center(col, ref, size)
            dvec = _translation_direction(col, size)
            free_icrs.append(c)
            free_dirs.append(dvec)
            if c is not None:
                ax.plot(c[0], c[1], marker="P", color=_FREE_COLOR, ms=11, mec="k", ls="none", zorder=8,
                        label=f"free direction {k}: ICR {_format_point(c)}")
                if np.linalg.norm(c - centre) <= 2.0 * size:
                    cloud.append(c[None, :])
            elif dvec is not None:  # both ways along the line, beside the motion's arrow so as not to hide it
                half = 0.5 * dvec * arrow_length
                base = start + 0.06 * size * (k + 1) * np.array([dvec[1], -dvec[0]])
                ax.add_patch(FancyArrowPatch(tuple(base - half), tuple(base + half), arrowstyle="<|-|>",
                                             mutation_scale=16, color=_FREE_COLOR, lw=2.5, zorder=7,
                                             label=f"free direction {k}: translation (either way)"))
                cloud.append(np.vstack([base - half, base + half]))

    limits, bounds = _frame_2d(ax, np.vstack(cloud))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.2)
    (x0, x1), (y0, y1) = limits
    _legend(ax, below=(y1 - y0) < _FLAT * (x1 - x0))

    return PlotData(
        dimension=2, status=_status_of(motion), title=title, reference_point=ref,
        arrow_bases=bases, arrow_vectors=vectors, force_scaled=scaled, force_scale=force_scale,
        arrow_length=arrow_length, twist=twist, twist_kind=kind_t, icr=icr, icr_sense=sense,
        translation_direction=direction, free_icrs=tuple(free_icrs), free_translation_directions=tuple(free_dirs),
        outline=outline, object_kind=kind if len(outline) else None, field_points=field_points,
        field_vectors=field_vectors, center_of_mass=com,
        gravity_force=None if grasp.gravity is None else np.asarray(grasp.gravity.force, float),
        gravity_vector=gravity_vector, external_force=None if grasp.gravity is not None else load,
        external_force_point=None if grasp.gravity is not None else load_point, external_force_vector=external_vector,
        normal_vectors=normals, normal_length=normal_length,
        hand_velocity_vectors=None if hand_v is None or velocity_scale is None else hand_v * velocity_scale,
        velocity_scale=velocity_scale, field_scale=field_scale, fingertips=tips, palm_outline=palm,
        finger_polylines=tuple(polylines), contact_labels=labels,
        closure=closure[0], closure_measure=closure[1], limits=limits, data_bounds=bounds, ax=ax,
    )


def _frame_2d(ax: Any, everything: FloatArray) -> tuple[tuple[tuple[float, float], ...], tuple[FloatArray, FloatArray]]:
    """Limits hugging ``everything`` (a small margin), equal scales on both axes."""
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    span = max(float(np.max(hi - lo)), DISPLAY_TOLERANCES.extent)
    pad = 0.05 * span
    x0, x1 = float(lo[0] - pad), float(hi[0] + pad)
    y0, y1 = float(lo[1] - pad), float(hi[1] + pad)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    return ((x0, x1), (y0, y1)), (lo, hi)


# ------------------------------------------------------------------------------ spatial
def _hull_faces_3d(points: FloatArray) -> tuple[FloatArray, ...]:
    from scipy.spatial import ConvexHull, QhullError

    if len(points) < 4:
        return ()
    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):
        return ()
    return tuple(points[s] for s in hull.simplices)


def _plot_spatial(grasp: Grasp, motion: MotionResult | None, ax: Any, title: str,
                  closure: tuple[str | None, float | None]) -> PlotData:
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    ref = np.zeros(3) if grasp.reference_point is None else np.asarray(grasp.reference_point, float)
    pts = np.asarray(grasp.points, float)
    obj = grasp.object
    if obj is not None and getattr(obj, "dimension", 2) == 3:
        faces, kind = tuple(np.asarray(f, float) for f in obj.faces), "object"
    else:
        faces, kind = _hull_faces_3d(pts), "contact hull"
    com = None if grasp.gravity is None else np.asarray(grasp.gravity.center_of_mass, float)
    core = np.vstack([pts, ref[None, :], *faces] + ([] if com is None else [com[None, :]]))
    lo, hi = core.min(axis=0), core.max(axis=0)
    size = float(np.linalg.norm(hi - lo)) or 1.0
    centre = 0.5 * (lo + hi)
    arrow_length, normal_length = _ARROW * size, _NORMAL * size
    cloud: list[FloatArray] = [core]
    ax.computed_zorder = False  # the object's faces below the arrows and labels, whatever the view

    if faces:
        if kind == "object":
            coll = Poly3DCollection(list(faces), facecolor=_OBJECT_FACE, edgecolor="none", alpha=0.3, label="object")
            edges = np.asarray(obj.edges, float)
            if len(edges):
                lines = Line3DCollection(list(edges), colors="0.25", linewidths=0.9)
                lines.set_zorder(0)
                ax.add_collection3d(lines)
        else:
            coll = Poly3DCollection(list(faces), facecolor="0.85", edgecolor="0.7", linewidths=0.3, linestyles="--",
                                    alpha=0.15, label="contact hull (no object given)")
        coll.set_zorder(0)
        ax.add_collection3d(coll)
    label = "fingertips"
    tips = _fingertips(grasp)
    for _, centre_i, radius in tips:
        if radius > 0.0:
            u, v = np.meshgrid(np.linspace(0.0, 2.0 * np.pi, 16), np.linspace(0.0, np.pi, 9))
            ax.plot_surface(centre_i[0] + radius * np.cos(u) * np.sin(v), centre_i[1] + radius * np.sin(u) * np.sin(v),
                            centre_i[2] + radius * np.cos(v), color="0.6", alpha=0.6, linewidth=0, zorder=1,
                            label=label)
            label = None
            cloud.append(np.vstack([centre_i - radius, centre_i + radius]))

    load, load_point, load_label = _load(grasp, pts.mean(axis=0))
    bases, vectors, scaled, force_scale, load_vec = _force_arrows(grasp, motion, load, arrow_length, normal_length)
    unit = _unit_normals(grasp)
    normals = unit * normal_length
    ax.quiver(bases[:, 0], bases[:, 1], bases[:, 2], normals[:, 0], normals[:, 1], normals[:, 2],
              color=_NORMAL_COLOR, linewidth=0.8, arrow_length_ratio=0.25, label="inward normals")
    cloud.append(bases + normals)
    if scaled:
        ax.quiver(bases[:, 0], bases[:, 1], bases[:, 2], vectors[:, 0], vectors[:, 1], vectors[:, 2],
                  color=_FORCE_COLOR, linewidth=2.2, arrow_length_ratio=0.15, label="contact forces c_n")
        cloud.append(bases + vectors)
    ax.scatter(bases[:, 0], bases[:, 1], bases[:, 2], color="k", s=18, depthshade=False, label="contacts")
    labels = tuple(str(i) for i in range(grasp.n_c))
    for i, p in enumerate(bases):
        q = p - unit[i] * 0.05 * size
        ax.text(q[0], q[1], q[2], labels[i], fontsize=9, fontweight="bold", color="0.1", ha="center", va="center",
                zorder=10)
    if com is not None:
        ax.scatter([com[0]], [com[1]], [com[2]], color="white", edgecolors="k", s=50, depthshade=False,
                   label="centre of mass")
    if load_vec is not None and load_point is not None:
        ax.quiver([load_point[0]], [load_point[1]], [load_point[2]], [load_vec[0]], [load_vec[1]], [load_vec[2]],
                  color=_GRAVITY_COLOR, linewidth=2.2, arrow_length_ratio=0.15,
                  label=load_label if scaled else f"{load_label}, not to scale")
        cloud.append(np.vstack([load_point, load_point + load_vec]))
    drawn = load_vec if load_vec is not None and load_point is not None else None
    gravity_vector, external_vector = _load_notes(ax, grasp, load, drawn, load_label, scaled, force_scale)

    hand_v, hand_label = _hand_velocities(grasp)
    twist, kind_t = _drawn_twist(motion)
    lin = ang = axis_point = None
    color = _UNSTABLE_COLOR if kind_t in ("unstable_twist", "falling_acceleration") else _MOTION_COLOR
    what = {"object_velocity": "motion", "falling_acceleration": "fall",
            "unstable_twist": "fall (unstable twist)"}.get(kind_t or "", "motion")
    speeds = [] if hand_v is None else [float(np.max(np.linalg.norm(hand_v, axis=1)))]
    if twist is not None:
        lin, ang = twist[:3].copy(), twist[3:].copy()
        speeds.append(float(np.linalg.norm(lin)))
    top_speed = max(speeds, default=0.0)
    velocity_scale = arrow_length / top_speed if top_speed > 0.0 else None
    if twist is not None and lin is not None and ang is not None:
        vn, wn = float(np.linalg.norm(lin)), float(np.linalg.norm(ang))
        if vn > 0.0 and velocity_scale is not None:
            vec = lin * velocity_scale
            ax.quiver([ref[0]], [ref[1]], [ref[2]], [vec[0]], [vec[1]], [vec[2]], color=color, linewidth=2.5,
                      arrow_length_ratio=0.15, label=f"velocity of the reference point ({what})")
            cloud.append((ref + vec)[None, :])
        axis_point = screw_axis_point(twist, ref)
        if axis_point is not None and wn > 0.0:
            seg = _axis_segment(axis_point, ang / wn, centre, size)
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=color, ls="--", lw=1.8, label=f"screw axis ({what})")
            vec = ang / wn * arrow_length
            ax.quiver([seg[1, 0]], [seg[1, 1]], [seg[1, 2]], [vec[0]], [vec[1]], [vec[2]], color=color,
                      arrow_length_ratio=0.2, label="angular velocity (direction)")
            if np.linalg.norm(seg.mean(axis=0) - centre) <= 2.0 * size:
                cloud.append(seg)
        if vn == 0.0 and wn == 0.0:
            _note(ax, "at rest (zero twist)")
    if hand_v is not None and velocity_scale is not None:
        moving = np.linalg.norm(hand_v, axis=1) > 0.0
        hv = hand_v * velocity_scale
        ax.quiver(bases[moving, 0], bases[moving, 1], bases[moving, 2], hv[moving, 0], hv[moving, 1], hv[moving, 2],
                  color=_HAND_VELOCITY_COLOR, linewidth=1.8, arrow_length_ratio=0.2, label=hand_label)
        cloud.append(bases[moving] + hv[moving])

    free_points: list[FloatArray | None] = []
    if motion is not None and motion.status is MotionStatus.INDETERMINATE and motion.free_directions is not None:
        free = np.asarray(motion.free_directions, float)
        for k in range(free.shape[1]):
            col = free[:, k]
            p = screw_axis_point(col, ref)
            free_points.append(p)
            w = col[3:]
            if p is not None and np.linalg.norm(w) > 0.0:
                seg = _axis_segment(p, w / np.linalg.norm(w), centre, size)
                ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=_FREE_COLOR, ls=":", lw=1.8,
                        label=f"free direction {k}: screw axis")
            elif np.linalg.norm(col[:3]) > 0.0:
                vec = col[:3] / np.linalg.norm(col[:3]) * arrow_length
                ax.quiver([centre[0]], [centre[1]], [centre[2]], [vec[0]], [vec[1]], [vec[2]], color=_FREE_COLOR,
                          arrow_length_ratio=0.2, label=f"free direction {k}: translation")
                cloud.append((centre + vec)[None, :])

    limits, bounds = _frame_3d(ax, np.vstack(cloud))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(title, fontsize=10)
    _legend(ax, right=1.1)  # beyond the z axis's labels

    return PlotData(
        dimension=3, status=_status_of(motion), title=title, reference_point=ref,
        arrow_bases=bases, arrow_vectors=vectors, force_scaled=scaled, force_scale=force_scale,
        arrow_length=arrow_length, twist=twist, twist_kind=kind_t, free_axis_points=tuple(free_points),
        object_kind=kind if faces else None, object_faces=faces, center_of_mass=com,
        gravity_force=None if grasp.gravity is None else np.asarray(grasp.gravity.force, float),
        gravity_vector=gravity_vector, external_force=None if grasp.gravity is not None else load,
        external_force_point=None if grasp.gravity is not None else load_point, external_force_vector=external_vector,
        normal_vectors=normals, normal_length=normal_length,
        hand_velocity_vectors=None if hand_v is None or velocity_scale is None else hand_v * velocity_scale,
        velocity_scale=velocity_scale, fingertips=tips, contact_labels=labels, closure=closure[0],
        closure_measure=closure[1],
        limits=limits, data_bounds=bounds, linear_velocity=lin, angular_velocity=ang, axis_point=axis_point, ax=ax,
    )


def _axis_segment(point: FloatArray, u: FloatArray, centre: FloatArray, size: float) -> FloatArray:
    """A segment of the line through ``point`` along unit ``u``, centred on its point nearest ``centre``."""
    foot = point + u * float(u @ (centre - point))
    return np.vstack([foot - 0.5 * size * u, foot + 0.5 * size * u])


def _frame_3d(ax: Any, everything: FloatArray) -> tuple[tuple[tuple[float, float], ...], tuple[FloatArray, FloatArray]]:
    """Limits hugging ``everything``, with one scale on the three axes (the box's sides in
    proportion to the ranges; a flat range is widened to a quarter of the largest)."""
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    span = max(float(np.max(hi - lo)), DISPLAY_TOLERANCES.extent)
    ranges = np.maximum(hi - lo, 0.25 * span) + 0.1 * span
    mid = 0.5 * (lo + hi)
    limits = tuple((float(m - r / 2), float(m + r / 2)) for m, r in zip(mid, ranges, strict=True))
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_zlim(*limits[2])
    ax.set_box_aspect(tuple(float(r) for r in ranges), zoom=0.95)
    return limits, (lo, hi)


# ------------------------------------------------------------------------------ public
def plot_grasp(
    grasp: Grasp,
    motion: MotionResult | None = None,
    ax: Any = None,
    polygon: Any = None,
    pose: Any = None,
    title: str | None = None,
    analysis: Any = None,
    closure: bool = True,
) -> PlotData:
    """Draw ``grasp`` (and ``motion``, a :func:`~quasigrasp.predict_motion` result) on ``ax``.

    ``ax``: a matplotlib axes (3-D for spatial grasps); by default a new headless figure is
    made (``PlotData.ax.figure``). ``polygon``: a
    :class:`~quasigrasp.geometry.polygon.ConvexPolygon` in its body frame, drawn at ``pose``
    ``(x, y, theta)`` in the grasp's frame (as given when ``pose`` is None), instead of the
    grasp's own object; planar only. ``title``: prefix of the title, which always names the
    status. ``analysis``: a :func:`~quasigrasp.analyze` result, for the closure in the title
    (and the motion, when ``motion`` is None); without it the closure is computed, unless
    ``closure=False``. With no motion, none is drawn and the forces are unknown.
    A grasp in matrix form raises :class:`GraspInputError` (:data:`MATRIX_FORM_PROBLEM`).

    >>> from quasigrasp.reproduction.paper import figure_five
    >>> from quasigrasp import predict_motion
    >>> g = figure_five(0.0)
    >>> data = plot_grasp(g, predict_motion(g))
    >>> data.status, data.free_icrs[0].round(9).tolist(), data.closure
    ('indeterminate', [0.0, 1.0], 'force')
    """
    check_drawable(grasp)
    if motion is None and analysis is not None:
        motion = getattr(analysis, "motion", None)
    if motion is not None and not isinstance(motion, MotionResult):
        raise GraspInputError("motion", f"expected a quasigrasp.MotionResult, got {type(motion).__name__}")
    if pose is not None:
        pose = as_pose(pose)
    if grasp.dimension == 3 and polygon is not None:
        raise GraspInputError("polygon", "only planar grasps can be drawn with a polygon")
    if ax is None:
        ax = _new_axes(grasp.dimension)
    if grasp.dimension == 3 and getattr(ax, "name", "") != "3d":
        raise GraspInputError("ax", "a spatial grasp needs a 3-D axes (projection='3d')")
    status = _status_of(motion)
    found = _closure_of(grasp, analysis, closure)
    full_title = _title(title, status, *found)
    if grasp.dimension == 3:
        return _plot_spatial(grasp, motion, ax, full_title, found)
    return _plot_planar(grasp, motion, ax, polygon, pose, full_title, found)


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


def _fit_figure(fig: Any, data: PlotData, long_side: float = 5.5) -> None:
    """Size ``fig`` so that its axes box takes the drawing's aspect, about ``long_side`` inches
    on its long side (the legend and labels around it are kept by the tight crop on saving)."""
    ax = data.ax
    pos = ax.get_position(original=True)
    if data.dimension == 3:
        width = height = long_side
    else:
        (x0, x1), (y0, y1) = data.limits
        ratio = (y1 - y0) / (x1 - x0)
        if ratio < _FLAT:  # a flat picture, its legend below: wider
            width = 1.4 * long_side
            height = max(width * ratio, 1.0)
        else:
            width, height = (long_side, long_side * ratio) if ratio <= 1.0 else (long_side / ratio, long_side)
    fig.set_size_inches(width / pos.width, height / pos.height)


def save_grasp_plot(
    grasp: Grasp,
    path: str | Path,
    motion: MotionResult | None = None,
    polygon: Any = None,
    pose: Any = None,
    title: str | None = None,
    dpi: int = 120,
    figsize: tuple[float, float] | None = None,
    force: bool = False,
    analysis: Any = None,
    closure: bool = True,
) -> PlotData:
    """:func:`plot_grasp` on a new figure, written to ``path`` (PNG, SVG or PDF by suffix) in
    one piece (:func:`quasigrasp.atomic.write_atomic`); an existing file is replaced only with
    ``force``. ``figsize`` (inches) defaults to one whose axes take the drawing's aspect; the
    image is cropped to what is drawn (the legend outside the axes included)."""
    p = check_image_path(path)
    check_output_target(p, "path", force)
    check_drawable(grasp)
    ax = _new_axes(grasp.dimension, figsize or (8.4, 6.0))
    data = plot_grasp(grasp, motion, ax=ax, polygon=polygon, pose=pose, title=title, analysis=analysis,
                      closure=closure)
    fig = ax.figure
    if figsize is None:
        _fit_figure(fig, data)
    write_atomic(p, lambda target: fig.savefig(target, dpi=dpi, format=p.suffix.lower().lstrip("."),
                                                bbox_inches="tight", pad_inches=0.12), force)
    return data
