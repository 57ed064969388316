"""Frozen dataclasses built at a fraction of the cost of their constructor.

A frozen dataclass's ``__init__`` sets each field with ``object.__setattr__``: for
:class:`~quasigrasp.motion.velocity.MotionResult`'s 28 fields that is 3.4 µs, a tenth of a whole
``predict_motion`` (``python benchmarks/per_call.py``). :func:`construct` makes the same object
from one dict of defaults copied per call (0.6 µs). It serves the per-call hot paths (a result
per call, the normalised grasp); everything else calls the class.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Pair:
...     a: int
...     b: int = 2
>>> construct(Pair, 1) == Pair(1), construct(Pair, 1, b=3) == Pair(1, 3)
(True, True)
>>> construct(Pair, b=3)
Traceback (most recent call last):
...
TypeError: Pair: missing fields ['a']
"""

from __future__ import annotations

import dataclasses
import inspect
from typing import Any, TypeVar

__all__ = ["construct"]

T = TypeVar("T")

_PLANS: dict[type, tuple[tuple[str, ...], dict[str, Any]]] = {}
_NAMES: dict[type, frozenset[str]] = {}


def _plan(cls: type) -> tuple[tuple[str, ...], dict[str, Any]]:
    """The field names and defaults of ``cls``, checked once: its ``__init__`` takes exactly the
    fields, in order, each positional or keyword (no keyword-only fields, no ``InitVar``, no
    hand-written constructor), and only sets them (no ``__post_init__``, no default factories, no
    slots anywhere in its bases)."""
    if getattr(cls, "__post_init__", None) is not None or any("__slots__" in k.__dict__ for k in cls.__mro__):
        raise TypeError(f"{cls.__name__}: has __post_init__ or slots; call the class")
    names: list[str] = []
    defaults: dict[str, Any] = {}
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        if f.default_factory is not dataclasses.MISSING or not f.init:
            raise TypeError(f"{cls.__name__}: field {f.name} has a default factory or no init; call the class")
        names.append(f.name)
        if f.default is not dataclasses.MISSING:
            defaults[f.name] = f.default
    params = list(inspect.signature(cls.__init__).parameters.values())[1:]
    if [p.name for p in params] != names or any(p.kind is not p.POSITIONAL_OR_KEYWORD for p in params):
        raise TypeError(f"{cls.__name__}: its constructor does not take exactly its fields in order; call the class")
    plan = (tuple(names), defaults)
    _PLANS[cls] = plan
    _NAMES[cls] = frozenset(names)
    return plan


def construct(cls: type[T], *args: Any, **values: Any) -> T:
    """``cls(*args, **values)`` for a frozen dataclass ``cls`` (positional arguments in field
    order), equal to what its constructor makes."""
    plan = _PLANS.get(cls)
    names, defaults = plan if plan is not None else _plan(cls)
    if len(args) > len(names):
        raise TypeError(f"{cls.__name__}: {len(args)} positional arguments, at most {len(names)}")
    fields_ = dict(defaults)
    fields_.update(zip(names, args, strict=False))
    fields_.update(values)
    if fields_.keys() != _NAMES[cls] or (args and not values.keys().isdisjoint(names[: len(args)])):
        missing = [n for n in names if n not in fields_]
        unknown = [n for n in fields_ if n not in names]
        twice = [n for n in names[: len(args)] if n in values]
        raise TypeError(f"{cls.__name__}: " + "; ".join(
            f"{what} fields {these}" for what, these in (("missing", missing), ("unknown", unknown),
                                                          ("twice given", twice)) if these))
    record = object.__new__(cls)
    object.__setattr__(record, "__dict__", fields_)
    return record
