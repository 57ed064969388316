"""quasigrasp.frozen.construct makes what the dataclass constructor makes, and refuses what it cannot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.frozen import construct
from quasigrasp.grasp import NormalizedGrasp
from quasigrasp.motion.velocity import MotionResult
from quasigrasp.results import MotionStatus


def test_motion_result_equals_the_constructors() -> None:
    q, c = np.array([1.0, 2.0, 3.0]), np.array([0.5, 0.0])
    kw = {"velocity_tie_break": "unique", "power": 1.5, "active_contacts": (0,), "message": "m"}
    a = construct(MotionResult, MotionStatus.FIRST_ORDER_STABLE, q, c, ("maintained", "breaking"), **kw)
    b = MotionResult(MotionStatus.FIRST_ORDER_STABLE, q, c, ("maintained", "breaking"), **kw)
    assert type(a) is MotionResult
    for f in dataclasses.fields(MotionResult):
        x, y = getattr(a, f.name), getattr(b, f.name)
        assert np.array_equal(x, y) if isinstance(y, np.ndarray) else x == y, f.name
    assert a.to_dict() == b.to_dict()
    assert repr(a) == repr(b)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.power = 2.0  # type: ignore[misc]
    assert dataclasses.replace(a, power=2.0).power == 2.0


def test_predict_motion_result_is_a_normal_dataclass() -> None:
    floor = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], gravity=qg.Gravity(1.0, [0, 1], [0, -9.81]))
    r = qg.predict_motion(floor)
    rebuilt = MotionResult(**{f.name: getattr(r, f.name) for f in dataclasses.fields(MotionResult)})
    assert rebuilt.to_dict() == r.to_dict()
    ng = floor.normalized()
    assert isinstance(ng, NormalizedGrasp)
    assert set(vars(ng)) == {f.name for f in dataclasses.fields(ng)}


def test_bad_calls_are_refused() -> None:
    @dataclasses.dataclass(frozen=True)
    class Pair:
        a: int
        b: int = 2

    with pytest.raises(TypeError, match=r"missing fields \['a'\]"):
        construct(Pair)
    with pytest.raises(TypeError, match=r"unknown fields \['c'\]"):
        construct(Pair, 1, c=3)
    with pytest.raises(TypeError, match=r"twice given fields \['a'\]"):
        construct(Pair, 1, a=3)
    with pytest.raises(TypeError, match="at most 2"):
        construct(Pair, 1, 2, 3)
    with pytest.raises(TypeError, match=r"missing fields \['a'\]; unknown fields \['bb'\]"):
        construct(Pair, bb=3)  # as many keys as fields, not the fields

    @dataclasses.dataclass(frozen=True)
    class KeywordOnly:
        a: int = dataclasses.field(default=0, kw_only=True)
        b: int = 1

    with pytest.raises(TypeError, match="in order"):
        construct(KeywordOnly, 5)  # KeywordOnly(5) is a=0, b=5

    @dataclasses.dataclass(frozen=True)
    class WithInitVar:
        a: int
        scale: dataclasses.InitVar[int] = 1

    with pytest.raises(TypeError, match="in order"):
        construct(WithInitVar, 1)

    @dataclasses.dataclass(frozen=True, slots=True)
    class Base:
        a: int

    @dataclasses.dataclass(frozen=True)
    class Derived(Base):
        b: int = 0

    with pytest.raises(TypeError, match="slots"):
        construct(Derived, 1)

    @dataclasses.dataclass(frozen=True)
    class Checked:
        a: int

        def __post_init__(self) -> None:
            pass

    with pytest.raises(TypeError, match="__post_init__"):
        construct(Checked, 1)

    @dataclasses.dataclass(frozen=True)
    class Listy:
        a: list = dataclasses.field(default_factory=list)

    with pytest.raises(TypeError, match="default factory"):
        construct(Listy)
