"""The paper's simulation study (Section IV-B): manipulate many random convex polygons and
count how often the grasps met have first-order indeterminate velocity (Theorem 5).

The paper: "Grasps with statically indeterminate velocity have arisen approximately 5% of
the time during our simulations of the manipulation of random convex polygons [28], but
their appearance clearly depends on the joint trajectories." Reference [28] (the draw, the
hand, the trajectories) is not reproduced in the paper, so this study uses its own draw,
stated exactly (:func:`random_scene`):

* **object**: ``n ~ U{4..8}`` vertices, :func:`~quasigrasp.geometry.random_convex_polygon`
  with radius 1 and jitter 0.3 (angles uniform, radii ``1 - 0.3 U``), mass 1, uniform
  density (centre of mass at the centroid, inertia from :func:`polygon_inertia`);
* **gravity**: ``9.81`` tilted from the palm's inward normal by ``alpha ~ U(-0.25, 0.25)``
  rad (the same as tilting the palm by ``-alpha``);
* **placement**: the polygon rests on the palm (the segment ``(-6, 0)-(6, 0)``, thickness
  0.2) on an edge drawn uniformly among those on which it stands (the centre of mass
  projects, along the palm normal, inside the edge), centred at x = 0;
* **hand**: the palm and two two-link fingers (links 2.2 and 2.2, round tips of radius 0.15)
  with bases at ``(-3, 2.5)`` (pointing right) and ``(3, 2.5)`` (pointing left), elbows up;
* **grasp**: each fingertip starts 2.5 to the side of the object at a height drawn
  ``U(0.2, 0.8)`` times the object's height and closes horizontally (inverse kinematics)
  until its disk touches the object (bisection to within a tenth of the contact tolerance);
* **trajectory**: 4 waypoints at t = 0, 1, 2, 3: from the grasp, each fingertip target moves
  by ``(U(-0.3, 0.3), U(-0.2, 0.2))`` per segment, converted to joint angles by inverse
  kinematics; joint angles are linear in between (random smooth joint motions: squeezing,
  pushing, releasing, all appear);
* ``n_steps`` steps over the 3 time units; contact tolerance 1e-6.

A draw whose grasp is not clean (a finger cannot reach, a link hits the object, a finger
misses it) is redrawn. Every analysed step is one grasp met; the fraction reported is the
number of first-order indeterminate steps over the number of steps analysed.

>>> r = run_study(n_objects=2, n_steps=4, seed=3)
>>> sum(r.outcome_counts.values()), sum(r.status_counts.values()) == r.total_steps
(2, True)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon, random_convex_polygon, rotation_2d
from ..hand.chain import Finger, Palm, PlanarHand
from ..hand.contacts import find_contacts
from ..hand.kinematics import signed_distance
from ..results import Record
from ..simulation.scene import Scene, polygon_inertia
from ..simulation.simulate import simulate
from ..tolerances import SIMULATION_TOLERANCES
from ..validation import GraspInputError

__all__ = ["PAPER_INDETERMINATE_FRACTION", "StudyResult", "random_scene", "run_study", "study_summary"]

FloatArray = NDArray[np.float64]

#: "approximately 5% of the time" (Section IV-B).
PAPER_INDETERMINATE_FRACTION = 0.05

_LINKS = (2.2, 2.2)
_TIP_RADIUS = 0.15
_BASES = ((-3.0, 2.5, 0.0), (3.0, 2.5, math.pi))
_ELBOW = (-1.0, 1.0)  # sign of the elbow joint: elbows up for both fingers
_TOL = SIMULATION_TOLERANCES.contact  # the scenes' contact tolerance

DRAW = (
    "n ~ U{4..8} vertices, random_convex_polygon(radius 1, jitter 0.3), mass 1, uniform density; "
    "gravity 9.81 tilted by U(-0.25, 0.25) rad from the palm normal; resting on a random stable edge "
    "on a level palm; palm + 2 two-link fingers (2.2 + 2.2, tip radius 0.15) closed horizontally at a "
    "random height until contact; fingertip targets random-walk by (U(-0.3, 0.3), U(-0.2, 0.2)) per "
    "segment, 3 segments, joint angles linear in between"
)


def _ik(finger: Finger, target: FloatArray, elbow: float) -> FloatArray | None:
    """Joint angles putting the fingertip of a two-link finger at ``target`` (None if unreachable)."""
    l1, l2 = finger.link_lengths
    rel = rotation_2d(-float(finger.base_pose[2])) @ (np.asarray(target) - finger.base_pose[:2])
    d = (rel @ rel - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if not -0.999 <= d <= 0.999:
        return None
    b = elbow * math.acos(d)
    a = math.atan2(rel[1], rel[0]) - math.atan2(l2 * math.sin(b), l1 + l2 * math.cos(b))
    return np.array([a, b])


def _place(polygon: ConvexPolygon, rng: np.random.Generator) -> FloatArray | None:
    """A pose resting on a random stable edge on the line y = 0 (COM at x = 0)."""
    v, nrm = polygon.vertices, polygon.normals
    com = polygon.center_of_mass
    assert com is not None
    stable = []
    for i in range(polygon.n_vertices):
        s, e = v[i], v[(i + 1) % polygon.n_vertices]
        u = (e - s) / np.linalg.norm(e - s)
        t = float((com - s) @ u)
        if 0.05 * np.linalg.norm(e - s) < t < 0.95 * np.linalg.norm(e - s):
            stable.append(i)
    if not stable:
        return None
    i = int(rng.choice(stable))
    angle = math.atan2(-1.0, 0.0) - math.atan2(nrm[i][1], nrm[i][0])  # outward normal -> (0, -1)
    r = rotation_2d(angle)
    world = v @ r.T
    shift = np.array([-(r @ com)[0], -float(world[:, 1].min())])
    return np.array([shift[0], shift[1], angle])


def _close(finger: Finger, elbow: float, world: ConvexPolygon, height: float, side: float) -> FloatArray | None:
    """Fingertip target at ``height`` touching the object, approached from ``side`` (-1 left, +1 right)."""
    v, nrm = world.vertices, world.normals

    def gap(x: float) -> float:
        return signed_distance(v, nrm, np.array([x, height])) - _TIP_RADIUS

    far = float(v[:, 0].min() - 2.5) if side < 0 else float(v[:, 0].max() + 2.5)
    near = float(world.center_of_mass[0])  # type: ignore[index]
    if gap(near) > 0.0:
        return None
    lo, hi = far, near  # gap(lo) > 0 >= gap(hi)
    for _ in range(SIMULATION_TOLERANCES.closing_iterations):
        mid = 0.5 * (lo + hi)
        if gap(mid) > 0.0:
            lo = mid
        else:
            hi = mid
        if 0.0 <= gap(lo) <= SIMULATION_TOLERANCES.closing * _TOL:
            break
    return np.array([lo, height])


def random_scene(rng: np.random.Generator, n_steps: int = 30, max_draws: int = 50, max_tilt: float = 0.25) -> Scene:
    """One draw of the study (module docstring): a polygon grasped on the palm and a random
    smooth joint trajectory; gravity tilted by ``U(-max_tilt, max_tilt)`` (0: a level palm)."""
    for _ in range(max_draws):
        polygon = random_convex_polygon(rng, int(rng.integers(4, 9)), radius=1.0, jitter=0.3)
        pose = _place(polygon, rng)
        if pose is None:
            continue
        alpha = float(rng.uniform(-max_tilt, max_tilt))
        gravity = 9.81 * np.array([math.sin(alpha), -math.cos(alpha)])
        world = polygon.transformed(pose)
        top = float(world.vertices[:, 1].max())
        fingers = tuple(Finger(b, _LINKS, _TIP_RADIUS) for b in _BASES)
        targets = []
        for side in (-1.0, 1.0):
            tip = _close(fingers[0 if side < 0 else 1], 0.0, world, float(rng.uniform(0.2, 0.8)) * top, side)
            targets.append(tip)
        if any(t is None for t in targets):
            continue
        waypoints: list[FloatArray] = []
        current = [np.asarray(t) for t in targets]
        ok = True
        for k in range(4):
            if k:
                current = [c + np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2)]) for c in current]
            angles = [_ik(f, c, e) for f, c, e in zip(fingers, current, _ELBOW, strict=True)]
            if any(a is None for a in angles):
                ok = False
                break
            waypoints.append(np.concatenate(angles))  # type: ignore[arg-type]
        if not ok:
            continue
        hand = PlanarHand(Palm.from_segment([-6.0, 0.0], [6.0, 0.0], thickness=0.2), fingers)
        contacts = find_contacts(hand, waypoints[0], polygon, pose, _TOL)
        bodies = sorted(c.body for c in contacts)
        if any(c.penetrating for c in contacts) or bodies.count("fingertip") != 2 or "link" in bodies:
            continue
        times = np.arange(4, dtype=float)
        return Scene(polygon, 1.0, polygon_inertia(polygon, 1.0), pose, gravity, hand, times,
                     np.array(waypoints), 3.0 / n_steps, _TOL, "random study scene")
    raise GraspInputError("random_scene", f"no clean grasp in {max_draws} draws")


@dataclass(frozen=True)
class StudyResult(Record):
    """Counts over all runs of :func:`run_study` (a :class:`~quasigrasp.results.Record`: its
    ``to_dict``, what ``quasigrasp study --json`` prints, has one key per field).

    ``total_steps``: grasps met (steps analysed); ``status_counts`` their motion statuses;
    ``outcome_counts`` how the runs ended; ``indeterminate_steps`` (first-order
    indeterminate, Theorem 5) of which ``resolution_counts`` says how the second-order check
    settled them; ``indeterminate_few_contacts``: indeterminate steps with fewer than n_q = 3
    contacts (Corollary 5.1); ``runs_with_indeterminate``: runs that met at least one;
    ``fraction_indeterminate``: ``indeterminate_steps / total_steps`` (0 without steps), beside
    the paper's ``paper_fraction`` (:data:`PAPER_INDETERMINATE_FRACTION`).
    """

    n_objects: int
    n_steps: int
    seed: int
    draw: str
    max_tilt: float
    total_steps: int
    status_counts: dict[str, int]
    outcome_counts: dict[str, int]
    indeterminate_steps: int
    resolved_steps: int
    resolution_counts: dict[str, int]
    indeterminate_few_contacts: int
    runs_with_indeterminate: int
    elapsed_seconds: float = field(default=0.0, compare=False)
    fraction_indeterminate: float = field(init=False)
    paper_fraction: float = field(init=False, default=PAPER_INDETERMINATE_FRACTION)

    def __post_init__(self) -> None:
        fraction = self.indeterminate_steps / self.total_steps if self.total_steps else 0.0
        object.__setattr__(self, "fraction_indeterminate", fraction)


def run_study(n_objects: int = 100, n_steps: int = 30, seed: int = 0, max_tilt: float = 0.25,
              progress: Callable[[int], None] | None = None) -> StudyResult:
    """Simulate ``n_objects`` random scenes (:func:`random_scene`) of ``n_steps`` steps each;
    ``max_tilt`` bounds the tilt of gravity from the palm normal (0: a level palm, as in Fig. 4).
    ``progress``, if given, is called with the number of scenes done after each one."""
    if isinstance(max_tilt, bool) or not isinstance(max_tilt, int | float) or not 0.0 <= max_tilt <= 1.0:
        raise GraspInputError("max_tilt", f"must be a number in [0, 1] (radians), got {max_tilt!r}")
    for name, value, low in (("n_objects", n_objects, 1), ("n_steps", n_steps, 1), ("seed", seed, 0)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
            raise GraspInputError(name, f"must be an integer >= {low}, got {value!r}")
    start = time.perf_counter()
    rng = np.random.default_rng(int(seed))
    status: dict[str, int] = {}
    outcomes: dict[str, int] = {}
    resolutions: dict[str, int] = {}
    total = indeterminate = resolved = few = runs_ind = 0
    for done in range(1, int(n_objects) + 1):
        scene = random_scene(rng, int(n_steps), max_tilt=float(max_tilt))
        result = simulate(scene)
        outcomes[result.outcome] = outcomes.get(result.outcome, 0) + 1
        for key, count in result.status_counts().items():
            status[key] = status.get(key, 0) + count
        total += len(result.steps)
        indeterminate += result.indeterminate_steps
        resolved += result.resolved_steps
        runs_ind += result.indeterminate_steps > 0
        for s in result.steps:
            if s.resolution is not None:
                resolutions[s.resolution] = resolutions.get(s.resolution, 0) + 1
                few += len(s.contact_bodies) < 3
        if progress is not None:
            progress(done)
    draw = DRAW.replace("U(-0.25, 0.25) rad", f"U(-{max_tilt:g}, {max_tilt:g}) rad" if max_tilt else "0 rad (level)")
    return StudyResult(int(n_objects), int(n_steps), int(seed), draw, float(max_tilt), total, status, outcomes,
                       indeterminate, resolved, resolutions, few, runs_ind, time.perf_counter() - start)


def format_study(r: StudyResult) -> str:
    """The text block of a study result, beside the paper's ~5%."""
    def counts(d: dict[str, int]) -> str:
        return ", ".join(f"{k} {v}" for k, v in sorted(d.items())) or "none"

    frac = r.fraction_indeterminate
    compare = "about the paper's" if 0.025 <= frac <= 0.1 else ("above" if frac > 0.1 else "below")
    lines = [
        "Simulation study (Section IV-B): first-order indeterminate velocity while manipulating random convex "
        "polygons",
        f"  draw: {r.draw}",
        f"  runs: {r.n_objects} polygons x {r.n_steps} steps (seed {r.seed}); grasps met (steps analysed): "
        f"{r.total_steps}",
        f"  measured: {r.indeterminate_steps} of {r.total_steps} grasps indeterminate to first order = "
        f"{100 * frac:.1f}%  (paper: approximately {100 * PAPER_INDETERMINATE_FRACTION:.0f}%; ours is {compare} "
        "it, with our own draw: the paper's [28] draw is not given)",
        f"  runs meeting at least one: {r.runs_with_indeterminate} of {r.n_objects}; with fewer than 3 contacts "
        f"(Corollary 5.1): {r.indeterminate_few_contacts}",
        f"  second-order check: {counts(r.resolution_counts)}",
        f"  step statuses: {counts(r.status_counts)}",
        f"  run outcomes: {counts(r.outcome_counts)}",
        f"  time: {r.elapsed_seconds:.1f} s",
    ]
    return "\n".join(lines)


def study_summary(quick: bool = True) -> str:
    """What ``quasigrasp paper`` prints for the study, for two draws: gravity tilted by up to
    0.25 rad from the palm normal, and a level palm (tilt 0, the Fig. 4 situation). Quick: 8
    polygons x 20 steps each (about 10 s); full: 100 polygons x 30 steps each."""
    n, steps = (8, 20) if quick else (100, 30)
    parts = [format_study(run_study(n, steps, 0, max_tilt=0.25)),
             format_study(run_study(n, steps, 0, max_tilt=0.0)).replace(
                 "Simulation study (Section IV-B)", "Simulation study, level palm (tilt 0)")]
    return "\n".join(parts)
