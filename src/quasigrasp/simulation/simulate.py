"""Quasi-static simulation of a convex polygon manipulated by a planar hand (Sections II, IV).

Each step, at time t with the object at pose q and the hand at theta(t):

1. find the contacts (:func:`~quasigrasp.hand.find_contacts`, the scene's contact tolerance);
   an ambiguous vertex-vertex contact gets the bisector of its cone of admissible normals;
2. build the grasp (:func:`~quasigrasp.hand.grasp_from_contacts`: W_n of eq 2, J_n theta_dot
   of eq 3 with theta_dot the trajectory's piecewise-constant joint velocity, gravity at the
   centre of mass with the polygon's rotational inertia) and solve the velocity formulation
   (13), (3') with :func:`~quasigrasp.predict_motion`;
3. stop on ``unstable`` (Theorem 4: the object falls) or ``infeasible`` (the hand would crush
   it); an ``indeterminate`` step (Theorem 5) uses the least-kinetic-energy optimal twist and
   is settled, when possible, by :func:`~quasigrasp.motion.second_order.resolve_indeterminate`;
   by default a ``higher_order_unstable`` verdict stops the run as ``unstable`` (the object
   leaves the equilibrium along a free direction, which a quasi-static model cannot follow);
4. advance: the joints to theta(t + dt) exactly, the object by its twist held for dt (a
   rotation about the instantaneous centre, :func:`integrate_twist`), then *project*: a few
   Gauss-Newton iterations move the pose so that every contact the LP calls ``maintained``
   has gap 0 again (the nonlinear geometry, not the linearisation, decides where the object
   is). If anything then penetrates by more than the tolerance, a contact is forming inside
   the step: the step is shortened by bisection until the new contact is within tolerance
   (it is then found at the next step). A projection that does not converge halves the step
   (at most ``SimulationTolerances.max_halvings`` times, 6).

Contacts break (the gap opens) and form (a feature comes within the tolerance) through the
geometry alone. The step never crosses a trajectory waypoint, so theta_dot is constant on it.

>>> from quasigrasp.files.scene_file import scene_from_dict
>>> box = {"vertices": [[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]], "mass": 1.0}
>>> tilted = {"object": box, "gravity": [-3.0, -9.0],
...           "hand": {"palm": {"segment": [[-3, 0], [3, 0]]}},
...           "trajectory": [{"time": 0, "joint_angles": []}, {"time": 1, "joint_angles": []}]}
>>> r = simulate(scene_from_dict(tilted))
>>> r.outcome, len(r.steps), r.steps[0].status.value
('unstable', 1, 'unstable')
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import rotation_2d
from ..grasp import Grasp, Gravity
from ..hand.chain import PlanarHand
from ..hand.contacts import HandContact, find_contacts, grasp_from_contacts
from ..hand.kinematics import GapFunction, gap_functions, integrate_twist, penetration_depth, project_pose
from ..motion import MotionResult, MotionStatus, predict_motion
from ..motion.second_order import ContactState, resolve_indeterminate
from ..tolerances import SIMULATION_TOLERANCES
from ..validation import GraspInputError, clip
from . import scene as scene_model
from .result import SimulationResult, SimulationStep
from .scene import Scene, check_step_size

__all__ = ["integrate_twist", "resolve_ambiguous", "simulate"]

FloatArray = NDArray[np.float64]

_SIM = SIMULATION_TOLERANCES  # the policy of the steps, bisections and projections
_EJECTION_FORCE_RATIO = 10.0  # a failed step under forces this many times the weight: a wedge ejects the object


def resolve_ambiguous(contacts: Sequence[HandContact]) -> list[HandContact] | None:
    """Give each ambiguous contact the bisector of its normal cone; None if a cone is empty."""
    out: list[HandContact] = []
    for c in contacts:
        if c.ambiguous or c.normal is None:
            cone = c.contact.normal_cone
            if cone is None or cone.shape[0] == 0:
                return None
            n = cone[0] + cone[-1]
            if float(np.linalg.norm(n)) < _SIM.zero_normal:
                return None
            c = HandContact(c.contact.resolved(n), c.finger, c.link, c.body)
        out.append(c)
    return out


def _body_name(c: HandContact) -> str:
    if c.body == "palm":
        return "palm"
    if c.body == "fingertip":
        return f"finger {c.finger} fingertip"
    return f"finger {c.finger} link {c.link}"


@dataclass
class _Analysis:
    contacts: list[HandContact]
    motion: MotionResult | None
    problem: str = ""
    outcome: str = ""
    grasp: Grasp | None = None


class _Simulator:
    def __init__(self, scene: Scene, higher_order_unstable: str) -> None:
        self.scene = scene
        self.polygon = scene.polygon
        self.tol = scene.contact_tolerance
        self.size = float(np.max(np.linalg.norm(scene.polygon.vertices, axis=1)))
        self.higher_order_unstable = higher_order_unstable
        self._n_active = 0
        self.ambiguous = 0  # vertex-vertex contacts given the bisector of their normal cone

    # ------------------------------------------------------------------ one state
    def gravity(self, q: FloatArray) -> Gravity:
        com = rotation_2d(float(q[2])) @ self.polygon.center_of_mass + q[:2]
        return Gravity(self.scene.mass, com, self.scene.gravity, inertia=self.scene.inertia)

    def analyse(self, t: float, q: FloatArray, theta: FloatArray, hand: PlanarHand) -> _Analysis:
        found = find_contacts(hand, theta, self.polygon, q, self.tol)
        if not found:
            return _Analysis([], None, "no contact is left: the object falls free", "lost")
        if any(c.penetrating for c in found):
            worst = min(c.contact.gap for c in found)
            return _Analysis(list(found), None, f"penetration {-worst:.3g} beyond the tolerance", "error")
        self.ambiguous += sum(1 for c in found if c.ambiguous or c.normal is None)
        contacts = resolve_ambiguous(found)
        if contacts is None:
            return _Analysis(list(found), None, "interlocked corners: a vertex-vertex contact has no normal", "error")
        grasp = grasp_from_contacts(self.polygon, q, contacts, hand, theta, self.scene.joint_velocity(t),
                                    gravity=self.gravity(q))
        return _Analysis(contacts, predict_motion(grasp), grasp=grasp)

    # ------------------------------------------------------------------ one step
    def _trial(self, t: float, q: FloatArray, twist: FloatArray, h: float, gaps: Sequence[GapFunction],
               unilateral: Sequence[GapFunction]) -> tuple[FloatArray, PlanarHand, FloatArray, float] | None:
        """Advance by ``h`` and project; (pose, hand, theta, penetration depth) or None."""
        t1 = t + h
        theta1 = self.scene.joint_angles(t1)
        hand1 = self.scene.hand_at(t1)
        predicted = integrate_twist(q, twist, h)
        target = _SIM.projection * self.tol
        q1, ok, _ = project_pose(predicted, gaps, hand1, theta1, self.size, target)
        if not ok and unilateral:  # over-determined: keep only the loaded contacts closed
            q1, ok, _ = project_pose(predicted, gaps[: self._n_active], hand1, theta1, self.size, target,
                                     unilateral=[*gaps[self._n_active:], *unilateral])
        if not ok:
            return None
        return q1, hand1, theta1, penetration_depth(self.polygon, q1, hand1, theta1)

    def _accept(self, t1: float, q1: FloatArray, hand1: PlanarHand, theta1: FloatArray) -> bool:
        found = find_contacts(hand1, theta1, self.polygon, q1, self.tol)
        return not any(c.penetrating for c in found)

    def advance(self, t: float, q: FloatArray, twist: FloatArray, analysis: _Analysis,
                hand: PlanarHand, theta: FloatArray, dt: float) -> tuple[float, FloatArray] | None:
        """(t1, q1) after one step of at most ``dt``, or None when projection keeps failing.

        Maintained contacts are closed to gap 0; if they cannot all be (over-determined by
        second-order effects), the loaded ones (positive c_n) are, and the others only kept
        from penetrating.
        """
        m = analysis.motion
        assert m is not None and m.contact_modes is not None
        active = set(m.active_contacts)
        kept = [i for i, mode in enumerate(m.contact_modes) if mode == "maintained"]
        order = [i for i in kept if i in active] + [i for i in kept if i not in active]
        self._n_active = sum(i in active for i in kept)
        gaps = gap_functions(self.polygon, q, [analysis.contacts[i] for i in order], hand, theta)
        unilateral: list[GapFunction] = []
        s = 1.0
        for _ in range(_SIM.max_halvings + 1):
            trial = self._trial(t, q, twist, s * dt, gaps, unilateral)
            if trial is None:
                s *= 0.5
                continue
            q1, hand1, theta1, depth = trial
            if depth <= self.tol:
                if self._accept(t + s * dt, q1, hand1, theta1):
                    return t + s * dt, q1
                depth = 2.0 * self.tol
            # a contact forms inside the step: shorten the step to the moment it closes
            lo, hi = 0.0, s
            best: tuple[float, FloatArray, PlanarHand, FloatArray] | None = None
            for _ in range(_SIM.max_bisections):
                mid = 0.5 * (lo + hi)
                trial = self._trial(t, q, twist, mid * dt, gaps, unilateral)
                if trial is None or trial[3] > self.tol:
                    hi = mid
                    continue
                lo = mid
                best = (t + mid * dt, trial[0], trial[1], trial[2])
                if trial[3] > 0.0 or hi - lo < _SIM.bisection_width:  # touching within the tolerance
                    break
            if best is not None and lo > _SIM.shortest_step and self._accept(*best):
                return best[0], best[1]
            if not unilateral:  # contacts that would penetrate are kept closed instead
                found = find_contacts(hand1, theta1, self.polygon, q1, self.tol)
                unilateral = gap_functions(self.polygon, q1, [c for c in found if c.contact.gap < 0.0], hand1, theta1)
                continue
            s *= 0.5
        return None

    # ------------------------------------------------------------------ the run
    def run(self, max_steps: int, progress: Callable[[float], None] | None = None) -> SimulationResult:
        scene = self.scene
        t = scene.start_time
        q = scene.object_pose.copy()
        steps: list[SimulationStep] = []
        indeterminate = resolved = 0
        outcome, message = "error", "step budget exhausted"
        for index in range(max_steps):
            theta = scene.joint_angles(t)
            hand = scene.hand_at(t)
            a = self.analyse(t, q, theta, hand)
            m = a.motion
            resolution = None
            stop: tuple[str, str] | None = None
            if m is None:
                status = MotionStatus.UNSTABLE if a.outcome == "lost" else MotionStatus.INFEASIBLE
                stop = (a.outcome, a.problem)
            elif m.status is MotionStatus.UNSTABLE:
                stop = ("unstable", f"t = {t:.6g}: {m.message}")
            elif m.status is MotionStatus.INFEASIBLE:
                stop = ("infeasible", f"t = {t:.6g}: {m.message}")
            elif m.status is MotionStatus.INDETERMINATE:
                indeterminate += 1
                state = ContactState(self.polygon, q, hand, theta, tuple(a.contacts), scene.mass, scene.gravity,
                                     scene.inertia)
                verdict = resolve_indeterminate(state, m)
                resolution = verdict.resolution
                if resolution != "unresolved":
                    resolved += 1
                if resolution == "higher_order_unstable" and self.higher_order_unstable == "stop":
                    stop = ("unstable", f"t = {t:.6g}: first-order indeterminate and higher-order unstable: "
                                        f"{verdict.message}")
            if m is not None:
                status = m.status
            steps.append(SimulationStep(
                index=index, time=t, object_pose=q.copy(), joint_angles=theta,
                contact_points=np.array([c.point for c in a.contacts]).reshape(-1, 2),
                contact_normals=np.array([c.normal if c.normal is not None else [np.nan, np.nan]
                                          for c in a.contacts]).reshape(-1, 2),
                status=status,
                object_velocity=None if m is None else m.object_velocity,
                contact_forces=None if m is None else m.contact_forces,
                contact_modes=None if m is None else m.contact_modes,
                contact_bodies=tuple(_body_name(c) for c in a.contacts),
                resolution=resolution,
                falling_acceleration=None if m is None else m.falling_acceleration,
                grasp=a.grasp,
            ))
            if stop is not None:
                outcome, message = stop
                break
            if t >= scene.end_time - _SIM.time * max(1.0, abs(scene.end_time)):
                outcome, message = "completed", f"end of the trajectory at t = {t:.6g}"
                break
            assert m is not None and m.object_velocity is not None
            dt = min(scene.step_size, scene.next_waypoint_time(t) - t, scene.end_time - t)
            # a fast-turning object (a wedge amplifies the hand's speed) turns at most a few
            # hundredths of a radian per step, so that the projection stays in its basin
            spin = abs(float(m.object_velocity[2]))
            if spin > 0.0:
                dt = min(dt, _SIM.max_turn / spin)
            stepped = self.advance(t, q, m.object_velocity, a, hand, theta, dt)
            if stepped is None:
                outcome, message = "error", f"t = {t:.6g}: the maintained contacts could not be kept closed"
                weight = self.scene.mass * float(np.linalg.norm(self.scene.gravity))
                if m.contact_forces is not None and weight > 0.0:
                    ratio = float(np.max(m.contact_forces)) / weight
                    if ratio > _EJECTION_FORCE_RATIO:
                        outcome = "ejected"
                        message = (f"t = {t:.6g}: the object is wedged out between the contacts (the largest contact "
                                   f"force is {ratio:.0f} times its weight and its speed grows without bound: "
                                   "dynamics take over)")
                break
            t, q = stepped
            if scene.end_time - t < _SIM.duration * max(1.0, scene.end_time - scene.start_time):
                t = scene.end_time
            if progress is not None:
                progress(t)
        return SimulationResult(tuple(steps), outcome, message, indeterminate, resolved, scene=scene,
                                ambiguous_contacts=self.ambiguous)


def simulate(
    scene: Scene,
    *,
    steps: int | None = None,
    max_steps: int | None = None,
    higher_order_unstable: str = "stop",
    progress: Callable[[float], None] | None = None,
) -> SimulationResult:
    """Simulate ``scene`` quasi-statically (module docstring); never raises on a physical outcome.

    ``steps`` overrides the scene's number of steps; ``max_steps`` bounds the number of
    (possibly shortened) steps, default ``20 * steps + 100``. ``higher_order_unstable``:
    ``"stop"`` (default; outcome ``unstable``) or ``"continue"`` (keep the least-kinetic-energy
    twist). ``progress``, if given, is called with the time reached after each step. The
    result's outcome is ``completed``, ``unstable``, ``infeasible``, ``lost`` or
    ``error``, with the reason in ``message``.
    """
    if not isinstance(scene, Scene):
        raise GraspInputError("scene", "expected a quasigrasp.simulation.Scene (see load_scene)")
    if higher_order_unstable not in ("stop", "continue"):
        raise GraspInputError("higher_order_unstable", f"expected stop or continue, got {higher_order_unstable!r}")
    if steps is not None:
        scene = scene.with_steps(steps)
    elif scene.n_steps > scene_model.MAX_STEPS:  # a Scene built in Python with a tiny step_size
        check_step_size(scene.step_size, scene.end_time - scene.start_time)
    budget = 20 * scene.n_steps + 100 if max_steps is None else max_steps
    if isinstance(budget, bool) or not isinstance(budget, int | np.integer) or budget < 1:
        raise GraspInputError("max_steps", f"must be an integer >= 1, got {clip(repr(budget))}")
    cap = 20 * scene_model.MAX_STEPS + 100
    if budget > cap:
        raise GraspInputError("max_steps", f"{budget} exceeds 20 * MAX_STEPS + 100 = {cap}")
    return _Simulator(scene, higher_order_unstable).run(budget, progress)


