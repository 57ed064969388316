"""The scene model: an object, gravity, a planar hand and a joint trajectory to simulate.

A :class:`Scene` is the input of :func:`quasigrasp.simulation.simulate`. Scene files (JSON,
``docs/scenes.md``) are read and written by :mod:`quasigrasp.files.scene_file`
(``load_scene``, ``save_scene``, ``scene_from_dict``, ``scene_to_dict``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon
from ..hand.chain import Palm, PlanarHand
from ..hand.kinematics import integrate_twist
from ..tolerances import DEFAULT_TOLERANCES, SIMULATION_TOLERANCES
from ..validation import GraspInputError, as_vector, clip

__all__ = ["DEFAULT_SCENE_TOLERANCE", "MAX_STEPS", "Scene", "check_steps", "polygon_inertia"]

FloatArray = NDArray[np.float64]

#: Default contact tolerance of scenes (a length): gaps up to this count as contact
#: (:attr:`quasigrasp.tolerances.SimulationTolerances.contact`).
DEFAULT_SCENE_TOLERANCE = SIMULATION_TOLERANCES.contact

#: The most steps a scene may ask for (``steps``, or the trajectory's duration over ``step_size``):
#: each step is an analysis, so a run is bounded in time; a module attribute, read at each check.
MAX_STEPS = 100_000


def check_steps(steps: Any, field: str = "steps") -> int:
    """``steps`` as an integer in [1, :data:`MAX_STEPS`], else ``GraspInputError(field, ...)``."""
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise GraspInputError(field, f"must be an integer >= 1, got {clip(repr(steps))}")
    if steps > MAX_STEPS:
        raise GraspInputError(field, f"{steps} steps exceed MAX_STEPS = {MAX_STEPS} "
                                     "(quasigrasp.simulation.scene.MAX_STEPS)")
    return int(steps)


def check_step_size(step: float, duration: float, field: str = "step_size") -> float:
    """A step size that makes at most :data:`MAX_STEPS` steps over ``duration``."""
    if duration / step > MAX_STEPS * (1.0 + DEFAULT_TOLERANCES.roundoff):  # roundoff of duration / step
        raise GraspInputError(field, f"{step:.3g} makes {duration / step:.3g} steps over the trajectory's "
                                     f"{duration:.6g} s, more than MAX_STEPS = {MAX_STEPS}")
    return step


def polygon_inertia(polygon: ConvexPolygon, mass: float, about: Any = None) -> float:
    """Rotational inertia of a uniform-density polygon of ``mass`` about ``about`` (body frame).

    ``J_O = rho/12 sum_i (p_i x p_{i+1}) (x_i^2 + x_i x_{i+1} + x_{i+1}^2 + y_i^2 + y_i y_{i+1}
    + y_{i+1}^2)`` about the body origin, ``rho = m / A``, moved to the centroid and then to
    ``about`` (default: the polygon's centre of mass) by the parallel-axis theorem.

    >>> sq = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> round(polygon_inertia(sq, 6.0), 12)       # m (a^2 + b^2) / 12
    1.0
    """
    v = polygon.vertices
    w = np.roll(v, -1, axis=0)
    cr = v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]
    terms = v[:, 0] ** 2 + v[:, 0] * w[:, 0] + w[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 1] * w[:, 1] + w[:, 1] ** 2
    rho = mass / polygon.area
    j_origin = rho / 12.0 * float(np.sum(cr * terms))
    c = polygon.centroid
    j_centroid = j_origin - mass * float(c @ c)
    point = polygon.center_of_mass if about is None else as_vector(about, "about", length=2)
    assert point is not None
    return j_centroid + mass * float((point - c) @ (point - c))


@dataclass(frozen=True, eq=False)
class Scene:
    """A validated scene (see the module docstring for the file form).

    ``waypoint_times`` (strictly increasing) and ``waypoint_angles`` (one row per waypoint)
    define theta(t) by linear interpolation, so theta_dot is piecewise constant.
    ``palm_spec`` keeps how the palm was given (for
    :func:`quasigrasp.files.scene_file.scene_to_dict`).
    """

    polygon: ConvexPolygon
    mass: float
    inertia: float
    object_pose: FloatArray
    gravity: FloatArray
    hand: PlanarHand
    waypoint_times: FloatArray
    waypoint_angles: FloatArray
    step_size: float
    contact_tolerance: float = DEFAULT_SCENE_TOLERANCE
    name: str = ""
    palm_spec: dict[str, Any] | None = None
    inertia_given: bool = False

    @property
    def start_time(self) -> float:
        return float(self.waypoint_times[0])

    @property
    def end_time(self) -> float:
        return float(self.waypoint_times[-1])

    @property
    def n_steps(self) -> int:
        """Nominal number of steps: duration / step size (rounded up)."""
        return max(1, math.ceil((self.end_time - self.start_time) / self.step_size - SIMULATION_TOLERANCES.duration))

    def joint_angles(self, t: float) -> FloatArray:
        """theta(t), linear between waypoints, held constant outside them."""
        times, angles = self.waypoint_times, self.waypoint_angles
        if angles.shape[1] == 0:
            return np.zeros(0)
        return np.array([np.interp(t, times, angles[:, j]) for j in range(angles.shape[1])])

    def joint_velocity(self, t: float) -> FloatArray:
        """theta_dot on the trajectory segment that starts at or before ``t`` (right derivative)."""
        times, angles = self.waypoint_times, self.waypoint_angles
        k = int(np.searchsorted(times, t + SIMULATION_TOLERANCES.time, side="right")) - 1
        k = min(max(k, 0), len(times) - 2)
        return (angles[k + 1] - angles[k]) / (times[k + 1] - times[k])

    def next_waypoint_time(self, t: float) -> float:
        """The first waypoint time strictly after ``t`` (or the end time)."""
        later = self.waypoint_times[self.waypoint_times > t + SIMULATION_TOLERANCES.time]
        return float(later[0]) if later.size else self.end_time

    def palm_at(self, t: float) -> Palm | None:
        """The palm at time ``t``: its pose advanced by its constant twist (exactly)."""
        palm = self.hand.palm
        if palm is None or not np.any(palm.twist):
            return palm
        pose = integrate_twist(palm.pose, palm.twist, t - self.start_time)
        return Palm(palm.shape, pose, palm.twist)

    def hand_at(self, t: float) -> PlanarHand:
        """The hand at time ``t`` (the palm moves; fingers are placed by their joint angles)."""
        palm = self.palm_at(t)
        if palm is self.hand.palm:
            return self.hand
        return PlanarHand(palm, self.hand.fingers)

    def with_steps(self, steps: int) -> Scene:
        """The same scene with ``steps`` steps over the trajectory."""
        steps = check_steps(steps)
        from dataclasses import replace

        return replace(self, step_size=(self.end_time - self.start_time) / steps)
