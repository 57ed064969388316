"""The one result convention of quasigrasp (as scipy's ``OptimizeResult``).

Every analysis returns a small frozen dataclass that derives from :class:`Result`:

* a ``status`` field, a member of a ``str`` enum (:class:`MotionStatus`, :class:`ClosureStatus`,
  ...), whose value is what the JSON output says;
* a ``message`` field: one sentence on why;
* :meth:`Result.to_dict`, generated from the fields: the field names *are* the JSON keys.
  Arrays become lists, enums their values, nested results their dicts, inf and NaN ``None``; a field
  whose metadata (:func:`json_meta`) says ``json=False`` stays out, one with ``encode=f`` is
  written as ``f(value)``.

The numeric status codes the compiled core and the batch kernels use
(:data:`MOTION_STATUS_CODES`) map one to one onto :class:`MotionStatus`.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Demo(Result):
...     status: ClosureStatus
...     value: float
...     message: str = ""
>>> Demo(ClosureStatus.CLOSED, float("nan"), "no").to_dict()
{'status': 'closed', 'value': None, 'message': 'no'}
"""

from __future__ import annotations

import dataclasses
import enum
import math
from fractions import Fraction
from typing import Any, ClassVar

import numpy as np

from .core.motion import NUMERICAL_TROUBLE, STATUS_NAMES

__all__ = ["MOTION_STATUS_CODES", "ClosureStatus", "ForceStatus", "MotionStatus", "Record", "Result",
           "SecondOrderStatus", "SimulationOutcome", "ValidityStatus", "json_meta", "to_json_value"]


class MotionStatus(enum.StrEnum):
    """Outcome of motion prediction (the velocity formulation (13), (3'))."""

    FIRST_ORDER_STABLE = "first_order_stable"
    INDETERMINATE = "indeterminate"
    UNSTABLE = "unstable"
    INFEASIBLE = "infeasible"


#: the codes of the compiled core and the batch kernels (:data:`quasigrasp.core.motion.STATUS_NAMES`;
#: 9, numerical trouble, is never a result)
MOTION_STATUS_CODES: dict[int, MotionStatus] = {
    code: MotionStatus(name) for code, name in STATUS_NAMES.items() if code != NUMERICAL_TROUBLE
}


class ClosureStatus(enum.StrEnum):
    """Outcome of a closure test: the property holds (``closed``) or not (``open``)."""

    CLOSED = "closed"
    OPEN = "open"


class ValidityStatus(enum.StrEnum):
    """Whether a local (linearised) answer applies at the grasp."""

    VALID = "valid"
    NOT_APPLICABLE = "not_applicable"


class ForceStatus(enum.StrEnum):
    """Are the wrench intensities determined? (Section IV-A)"""

    UNIQUE = "unique"
    INDETERMINATE = "indeterminate"
    NO_EQUILIBRIUM = "no_equilibrium"


class SecondOrderStatus(enum.StrEnum):
    """The potential energy along an indeterminate velocity's free directions, to second order."""

    HIGHER_ORDER_STABLE = "higher_order_stable"
    HIGHER_ORDER_UNSTABLE = "higher_order_unstable"
    UNRESOLVED = "unresolved"


class SimulationOutcome(enum.StrEnum):
    """Why a quasi-static simulation stopped."""

    COMPLETED = "completed"
    UNSTABLE = "unstable"
    INFEASIBLE = "infeasible"
    LOST = "lost"
    EJECTED = "ejected"
    ERROR = "error"


def json_meta(*, encode: Any = None, json: bool = True) -> dict[str, Any]:
    """A field's metadata for :meth:`Result.to_dict`: ``encode`` (a function of the value) or
    ``json=False`` (left out), as ``field(default=None, metadata=json_meta(json=False))``."""
    return {"json": json} if encode is None else {"json": json, "encode": encode}


def to_json_value(value: Any) -> Any:
    """A value as JSON: arrays as lists, enums as their values, results as dicts, non-finite
    numbers as None (JSON has no inf or NaN: an unbounded range reads null), a Fraction as
    ``"p/q"``."""
    if isinstance(value, enum.Enum):  # before str: a StrEnum is a str
        return value.value
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, Record):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "f" and not np.all(np.isfinite(value)):
            return to_json_value(value.tolist())
        return value.tolist()
    if isinstance(value, np.generic):
        return to_json_value(value.item())
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Fraction):
        return f"{value.numerator}/{value.denominator}"
    if isinstance(value, tuple | list):
        return [to_json_value(v) for v in value]
    if isinstance(value, dict):
        return {str(k): to_json_value(v) for k, v in value.items()}
    return value


class Record:
    """A frozen dataclass whose :meth:`to_dict` is generated from its fields (see the module
    docstring): the base of every result and of the records inside results."""

    def to_dict(self) -> dict[str, Any]:
        """The record as the JSON object of the command line: one key per field."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if not f.metadata.get("json", True):
                continue
            value = getattr(self, f.name)
            encode = f.metadata.get("encode")
            out[f.name] = to_json_value(value if encode is None or value is None else encode(value))
        return out


class Result(Record):
    """Base of every result: ``status`` (a str enum) and ``message``, and :meth:`to_dict`
    from the fields (see the module docstring)."""

    status: ClassVar[Any]
    message: ClassVar[str]
