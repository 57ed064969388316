"""One result convention: every result derives from ``quasigrasp.results.Result``, has a
``status`` (a str enum) and a ``message``, and its JSON keys are its field names."""

from __future__ import annotations

import dataclasses
import enum
import importlib
import json
import pkgutil

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp import batch_kernels as bk
from quasigrasp.core import motion as core_motion
from quasigrasp.results import MOTION_STATUS_CODES, MotionStatus, Record, Result


def _all_result_classes() -> list[type]:
    found = []
    for info in pkgutil.walk_packages(qg.__path__, "quasigrasp."):
        if info.name.startswith("quasigrasp.plotting") or info.name.endswith("__main__"):  # optional; runs main
            continue
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if isinstance(value, type) and issubclass(value, Result) and value is not Result \
                    and value.__module__ == info.name:
                found.append(value)
    return found


RESULT_CLASSES = _all_result_classes()


def test_the_results_found_are_the_analyses() -> None:
    names = {c.__name__ for c in RESULT_CLASSES}
    assert {"MotionResult", "FormClosureResult", "StrongForceClosureResult", "ForceAnalysis", "TorqueSolution",
            "Sensitivity", "ClassicalResult", "HigherOrderResult", "SimulationResult"} <= names


@pytest.mark.parametrize("cls", RESULT_CLASSES, ids=lambda c: c.__name__)
def test_every_result_has_a_status_enum_and_a_message(cls: type) -> None:
    assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen  # type: ignore[attr-defined]
    names = [f.name for f in dataclasses.fields(cls)]
    assert "status" in names and "message" in names
    hints = {f.name: f.type for f in dataclasses.fields(cls)}
    status_type = hints["status"]
    status_cls = eval(status_type, vars(importlib.import_module(cls.__module__))) if isinstance(status_type, str) \
        else status_type
    assert issubclass(status_cls, enum.StrEnum)


def _grasps() -> list[qg.Grasp]:
    gravity = qg.Gravity(1.0, [0, 1], [0, -9.81])
    return [
        qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]], external_wrench=[-0.5, -1, -0.5]),
        qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], gravity=gravity),  # indeterminate, free sliding
        qg.Grasp.planar([[-1, 0], [0, 0], [1, 0]], [[0, 1]] * 3, external_wrench=[0, -1, 0]),  # unbounded ranges
        qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[1, 0, 0]),  # unstable
    ]


@pytest.mark.parametrize("k", range(4))
def test_json_keys_are_the_field_names_and_strict_json(k: int) -> None:
    a = qg.analyze(_grasps()[k])
    for result in (a.form, a.strong, a.motion, a.forces, a.sensitivity):
        d = result.to_dict()
        expected = [f.name for f in dataclasses.fields(result) if f.metadata.get("json", True)]
        assert list(d) == expected
        assert d["status"] == result.status.value
        assert d["message"] == result.message
    text = json.dumps(a.to_dict(), allow_nan=False)  # inf and NaN are null
    assert json.loads(text)["motion"]["status"] == a.motion.status.value


def test_unbounded_force_range_reads_null() -> None:
    d = qg.analyze(_grasps()[2]).to_dict()
    assert d["forces"]["status"] == "indeterminate"
    assert d["forces"]["upper"] == [0.5, 1.0, 0.5]  # bounded here: the middle contact may carry it all
    a = qg.analyze(qg.Grasp.planar([[-1, 0], [1, 0], [0, 0], [0, 0]], [[0, 1], [0, 1], [1, 0], [-1, 0]],
                                   external_wrench=[0, -1, 0]))
    upper = a.to_dict()["forces"]["upper"]
    assert upper[2] is None and upper[3] is None  # the opposed pair can squeeze without bound
    assert a.forces.upper is not None and np.isinf(a.forces.upper[2:]).all()


def test_one_status_encoding_for_core_kernels_and_results() -> None:
    assert {c: s.value for c, s in MOTION_STATUS_CODES.items()} == {
        c: n for c, n in core_motion.STATUS_NAMES.items() if c != core_motion.NUMERICAL_TROUBLE}
    assert set(MOTION_STATUS_CODES.values()) == set(MotionStatus)
    grasps = _grasps()
    for g in grasps:
        per = qg.predict_motion(g)
        w, gx, b, length, _ = g.centered_arrays()
        batch = bk.predict_motion_batch(w[None], gx[None], b[None], length_scale=[length])
        assert MOTION_STATUS_CODES[int(batch.status[0])] is per.status
        assert batch.status_names() == [per.status.value]


def test_records_inside_results_serialise_from_their_fields() -> None:
    r = qg.classical_motion(_grasps()[0])
    assert isinstance(r.solutions[0], Record)
    d = r.to_dict()
    assert d["status"] == "first_order_stable"
    assert d["solutions"][0] == {
        "contact_modes": list(r.solutions[0].contact_modes),
        "object_velocity": r.solutions[0].object_velocity.tolist(),
        "contact_forces": r.solutions[0].contact_forces.tolist(),
        "velocity_unique": True,
        "forces_unique": True,
    }
