"""A GIF of a quasi-static simulation run (:class:`~quasigrasp.simulation.result.SimulationResult`).

Each frame draws one step: the object polygon at ``step.object_pose``, the hand (palm
polygon, finger links as thick lines at ``step.joint_angles``, fingertip disks), the contacts
with their inward normals scaled by the contact forces (one scale for the whole run, so
lengths compare across frames; all the same length where a step has no forces), and the step,
time and status in the title. Runs longer than ``max_frames`` steps are subsampled evenly,
always keeping the first and the last step.

The scene is duck-typed (see :func:`scene_parts`), so this module does not depend on the
simulator's scene class.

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
from ..validation import GraspInputError

__all__ = ["AnimationData", "scene_parts", "write_gif"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class AnimationData:
    """What :func:`write_gif` drew: ``n_frames`` frames showing ``result.steps[i]`` for i in
    ``step_indices`` (positions in ``result.steps``), the object's world vertices per frame,
    the force arrow scale (length per unit intensity, None when no step has forces), the
    arrow length of unit normals, and the axes limits ``(xmin, xmax, ymin, ymax)``."""

    path: Path
    n_frames: int
    step_indices: tuple[int, ...]
    object_vertices: tuple[FloatArray, ...]
    force_scale: float | None
    arrow_length: float
    limits: tuple[float, float, float, float]


# ------------------------------------------------------------------------------ the scene adapter
def scene_parts(scene: Any) -> tuple[Any, Any]:
    """``(polygon, hand)`` of a scene: the object's ConvexPolygon (body frame) and its hand.

    Accepted, in this order: ``scene.polygon``; ``scene.object`` when it is a polygon (has
    ``world_vertices``); ``scene.object.polygon``. The hand is ``scene.hand`` (a
    :class:`~quasigrasp.hand.chain.PlanarHand`), or None when the scene has none (then no hand
    is drawn). The palm of each frame is ``scene.palm_at(step.time)`` when the scene has that
    method (a moving palm, as :class:`quasigrasp.simulation.scene.Scene` does), else the fixed
    ``hand.palm``; see :func:`_palm_polygon`.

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


def _arrows(step: Any, force_scale: float | None, arrow_length: float) -> tuple[FloatArray, FloatArray]:
    pts = np.asarray(step.contact_points, float).reshape(-1, 2)
    if len(pts) == 0:
        return pts, pts
    nrm = np.asarray(step.contact_normals, float).reshape(-1, 2)
    lengths = np.linalg.norm(nrm, axis=1)
    nrm = nrm / np.where(lengths > 0.0, lengths, 1.0)[:, None]
    forces = None if step.contact_forces is None else np.asarray(step.contact_forces, float)
    if forces is None or forces.shape != (len(pts),) or force_scale is None:
        return pts, nrm * arrow_length
    return pts, nrm * (force_scale * np.nan_to_num(forces))[:, None]


def _status(step: Any) -> str:
    status = getattr(step.status, "value", step.status)
    text = str(status).replace("_", " ")
    if getattr(step, "resolution", None):
        text += f" ({str(step.resolution).replace('_', ' ')})"
    return text


# ------------------------------------------------------------------------------ public
def write_gif(
    result: Any,
    scene: Any = None,
    path: str | Path = "simulation.gif",
    fps: float = 10,
    max_frames: int = 200,
    dpi: int = 80,
    figsize: tuple[float, float] = (5.0, 5.0),
    force: bool = False,
) -> AnimationData:
    """Animate ``result`` (a SimulationResult) of ``scene`` (default ``result.scene``) to a GIF.

    ``fps`` frames per second; at most ``max_frames`` frames (steps subsampled evenly).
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
    forces = [np.abs(np.asarray(s.contact_forces, float)) for s in chosen
              if s.contact_forces is not None and np.size(s.contact_forces)]
    biggest = max((float(np.nanmax(f)) for f in forces), default=0.0)
    force_scale = arrow_length / biggest if biggest > 0.0 else None

    vertices = tuple(np.asarray(polygon.world_vertices(s.object_pose), float) for s in chosen)
    palms = [_palm_polygon(scene, hand, float(s.time)) for s in chosen]
    cloud: list[FloatArray] = list(vertices) + [pv for pv in palms if pv is not None]
    for s in chosen:
        for joints, radius in _fingers(hand, s.joint_angles):
            cloud.append(np.vstack([joints, joints[-1:] + radius, joints[-1:] - radius]))
        bases, vecs = _arrows(s, force_scale, arrow_length)
        if len(bases):
            cloud.append(np.vstack([bases, bases + vecs]))
    allpts = np.vstack(cloud)
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    half = 0.5 * float(np.max(hi - lo)) * 1.1 or 1.0
    mid = 0.5 * (lo + hi)
    limits = (mid[0] - half, mid[0] + half, mid[1] - half, mid[1] + half)

    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()

    def draw(target: str) -> None:
        writer = PillowWriter(fps=fps)
        with writer.saving(fig, target, dpi):
            for k, (i, s) in enumerate(zip(picks, chosen, strict=True)):
                ax.clear()
                palm = palms[k]
                if palm is not None:
                    ax.add_patch(Polygon(palm, closed=True, facecolor="0.55", edgecolor="0.2", zorder=1))
                ax.add_patch(Polygon(vertices[k], closed=True, facecolor="#f2d7a6", edgecolor="0.15", lw=1.5,
                                     zorder=2))
                com = getattr(polygon, "center_of_mass", None)
                if com is not None:
                    c = transform_points(np.asarray(com, float)[None, :], s.object_pose)[0]
                    ax.plot(c[0], c[1], marker="o", mfc="white", mec="k", ms=6, zorder=3)
                for joints, radius in _fingers(hand, s.joint_angles):
                    ax.plot(joints[:, 0], joints[:, 1], color="0.3", lw=5, solid_capstyle="round", zorder=4)
                    ax.plot(joints[:-1, 0], joints[:-1, 1], "o", color="0.1", ms=4, zorder=5)
                    if radius > 0.0:
                        ax.add_patch(Circle(joints[-1], radius, facecolor="0.45", edgecolor="0.1", zorder=5))
                    else:
                        ax.plot(joints[-1, 0], joints[-1, 1], "o", color="0.1", ms=5, zorder=5)
                bases, vecs = _arrows(s, force_scale, arrow_length)
                if len(bases):
                    ax.plot(bases[:, 0], bases[:, 1], "ko", ms=3, zorder=6)
                    ax.quiver(bases[:, 0], bases[:, 1], vecs[:, 0], vecs[:, 1], angles="xy", scale_units="xy",
                              scale=1.0, color="tab:blue", width=0.006, zorder=7)
                title = f"step {s.index}  t = {s.time:.3g}  {_status(s)}"
                if i == len(steps) - 1 and getattr(result, "outcome", None):
                    title += f"  [{result.outcome}]"
                ax.set_title(title, fontsize=9)
                ax.set_xlim(limits[0], limits[1])
                ax.set_ylim(limits[2], limits[3])
                ax.set_aspect("equal", adjustable="box")
                ax.grid(True, alpha=0.2)
                writer.grab_frame()

    write_atomic(p, draw, force)

    return AnimationData(
        path=p, n_frames=len(picks), step_indices=picks, object_vertices=vertices,
        force_scale=force_scale, arrow_length=arrow_length,
        limits=(float(limits[0]), float(limits[1]), float(limits[2]), float(limits[3])),
    )
