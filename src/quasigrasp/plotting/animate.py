"""A GIF of a quasi-static simulation run (:class:`~quasigrasp.simulation.result.SimulationResult`).

Each frame draws one step: the object polygon at ``step.object_pose`` with its centre of mass,
the trail of its reference point (the object frame's origin) so far, the hand (palm polygon,
finger links as thick lines at ``step.joint_angles``, fingertip disks), the numbered contacts
with their inward normals and their contact forces, and gravity ``m g`` at the centre of mass
on the same force scale (one scale for the whole run, so lengths compare across frames and an
equilibrium's arrows add up), the reference point's velocity (one velocity scale for the run)
and the instantaneous centre of rotation with its sense; the step, time and status are in the
title and the legend is outside the axes. Runs longer than ``max_frames`` steps are subsampled
evenly, always keeping the first and the last step.

A run that ends ``unstable`` (or ``lost``: no contact left) goes on for ``fall_frames`` more
frames showing how the object starts to fall, the hand held still: the first-order motion of
the last state (:func:`~quasigrasp.predict_motion`'s fall by Gauss's principle when the inertia
is known, else its ``unstable_twist``; a free fall along gravity when no contact is left),
integrated (:func:`~quasigrasp.hand.kinematics.integrate_twist`) until the object has moved
about half its size. Only a first-order picture, labelled as such.

The scene is duck-typed (see :func:`scene_parts`), so this module does not depend on the
simulator's scene class. Frames are 1000 x 800 pixels by default.

>>> _frame_indices(10, 4)
(0, 3, 6, 9)
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

if "matplotlib.pyplot" not in sys.modules:  # headless unless the caller chose a backend already
    matplotlib.use("Agg")

import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from numpy.typing import NDArray

from ..atomic import check_output_target, write_atomic
from ..geometry.polygon import transform_points
from ..tolerances import DISPLAY_TOLERANCES
from ..validation import GraspInputError
from .grasp_plot import _sense_arc

__all__ = ["AnimationData", "falling_twist", "scene_parts", "write_gif"]

FloatArray = NDArray[np.float64]

_FORCE_COLOR = "tab:blue"
_GRAVITY_COLOR = "tab:green"
_MOTION_COLOR = "tab:orange"
_FALL_COLOR = "tab:red"


@dataclass(frozen=True, eq=False)
class AnimationData:
    """What :func:`write_gif` drew: ``n_frames`` frames, the first ``n_frames - n_fall_frames``
    showing ``result.steps[i]`` for i in ``step_indices`` (positions in ``result.steps``), the
    rest the predicted fall (``fall_twist``, the twist of the object frame's origin in the world
    it follows; None without a fall). Per frame: the object's world vertices
    (``object_vertices``), its reference point (``trail``: the trail drawn up to frame k is
    ``trail[:k + 1]``) and the ICR drawn (``icrs``, None for none). ``force_scale`` (length per
    unit force, of the contact forces and of ``gravity_vector``, gravity ``m g`` as drawn; None
    when nothing gives a force), ``arrow_length`` the longest force arrow, ``velocity_scale``
    (length per unit speed of the reference point's velocity), the axes limits ``(xmin, xmax,
    ymin, ymax)`` and the frame size in pixels."""

    path: Path
    n_frames: int
    step_indices: tuple[int, ...]
    object_vertices: tuple[FloatArray, ...]
    force_scale: float | None
    arrow_length: float
    limits: tuple[float, float, float, float]
    n_fall_frames: int = 0
    fall_twist: FloatArray | None = None
    trail: FloatArray | None = None
    icrs: tuple[FloatArray | None, ...] = ()
    gravity_vector: FloatArray | None = None
    velocity_scale: float | None = None
    frame_size: tuple[int, int] = (0, 0)


# ------------------------------------------------------------------------------ the scene adapter
def scene_parts(scene: Any) -> tuple[Any, Any]:
    """``(polygon, hand)`` of a scene: the object's ConvexPolygon (body frame) and its hand.

    Accepted, in this order: ``scene.polygon``; ``scene.object`` when it is a polygon (has
    ``world_vertices``); ``scene.object.polygon``. The hand is ``scene.hand`` (a
    :class:`~quasigrasp.hand.chain.PlanarHand`), or None when the scene has none (then no hand
    is drawn). The palm of each frame is ``scene.palm_at(step.time)`` when the scene has that
    method (a moving palm, as :class:`quasigrasp.simulation.scene.Scene` does), else the fixed
    ``hand.palm``; see :func:`_palm_polygon`. Gravity is drawn when the scene has ``mass`` and
    ``gravity`` (the acceleration); the fall needs also ``hand_at``, ``joint_velocity`` and
    ``contact_tolerance`` (as a Scene has).

    >>> from types import SimpleNamespace
    >>> from quasigrasp.geometry.polygon import ConvexPolygon
    >>> square = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> scene_parts(SimpleNamespace(object=SimpleNamespace(polygon=square)))[0] is square
    True
    """
    if scene is None:
        raise GraspInputError("scene", "no scene given and the result carries none")
    polygon = getattr(scene, "polygon", None)
    if polygon is None:
        obj = getattr(scene, "object", None)
        polygon = obj if hasattr(obj, "world_vertices") else getattr(obj, "polygon", None)
    if polygon is None or not hasattr(polygon, "world_vertices"):
        raise GraspInputError("scene", "expected scene.polygon, scene.object or scene.object.polygon "
                              "(a quasigrasp.geometry.ConvexPolygon)")
    return polygon, getattr(scene, "hand", None)


def _weight(scene: Any) -> FloatArray | None:
    """``m g`` of the scene (None when it has no mass or gravity)."""
    mass, acc = getattr(scene, "mass", None), getattr(scene, "gravity", None)
    if mass is None or acc is None:
        return None
    try:
        w = float(mass) * np.asarray(acc, float).reshape(2)
    except (TypeError, ValueError):
        return None
    return w if np.all(np.isfinite(w)) else None


def falling_twist(result: Any, scene: Any) -> FloatArray | None:
    """The twist (of the object frame's origin, world) along which the run's last state starts
    to fall, for a run that ended ``unstable`` or ``lost``; None otherwise (or when the scene
    cannot say). The hand is held still: the grasp of the last state with zero joint velocity,
    solved by :func:`~quasigrasp.predict_motion` (its Gauss fall, else its unstable twist; an
    indeterminate state's free direction that lowers the centre of mass); no contact left: along
    gravity."""
    outcome = getattr(result, "outcome", None)
    steps = tuple(getattr(result, "steps", ()))
    weight = _weight(scene)
    if outcome not in ("unstable", "lost") or not steps or weight is None or not np.any(weight):
        return None
    last = steps[-1]
    polygon, _ = scene_parts(scene)
    if outcome == "lost" or len(np.asarray(last.contact_points).reshape(-1, 2)) == 0:
        return np.array([weight[0], weight[1], 0.0]) / float(np.linalg.norm(weight))
    hand_at = getattr(scene, "hand_at", None)
    tol = getattr(scene, "contact_tolerance", None)
    if not callable(hand_at) or tol is None:
        return None
    from ..grasp import Gravity
    from ..hand.contacts import find_contacts, grasp_from_contacts
    from ..motion import MotionStatus, predict_motion
    from ..simulation.simulate import resolve_ambiguous

    q = np.asarray(last.object_pose, float)
    hand = hand_at(float(last.time))
    theta = np.asarray(last.joint_angles, float)
    try:
        contacts = resolve_ambiguous(find_contacts(hand, theta, polygon, q, tol))
        if not contacts:
            return np.array([weight[0], weight[1], 0.0]) / float(np.linalg.norm(weight))
        com = transform_points(np.asarray(polygon.center_of_mass, float)[None, :], q)[0]
        gravity = Gravity(float(scene.mass), com, np.asarray(scene.gravity, float), getattr(scene, "inertia", None))
        grasp = grasp_from_contacts(polygon, q, contacts, hand, theta, None, gravity=gravity)
        m = predict_motion(grasp)
    except GraspInputError:
        return None
    direction = getattr(getattr(m, "falling_acceleration", None), "direction", None)
    if direction is not None and np.all(np.isfinite(direction)) and np.any(direction):
        return np.asarray(direction, float)
    if m.unstable_twist is not None and np.any(m.unstable_twist):
        return np.asarray(m.unstable_twist, float)
    if m.status is MotionStatus.INDETERMINATE and m.free_directions is not None:
        for k in range(np.asarray(m.free_directions).shape[1]):
            t = np.asarray(m.free_directions, float)[:, k]
            v_com = t[:2] + t[2] * np.array([-(com - q[:2])[1], (com - q[:2])[0]])
            rate = float(weight @ v_com)  # the power of gravity: positive lowers the potential energy
            if abs(rate) > DISPLAY_TOLERANCES.translation * float(np.linalg.norm(weight) * np.linalg.norm(t)):
                return t if rate > 0 else -t
    return None


# ------------------------------------------------------------------------------ helpers
def _frame_indices(n_steps: int, max_frames: int) -> tuple[int, ...]:
    """Evenly spread step positions, at most ``max_frames``, first and last included."""
    if n_steps <= max_frames:
        return tuple(range(n_steps))
    if max_frames == 1:
        return (n_steps - 1,)
    picks = np.unique(np.round(np.linspace(0, n_steps - 1, max_frames)).astype(int))
    return tuple(int(i) for i in picks)


def _fingers(hand: Any, theta: Any) -> list[tuple[FloatArray, float]]:
    """(joint positions incl. the fingertip, fingertip radius) for each finger."""
    if hand is None:
        return []
    out = []
    for i, finger in enumerate(hand.fingers):
        out.append((np.asarray(finger.joint_positions(hand.finger_theta(theta, i)), float),
                    float(finger.fingertip_radius)))
    return out


def _palm_polygon(scene: Any, hand: Any, time: float) -> FloatArray | None:
    """World vertices of the palm at ``time``: ``scene.palm_at(time)`` if the scene has it, else ``hand.palm``."""
    palm_at = getattr(scene, "palm_at", None)
    if callable(palm_at):
        palm = palm_at(time)
    else:
        palm = None if hand is None else getattr(hand, "palm", None)
    return None if palm is None else np.asarray(palm.world_shape().vertices, float)


def _unit_normals(step: Any) -> tuple[FloatArray, FloatArray]:
    pts = np.asarray(step.contact_points, float).reshape(-1, 2)
    nrm = np.asarray(step.contact_normals, float).reshape(-1, 2)
    lengths = np.linalg.norm(nrm, axis=1)
    ok = np.isfinite(lengths) & (lengths > 0.0)
    unit = np.where(ok[:, None], nrm / np.where(ok, lengths, 1.0)[:, None], 0.0)
    return pts, unit


def _arrows(step: Any, force_scale: float | None, arrow_length: float) -> tuple[FloatArray, FloatArray]:
    """(contact points, force arrows: c_n n on the run's scale; unit normals * arrow_length without forces)."""
    pts, unit = _unit_normals(step)
    if len(pts) == 0:
        return pts, pts
    forces = None if step.contact_forces is None else np.asarray(step.contact_forces, float)
    if forces is None or forces.shape != (len(pts),) or force_scale is None:
        return pts, unit * arrow_length
    return pts, unit * (force_scale * np.nan_to_num(forces))[:, None]


def _status(step: Any) -> str:
    status = getattr(step.status, "value", step.status)
    text = str(status).replace("_", " ")
    if getattr(step, "resolution", None):
        text += f" ({str(step.resolution).replace('_', ' ')})"
    return text


def _icr(twist: Any, origin: FloatArray, size: float) -> FloatArray | None:
    if twist is None:
        return None
    t = np.asarray(twist, float)
    if not np.all(np.isfinite(t)) or t[2] == 0.0 or abs(t[2]) * size <= DISPLAY_TOLERANCES.translation * float(
            np.linalg.norm(t[:2])):
        return None
    return origin + np.array([-t[1], t[0]]) / t[2]


def _fall_poses(pose: FloatArray, twist: FloatArray, body: FloatArray, n: int) -> list[FloatArray]:
    """``n`` poses along ``twist`` from ``pose`` until the object's farthest-moving vertex has moved
    about half the object's size (a rotation of at most a quarter turn)."""
    from ..hand.kinematics import integrate_twist

    world = transform_points(body, pose)
    size = float(np.linalg.norm(body.max(axis=0) - body.min(axis=0))) or 1.0
    rel = world - pose[:2]
    speeds = np.linalg.norm(twist[:2] + twist[2] * np.column_stack([-rel[:, 1], rel[:, 0]]), axis=1)
    top = float(np.max(speeds))
    if top == 0.0:
        return []
    duration = 0.5 * size / top
    if twist[2] != 0.0:
        duration = min(duration, 0.5 * math.pi / abs(float(twist[2])))
    return [integrate_twist(pose, twist, duration * (k + 1) / n) for k in range(n)]


# ------------------------------------------------------------------------------ public
def write_gif(
    result: Any,
    scene: Any = None,
    path: str | Path = "simulation.gif",
    fps: float = 10,
    max_frames: int = 200,
    dpi: int = 100,
    figsize: tuple[float, float] = (10.0, 8.0),
    force: bool = False,
    fall_frames: int = 10,
) -> AnimationData:
    """Animate ``result`` (a SimulationResult) of ``scene`` (default ``result.scene``) to a GIF.

    ``fps`` frames per second; at most ``max_frames`` frames of steps (subsampled evenly), and
    ``fall_frames`` frames of the predicted fall after a run that ended unstable or lost (0:
    none). Frames are ``figsize * dpi`` pixels (1000 x 800 by default).
    Bad arguments raise :class:`~quasigrasp.validation.GraspInputError` naming them. The file
    is written in one piece (:func:`quasigrasp.atomic.write_atomic`); an existing one is
    replaced only with ``force`` (the error names ``path``).
    """
    p = Path(path)
    if p.suffix.lower() != ".gif":
        raise GraspInputError("path", f"an animation is written as .gif, got {p.suffix or 'no suffix'!r}")
    check_output_target(p, "path", force)
    if isinstance(fps, bool) or not isinstance(fps, int | float) or not math.isfinite(fps) or fps <= 0:
        raise GraspInputError("fps", f"must be a positive number, got {fps!r}")
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 1:
        raise GraspInputError("max_frames", f"must be a positive integer, got {max_frames!r}")
    if isinstance(fall_frames, bool) or not isinstance(fall_frames, int) or fall_frames < 0:
        raise GraspInputError("fall_frames", f"must be an integer >= 0, got {fall_frames!r}")
    steps = tuple(getattr(result, "steps", ()))
    if not steps:
        raise GraspInputError("result", "has no steps to animate")
    if scene is None:
        scene = getattr(result, "scene", None)
    polygon, hand = scene_parts(scene)

    picks = _frame_indices(len(steps), max_frames)
    chosen = [steps[i] for i in picks]
    body = np.asarray(polygon.vertices, float)
    size = float(np.linalg.norm(body.max(axis=0) - body.min(axis=0))) or 1.0
    arrow_length = 0.3 * size
    weight = _weight(scene)
    com_body = getattr(polygon, "center_of_mass", None)

    # the fall after an unstable (or lost) run, the hand held still
    twist = falling_twist(result, scene) if fall_frames else None
    fall = [] if twist is None else _fall_poses(np.asarray(steps[-1].object_pose, float), twist, body, fall_frames)
    poses = [np.asarray(s.object_pose, float) for s in chosen] + fall
    n_steps_drawn = len(chosen)

    # one force scale (contacts and gravity) and one velocity scale for the run
    forces = [np.abs(np.asarray(s.contact_forces, float)) for s in chosen
              if s.contact_forces is not None and np.size(s.contact_forces)]
    biggest = max((float(np.nanmax(f)) for f in forces), default=0.0)
    if weight is not None:
        biggest = max(biggest, float(np.linalg.norm(weight)))
    force_scale = arrow_length / biggest if biggest > 0.0 else None
    gravity_vector = None if weight is None or not np.any(weight) else (
        weight * force_scale if force_scale is not None else weight / float(np.linalg.norm(weight)) * arrow_length)
    twists: list[FloatArray | None] = [None if s.object_velocity is None else np.asarray(s.object_velocity, float)
                                       for s in chosen]
    if fall:
        twists += [twist] * len(fall)
    speeds = [float(np.linalg.norm(t[:2])) for t in twists if t is not None and np.all(np.isfinite(t))]
    top_speed = max(speeds, default=0.0)
    velocity_scale = 0.5 * size / top_speed if top_speed > 0.0 else None

    vertices = tuple(np.asarray(polygon.world_vertices(q), float) for q in poses)
    trail = np.array([q[:2] for q in poses], float).reshape(-1, 2)
    times = [float(s.time) for s in chosen] + [float(steps[-1].time)] * len(fall)
    joint_angles = [s.joint_angles for s in chosen] + [steps[-1].joint_angles] * len(fall)
    palms = [_palm_polygon(scene, hand, t) for t in times]
    coms = [None if com_body is None else transform_points(np.asarray(com_body, float)[None, :], q)[0]
            for q in poses]
    icrs = tuple(_icr(t, q[:2], size) for t, q in zip(twists, poses, strict=True))

    cloud: list[FloatArray] = [*vertices, trail]
    for th in joint_angles:
        for joints, radius in _fingers(hand, th):
            cloud.append(np.vstack([joints, joints[-1:] + radius, joints[-1:] - radius]))
    for s in chosen:
        bases, vecs = _arrows(s, force_scale, arrow_length)
        if len(bases):
            cloud.append(np.vstack([bases, bases + vecs]))
    if gravity_vector is not None:
        cloud += [np.vstack([c, c + gravity_vector]) for c in coms if c is not None]
    core = np.vstack(cloud)
    lo, hi = core.min(axis=0), core.max(axis=0)
    reach = 0.5 * size  # a long palm is shown near the object only
    cloud += [np.clip(pv, lo - reach, hi + reach) for pv in palms if pv is not None]
    centre = 0.5 * (lo + hi)
    cloud += [c[None, :] for c in icrs if c is not None and float(np.linalg.norm(c - centre)) <= 1.5 * size]
    allpts = np.vstack(cloud)
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    left, right, bottom, top = 0.07, 0.7, 0.07, 0.92
    aspect = (top - bottom) * figsize[1] / ((right - left) * figsize[0])  # of the axes box
    span = np.maximum(hi - lo, DISPLAY_TOLERANCES.extent) * 1.1
    if span[1] < aspect * span[0]:
        span[1] = aspect * span[0]
    else:
        span[0] = span[1] / aspect
    mid = 0.5 * (lo + hi)
    limits = (mid[0] - span[0] / 2, mid[0] + span[0] / 2, mid[1] - span[1] / 2, mid[1] + span[1] / 2)

    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(left=left, right=right, bottom=bottom, top=top)
    ax = fig.add_subplot()

    def frame(k: int) -> None:
        ax.clear()
        falling = k >= n_steps_drawn
        s = chosen[min(k, n_steps_drawn - 1)]
        palm = palms[k]
        if palm is not None:
            ax.add_patch(Polygon(palm, closed=True, facecolor="0.55", edgecolor="0.2", zorder=1, label="palm"))
        ax.add_patch(Polygon(vertices[k], closed=True, facecolor="#f2d7a6", edgecolor="0.15", lw=1.5, zorder=2,
                             label="object"))
        ax.plot(trail[: k + 1, 0], trail[: k + 1, 1], "-", color="0.3", lw=1.2, zorder=3,
                label="trail of the reference point")
        ax.plot(trail[k, 0], trail[k, 1], "+", color="0.1", ms=10, mew=2, zorder=9, label="reference point")
        if coms[k] is not None:
            ax.plot(coms[k][0], coms[k][1], marker="o", mfc="white", mec="k", ms=7, ls="none", zorder=6,
                    label="centre of mass")
            if gravity_vector is not None:
                ax.quiver([coms[k][0]], [coms[k][1]], [gravity_vector[0]], [gravity_vector[1]], angles="xy",
                          scale_units="xy", scale=1.0, color=_GRAVITY_COLOR, width=0.006, zorder=7,
                          label="gravity m g" if force_scale is not None else "gravity (direction)")
        for j, (joints, radius) in enumerate(_fingers(hand, joint_angles[k])):
            ax.plot(joints[:, 0], joints[:, 1], color="0.3", lw=5, solid_capstyle="round", zorder=4,
                    label="fingers" if j == 0 else None)
            ax.plot(joints[:-1, 0], joints[:-1, 1], "o", color="0.1", ms=4, zorder=5)
            if radius > 0.0:
                ax.add_patch(Circle(tuple(joints[-1]), radius, facecolor="0.45", edgecolor="0.1", zorder=5))
            else:
                ax.plot(joints[-1, 0], joints[-1, 1], "o", color="0.1", ms=5, zorder=5)
        if not falling:
            bases, vecs = _arrows(s, force_scale, arrow_length)
            if len(bases):
                _, unit = _unit_normals(s)
                normals = unit * 0.12 * size
                ax.quiver(bases[:, 0], bases[:, 1], normals[:, 0], normals[:, 1], angles="xy", scale_units="xy",
                          scale=1.0, color="0.25", width=0.0025, zorder=6, label="inward normals")
                if s.contact_forces is not None and force_scale is not None:
                    ax.quiver(bases[:, 0], bases[:, 1], vecs[:, 0], vecs[:, 1], angles="xy", scale_units="xy",
                              scale=1.0, color=_FORCE_COLOR, width=0.006, alpha=0.85, zorder=7,
                              label="contact forces c_n")
                ax.plot(bases[:, 0], bases[:, 1], "ko", ms=4, zorder=8, label="contacts")
                for i, (b, u) in enumerate(zip(bases, unit, strict=True)):
                    ax.annotate(str(i), b, textcoords="offset points", xytext=tuple(-12.0 * u), ha="center",
                                va="center", fontsize=9, fontweight="bold", zorder=9)
        t = twists[k]
        color = _FALL_COLOR if falling or t is None else _MOTION_COLOR
        if t is not None and velocity_scale is not None and np.any(t[:2]):
            v = t[:2] * velocity_scale
            ax.quiver([trail[k, 0]], [trail[k, 1]], [v[0]], [v[1]], angles="xy", scale_units="xy", scale=1.0,
                      color=color, width=0.008, zorder=8,
                      label="falling velocity (first order)" if falling else "velocity of the reference point")
        icr = icrs[k]
        if icr is not None and t is not None:
            sense = "ccw" if t[2] > 0 else "cw"
            if limits[0] <= icr[0] <= limits[1] and limits[2] <= icr[1] <= limits[3]:
                ax.plot(icr[0], icr[1], marker="X", color=color, ms=11, mec="k", ls="none", zorder=9,
                        label=f"ICR ({icr[0]:.3g}, {icr[1]:.3g}), {sense}")
                _sense_arc(ax, icr, 0.06 * size, float(t[2]), color, zorder=8)
            else:
                ax.plot([], [], " ", label=f"ICR ({icr[0]:.3g}, {icr[1]:.3g}), {sense}: out of view")
        if force_scale is not None:
            ax.plot([], [], " ", label=f"force scale: 1 unit = {force_scale:.3g} long")
        if falling:
            title = (f"after step {steps[-1].index}: the fall, predicted to first order with the hand held still "
                     f"({k - n_steps_drawn + 1}/{len(fall)})")
        else:
            title = f"step {s.index}  t = {s.time:.3g}  {_status(s)}"
            if picks[k] == len(steps) - 1 and getattr(result, "outcome", None):
                title += f"  [{result.outcome}]"
        ax.set_title(title, fontsize=10)
        ax.set_xlim(limits[0], limits[1])
        ax.set_ylim(limits[2], limits[3])
        ax.set_aspect("equal", adjustable="box")
        ax.grid(True, alpha=0.2)
        ax.legend(loc="upper left", bbox_to_anchor=(1.03, 1.0), borderaxespad=0.0, fontsize=9, framealpha=0.9)

    def draw(target: str) -> None:
        writer = PillowWriter(fps=fps)
        with writer.saving(fig, target, dpi):
            for k in range(len(poses)):
                frame(k)
                writer.grab_frame()

    write_atomic(p, draw, force)

    return AnimationData(
        path=p, n_frames=len(poses), step_indices=picks, object_vertices=vertices,
        force_scale=force_scale, arrow_length=arrow_length,
        limits=(float(limits[0]), float(limits[1]), float(limits[2]), float(limits[3])),
        n_fall_frames=len(fall), fall_twist=twist, trail=trail, icrs=icrs, gravity_vector=gravity_vector,
        velocity_scale=velocity_scale, frame_size=(round(figsize[0] * dpi), round(figsize[1] * dpi)),
    )
