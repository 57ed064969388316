"""write_gif: frame count and size, subsampling, per-frame object vertices, the trail and the ICR, one force
scale with gravity, the predicted fall of an unstable run, the duck-typed scene, bad arguments."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image

from quasigrasp import GraspInputError
from quasigrasp.geometry.polygon import ConvexPolygon
from quasigrasp.hand.chain import Finger, Palm, PlanarHand
from quasigrasp.motion import MotionStatus
from quasigrasp.plotting import AnimationData, scene_parts, write_gif
from quasigrasp.simulation.result import SimulationResult, SimulationStep

SQUARE = ConvexPolygon([[-0.5, 0.0], [0.5, 0.0], [0.5, 1.0], [-0.5, 1.0]])
HAND = PlanarHand(
    Palm.from_segment([-2.0, 0.0], [2.0, 0.0], thickness=0.2),
    (Finger((-1.5, 0.0, 0.0), [1.0, 0.8], fingertip_radius=0.1), Finger((1.5, 0.0, math.pi), [1.0, 0.8])),
)


def pose_at(k: int) -> np.ndarray:
    return np.array([0.05 * k, 0.02 * k, 0.03 * k])


def make_result(n: int, scene: object = None) -> SimulationResult:
    steps = []
    for k in range(n):
        pose = pose_at(k)
        pts = SQUARE.world_vertices(pose)[:2]
        normals = np.tile([[0.0, 1.0]], (2, 1))
        unstable = k == n - 1 and n > 2
        steps.append(SimulationStep(
            index=k, time=0.1 * k, object_pose=pose,
            joint_angles=np.array([0.8 + 0.01 * k, -0.5, 0.8 - 0.01 * k, 0.5]),
            contact_points=pts, contact_normals=normals,
            status=MotionStatus.UNSTABLE if unstable else MotionStatus.FIRST_ORDER_STABLE,
            object_velocity=None if unstable else np.array([0.5, 0.2, 0.3]),
            contact_forces=None if unstable else np.array([1.0 + k, 2.0]),
            contact_modes=None if unstable else ("maintained", "maintained"),
        ))
    return SimulationResult(tuple(steps), "unstable" if n > 2 else "completed", "", scene=scene)


def gif_frames(path: Path) -> tuple[int, tuple[int, int]]:
    with Image.open(path) as im:
        assert im.format == "GIF"
        return im.n_frames, im.size


def test_every_step_is_a_frame_with_the_right_vertices(tmp_path: Path) -> None:
    result = make_result(5)
    out = tmp_path / "run.gif"
    data = write_gif(result, SimpleNamespace(polygon=SQUARE, hand=HAND), out, fps=5)
    assert isinstance(data, AnimationData)
    assert data.n_frames == 5 and data.step_indices == (0, 1, 2, 3, 4)
    for k, verts in enumerate(data.object_vertices):
        np.testing.assert_allclose(verts, SQUARE.world_vertices(result.steps[k].object_pose))
    n_frames, size = gif_frames(out)
    assert n_frames == 5 and size == (1000, 800) == data.frame_size  # 10 x 8 in at 100 dpi: large enough to read
    # the trail of the reference point (the pose's origin), and the ICR of each step's twist
    np.testing.assert_allclose(data.trail, [pose_at(k)[:2] for k in range(5)])
    for k, icr in enumerate(data.icrs[:4]):
        np.testing.assert_allclose(icr, pose_at(k)[:2] + np.array([-0.2, 0.5]) / 0.3)
    assert data.icrs[4] is None  # the unstable step has no velocity
    assert data.n_fall_frames == 0 and data.fall_twist is None  # the scene has no mass: no fall, no gravity
    assert data.gravity_vector is None


def test_force_scale_uses_the_largest_force_drawn(tmp_path: Path) -> None:
    data = write_gif(make_result(5), SimpleNamespace(polygon=SQUARE, hand=HAND), tmp_path / "f.gif")
    assert data.force_scale == pytest.approx(data.arrow_length / 4.0)  # step 3: forces (4, 2); step 4 has none


def test_long_runs_are_subsampled(tmp_path: Path) -> None:
    result = make_result(30)
    out = tmp_path / "long.gif"
    data = write_gif(result, SimpleNamespace(polygon=SQUARE, hand=HAND), out, max_frames=7, dpi=40)
    assert data.n_frames == 7 == len(data.step_indices) == len(data.object_vertices)
    assert data.step_indices[0] == 0 and data.step_indices[-1] == 29
    assert list(data.step_indices) == sorted(set(data.step_indices))
    for i, verts in zip(data.step_indices, data.object_vertices, strict=True):
        np.testing.assert_allclose(verts, SQUARE.world_vertices(pose_at(i)))
    n_frames, size = gif_frames(out)
    assert n_frames == 7 and size == (400, 320)


def test_scene_forms_and_result_scene(tmp_path: Path) -> None:
    forms = [SimpleNamespace(polygon=SQUARE, hand=HAND), SimpleNamespace(object=SQUARE, hand=HAND),
             SimpleNamespace(object=SimpleNamespace(polygon=SQUARE), hand=None)]
    for scene in forms:
        polygon, hand = scene_parts(scene)
        assert polygon is SQUARE and hand is scene.hand
    # no scene argument: result.scene; no hand: only the object is drawn
    data = write_gif(make_result(2, scene=forms[2]), None, tmp_path / "s.gif", dpi=30)
    assert data.n_frames == 2 and gif_frames(tmp_path / "s.gif")[0] == 2


def test_bad_arguments(tmp_path: Path) -> None:
    scene = SimpleNamespace(polygon=SQUARE, hand=HAND)
    with pytest.raises(GraspInputError, match=r"^path:"):
        write_gif(make_result(2), scene, tmp_path / "x.png")
    with pytest.raises(GraspInputError, match=r"^fps:"):
        write_gif(make_result(2), scene, tmp_path / "x.gif", fps=0)
    with pytest.raises(GraspInputError, match=r"^max_frames:"):
        write_gif(make_result(2), scene, tmp_path / "x.gif", max_frames=0)
    with pytest.raises(GraspInputError, match=r"^fall_frames:"):
        write_gif(make_result(2), scene, tmp_path / "x.gif", fall_frames=-1)
    with pytest.raises(GraspInputError, match=r"^result:"):
        write_gif(SimulationResult((), "error", "nothing"), scene, tmp_path / "x.gif")
    with pytest.raises(GraspInputError, match=r"^scene:"):
        write_gif(make_result(2), SimpleNamespace(hand=HAND), tmp_path / "x.gif")
    with pytest.raises(GraspInputError, match=r"^scene:"):
        write_gif(make_result(2), None, tmp_path / "x.gif")
    assert not (tmp_path / "x.gif").exists()


def test_moving_palm_from_scene_palm_at(tmp_path: Path) -> None:
    calls: list[float] = []

    def palm_at(t: float) -> Palm:
        calls.append(t)
        return Palm(HAND.palm.shape, (0.0, -t, 0.0))

    result = make_result(4)
    fixed = write_gif(result, SimpleNamespace(polygon=SQUARE, hand=None), tmp_path / "f.gif", dpi=30)
    assert fixed.limits[2] > -0.2  # the object (and its force arrows) only
    data = write_gif(result, SimpleNamespace(polygon=SQUARE, hand=None, palm_at=palm_at), tmp_path / "p.gif", dpi=30)
    assert calls == [s.time for s in result.steps]
    # the picture's extent follows the palm down to y = -0.3 - 0.2 (its thickness)
    assert data.limits[2] < -0.5


def test_gravity_on_the_force_scale(tmp_path: Path) -> None:
    scene = SimpleNamespace(polygon=SQUARE, hand=HAND, mass=0.5, gravity=np.array([0.0, -9.81]))
    data = write_gif(make_result(5), scene, tmp_path / "g.gif", dpi=20, fall_frames=0)
    weight = 0.5 * 9.81  # larger than every contact force drawn (at most 4)
    assert data.force_scale == pytest.approx(data.arrow_length / weight)
    np.testing.assert_allclose(data.gravity_vector, data.force_scale * np.array([0.0, -weight]))


def test_an_unstable_run_shows_its_fall(tmp_path: Path) -> None:
    from quasigrasp.files.scene_file import scene_from_dict
    from quasigrasp.simulation.simulate import simulate

    box = {"vertices": [[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]], "mass": 1.0}
    tilted = {"object": box, "gravity": [-3.0, -9.0], "hand": {"palm": {"segment": [[-3, 0], [3, 0]]}},
              "trajectory": [{"time": 0, "joint_angles": []}, {"time": 1, "joint_angles": []}]}
    scene = scene_from_dict(tilted)
    result = simulate(scene)
    assert result.outcome == "unstable" and len(result.steps) == 1
    out = tmp_path / "fall.gif"
    data = write_gif(result, scene, out, dpi=30, fall_frames=6)
    assert data.n_fall_frames == 6 and data.n_frames == 7 and gif_frames(out)[0] == 7
    # the box slides left along the palm (gravity's tangential part), without turning: a translation along -x
    t = data.fall_twist
    assert t[0] < 0 and abs(t[1]) < 1e-9 and abs(t[2]) < 1e-9
    xs = data.trail[:, 0]
    assert np.all(np.diff(xs) < 0) and np.allclose(data.trail[:, 1], 0.0, atol=1e-9)
    moved = float(np.linalg.norm(data.trail[-1] - data.trail[0]))
    assert moved == pytest.approx(0.5 * np.sqrt(2.0), rel=1e-6)  # half the box's size (its diagonal)
    np.testing.assert_allclose(data.object_vertices[-1] - data.object_vertices[0],
                               np.tile(data.trail[-1] - data.trail[0], (4, 1)), atol=1e-12)
    none = write_gif(result, scene, tmp_path / "none.gif", dpi=20, fall_frames=0)
    assert none.n_fall_frames == 0 and none.n_frames == 1


def test_a_lost_object_falls_along_gravity(tmp_path: Path) -> None:
    r = make_result(3)
    lost = SimulationResult(r.steps, "lost", "no contact is left")
    scene = SimpleNamespace(polygon=SQUARE, hand=None, mass=1.0, gravity=np.array([0.0, -9.81]))
    data = write_gif(lost, scene, tmp_path / "lost.gif", dpi=20, fall_frames=4)
    np.testing.assert_allclose(data.fall_twist, [0.0, -1.0, 0.0])
    assert data.n_fall_frames == 4 and data.n_frames == 7
    drops = np.diff(data.trail[2:, 1])
    np.testing.assert_allclose(drops, drops[0])
    assert np.all(drops < 0.0)
    np.testing.assert_allclose(data.trail[2:, 0], data.trail[2, 0])
