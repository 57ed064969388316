"""Words that are right: the closure classes (none where nothing balances g_ext), qg.closure_type
on a grasp, dir(qg) showing the API only, Modern Robotics' order, roundoff printed as 0, the
second-order answer replacing "stability needs higher-order information"."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.analysis import CLOSURE_TYPES
from quasigrasp.cli import main
from quasigrasp.report import fmt, fmt_vec, round_off
from quasigrasp.reproduction.paper import figure_five, table_one_grasp, table_two_grasp

FLOOR = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], external_wrench=[0, -1, 0])


# ------------------------------------------------------------------ closure classes
@pytest.mark.parametrize(("grasp", "kind"), [
    (table_one_grasp(1.2), "form"),
    (table_two_grasp(0.0), "strong_force"),
    (table_two_grasp(1.001), "force"),
    (FLOOR, "force"),  # the floor carries the weight
    (FLOOR.with_changes(external_wrench=[0.0, 1.0, 0.0]), "none"),  # pulled off the floor
    (FLOOR.with_changes(external_wrench=[1.0, -1.0, 0.0]), "none"),  # pushed sideways: frictionless
    (figure_five(0.0), "force"),
    (figure_five(0.2), "none"),  # Theorem 4: no equilibrium
])
def test_closure_type_of_a_grasp(grasp: qg.Grasp, kind: str) -> None:
    assert qg.closure_type(grasp) == kind
    assert qg.analyze(grasp).closure == kind
    assert kind in CLOSURE_TYPES


def test_force_means_some_compressive_forces_balance_g_ext() -> None:
    """Checked against an independent LP (scipy) on random planar grasps: "none" exactly where
    no c >= 0 has W c = -g_ext."""
    from scipy.optimize import linprog

    rng = np.random.default_rng(11)
    seen = set()
    for _ in range(60):
        n = int(rng.integers(1, 5))
        g = qg.Grasp.planar(rng.uniform(-1, 1, (n, 2)), rng.normal(size=(n, 2)), external_wrench=rng.normal(size=3))
        kind = qg.closure_type(g)
        seen.add(kind)
        lp = linprog(np.zeros(n), A_eq=g.wrench_matrix, b_eq=-g.external_wrench, bounds=[(0, None)] * n,
                     method="highs")
        assert (kind != "none") == (lp.status == 0), (kind, lp.status)
    assert {"none", "force"} <= seen


def test_closure_none_when_the_hand_motion_is_infeasible_too() -> None:
    """The class does not depend on the hand's motion: a crushing hand and no equilibrium is
    still "none"; a crushing hand squeezing an unloaded object still "strong_force"."""
    squeeze = qg.Grasp.planar([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], external_wrench=[0, -1, 0],
                              hand_velocity=[[0.1, 0], [-0.1, 0]])
    assert qg.predict_motion(squeeze).status.value == "infeasible"
    assert qg.closure_type(squeeze) == "none"
    level = squeeze.with_changes(external_wrench=[0.0, 0.0, 0.0])
    assert qg.predict_motion(level).status.value == "infeasible"
    assert qg.closure_type(level) == "strong_force"


def test_report_says_none(capsys: pytest.CaptureFixture[str], tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "pulled.json"
    contacts = [{"point": [-1, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]}]
    path.write_text(json.dumps({"dimension": 2, "external_wrench": [0, 1, 0], "contacts": contacts}))
    assert main(["analyze", str(path)]) == 0
    assert "closure: none" in capsys.readouterr().out
    assert main(["analyze", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["closure"] == "none"


def test_closure_type_takes_a_grasp_or_its_dictionary() -> None:
    assert qg.closure_type(FLOOR.to_dict()) == "force"
    with pytest.raises(qg.GraspInputError, match=r"expected a quasigrasp\.Grasp"):
        qg.closure_type("grasp.json")  # type: ignore[arg-type]


# ------------------------------------------------------------------ dir(qg)
def test_dir_shows_the_api_only() -> None:
    names = dir(qg)
    assert names == sorted([*qg.__all__, "__version__"])
    for stray in ("closure", "motion", "files", "grasp", "Any", "annotations", "tolerances", "validation"):
        assert stray not in names
    for name in qg.__all__:
        assert getattr(qg, name) is not None


# ------------------------------------------------------------------ Modern Robotics
@pytest.mark.parametrize("n", [3, 6])
def test_modern_robotics_round_trip(n: int) -> None:
    rng = np.random.default_rng(n)
    v = rng.normal(size=n)
    mr = qg.to_modern_robotics(v)
    k = n // 2 if n == 6 else 2  # where the rotational part starts in our order
    np.testing.assert_array_equal(mr[: n - k], v[k:])  # moment / angular velocity first
    np.testing.assert_array_equal(mr[n - k:], v[:k])
    np.testing.assert_array_equal(qg.from_modern_robotics(mr), v)
    m = rng.normal(size=(n, 4))
    np.testing.assert_array_equal(qg.from_modern_robotics(qg.to_modern_robotics(m)), m)
    sq = rng.normal(size=(n, n))
    both = qg.to_modern_robotics(sq, axis=(0, 1))
    np.testing.assert_array_equal(both, qg.to_modern_robotics(qg.to_modern_robotics(sq, axis=0), axis=1))


def test_modern_robotics_power_is_the_same() -> None:
    """The pairing of a wrench and a twist does not depend on the order."""
    rng = np.random.default_rng(0)
    for n in (3, 6):
        w, t = rng.normal(size=n), rng.normal(size=n)
        assert math.isclose(w @ t, qg.to_modern_robotics(w) @ qg.to_modern_robotics(t))


@pytest.mark.parametrize("bad", [[1, 2], [[1, 2, 3, 4]], "abc", 5.0])
def test_modern_robotics_refuses_other_shapes(bad: object) -> None:
    with pytest.raises(qg.GraspInputError):
        qg.to_modern_robotics(bad)
    with pytest.raises(qg.GraspInputError, match="dim"):
        qg.to_modern_robotics([1, 2, 3], dim=4)


# ------------------------------------------------------------------ roundoff printed as 0
def test_reports_print_roundoff_as_zero() -> None:
    assert fmt(-7.523e-37) == "0" and fmt(1e-13) == "0" and fmt(9.6e-05) == "9.60e-05"
    assert fmt_vec([-1.093, -7.102e-22, 1.508e-21]) == "[-1.093, 0, 0]"
    assert fmt_vec([1e-3, 1e-10]) == "[0.001, 1.00e-10]"  # small, not roundoff
    assert round_off([np.nan, 1e-20]).tolist()[1] == 0.0


def test_simulate_table_prints_roundoff_as_zero(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "example:box_push_level_palm"]) == 0
    out = capsys.readouterr().out
    assert "e-2" not in out and "e-3" not in out, out  # the pose's y and theta were printed as 1e-21 and 7e-37
    assert "final pose: (-1.093, 0, 0)" in out


# ------------------------------------------------------------------ the second-order note
def test_second_order_answer_replaces_the_note(capsys: pytest.CaptureFixture[str]) -> None:
    v = qg.load_grasp("example:figure5_v_groove")
    plain = qg.analyze(v)
    assert "stability needs higher-order information" in plain.motion.message
    checked = qg.analyze(v, second_order="object_faces")
    assert checked.second_order.resolution == "higher_order_stable"
    assert "higher-order information" not in checked.motion.message
    assert "stable to second order (object_faces" in checked.motion.message
    assert main(["analyze", "example:figure5_v_groove", "--second-order", "object_faces"]) == 0
    out = capsys.readouterr().out
    assert "needs higher-order information" not in out and "stable to second order" in out
    unstable = qg.analyze(v, second_order="hand_faces")
    assert unstable.second_order.resolution == "higher_order_unstable"
    assert "unstable to second order (hand_faces" in unstable.motion.message
    flat = qg.analyze(qg.load_grasp("example:box_on_floor"), second_order="object_faces")
    assert flat.second_order.resolution == "unresolved"
    assert "flat to second order too" in flat.motion.message
    assert "higher-order information" not in flat.motion.message


def test_second_order_not_needed_leaves_the_note() -> None:
    stable = qg.analyze(qg.load_grasp("example:cube_in_corner"), second_order="object_faces")
    assert isinstance(stable.second_order, str) and stable.motion.message == qg.predict_motion(stable.grasp).message
