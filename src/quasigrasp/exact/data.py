"""The grasp as exact rational numbers: the W_n, g_ext and J_n theta_dot that exact mode solves.

Every float is an exact rational (its binary value), and a grasp file may give numbers as
decimal strings ("0.1" is 1/10, "1/3" is 1/3: :func:`parse_number`), kept exact by the file
reader (:func:`attach_exact_input`). :func:`exact_problem` builds the problem from them:

* matrix form: W_n, g_ext and J_n theta_dot exactly as given;
* contact form: column i of W_n is ``(n_i, (p_i - r) x n_i)`` in exact arithmetic, with
  ``n_i`` the grasp's unit normal *normalised in floating point* (a unit normal such as
  (1, 1)/sqrt(2) is irrational), except that a normal given in the file whose exact length is
  already 1 (e.g. "0.6", "0.8") is used as given; g_ext is ``(m a, (c - r) x m a)`` from the
  gravity section, or the external wrench as given; J_n theta_dot is ``n_i . v_i`` for hand
  velocities (0 when ``v_i`` is exactly tangent to the normal as given), and the grasp's floats
  for a hand model or per-contact Jacobians (computed in floating point).

Nothing else is done in floating point: no centring of the moments, no scaling.

This module is what the solver and the certificate checker share ("reading the grasp").

>>> from quasigrasp import Grasp
>>> p = exact_problem(Grasp.from_dict({"wrench_matrix": [["1/3", 1], [0, 1], [0, "0.1"]],
...                                    "external_wrench": [0, 0, 0]}))
>>> p.W[0][0], p.W[2][1]
(Fraction(1, 3), Fraction(1, 10))
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

__all__ = ["ExactInput", "ExactProblem", "NumberStringError", "attach_exact_input", "exact_input_of", "exact_problem",
           "parse_number", "split_decimal_strings"]

_NUMBER = re.compile(r"\s*[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?(\s*/\s*\d+)?\s*\Z")
_ATTRIBUTE = "_exact_input"


def parse_number(text: str) -> Fraction:
    """A decimal or fraction string as the exact rational it names.

    >>> parse_number("0.1"), parse_number("-1/3"), parse_number("2.5e-3")
    (Fraction(1, 10), Fraction(-1, 3), Fraction(1, 400))
    >>> parse_number("nan")
    Traceback (most recent call last):
    ...
    ValueError: not a decimal number or fraction: 'nan'
    """
    if not isinstance(text, str) or len(text) > 400 or not _NUMBER.match(text):
        raise ValueError(f"not a decimal number or fraction: {text!r}")
    head, _, den = text.partition("/")
    if den and int(den) == 0:
        raise ValueError(f"zero denominator: {text!r}")
    mantissa, _, exponent = head.strip().lower().partition("e")
    if exponent and abs(int(exponent)) > 400:
        raise ValueError(f"exponent out of range: {text!r}")
    value = Fraction(mantissa)
    if exponent:
        value *= Fraction(10) ** int(exponent)
    return value / int(den) if den else value


@dataclass(frozen=True)
class ExactInput:
    """The numbers of a grasp file that were given as strings, kept exact: a dictionary from the
    field (as the file names it, e.g. ``"contacts[2].point"``, ``"gravity.mass"``,
    ``"wrench_matrix"``) to its value (a Fraction, a tuple of them, or a tuple of rows)."""

    values: dict[str, Any]

    def get(self, key: str) -> Any:
        return self.values.get(key)


def attach_exact_input(grasp: Any, values: dict[str, Any]) -> Any:
    """Keep ``values`` (see :class:`ExactInput`) with ``grasp`` for exact mode; returns the grasp.
    A grasp derived from it (``with_changes``, ``permuted``) has only its floats."""
    object.__setattr__(grasp, _ATTRIBUTE, ExactInput(dict(values)))
    return grasp


def exact_input_of(grasp: Any) -> ExactInput | None:
    return grasp.__dict__.get(_ATTRIBUTE)


@dataclass(frozen=True)
class ExactProblem:
    """W_n (rows), g_ext and b = J_n theta_dot as Fractions; ``form`` "matrix" or "contacts"."""

    W: tuple[tuple[Fraction, ...], ...]
    g: tuple[Fraction, ...]
    b: tuple[Fraction, ...]
    form: str

    @property
    def n_q(self) -> int:
        return len(self.W)

    @property
    def n_c(self) -> int:
        return len(self.W[0])

    def column(self, j: int) -> tuple[Fraction, ...]:
        return tuple(row[j] for row in self.W)

    def floats(self) -> tuple[list[list[float]], list[float], list[float]]:
        return ([[float(v) for v in row] for row in self.W], [float(v) for v in self.g], [float(v) for v in self.b])


def _fr(values: Any) -> list[Fraction]:
    return [Fraction(float(v)) if not isinstance(v, Fraction) else v for v in values]


def _cross(r: Sequence[Fraction], n: Sequence[Fraction]) -> list[Fraction]:
    if len(r) == 2:
        return [r[0] * n[1] - r[1] * n[0]]
    return [r[1] * n[2] - r[2] * n[1], r[2] * n[0] - r[0] * n[2], r[0] * n[1] - r[1] * n[0]]


def exact_problem(grasp: Any) -> ExactProblem:
    """The exact problem of ``grasp`` (see the module docstring); cached on the grasp."""
    cached = grasp.__dict__.get("_exact_problem")
    if cached is not None:
        return cached
    problem = _build(grasp, exact_input_of(grasp) or ExactInput({}))
    object.__setattr__(grasp, "_exact_problem", problem)
    return problem


def _build(grasp: Any, given: ExactInput) -> ExactProblem:
    n_q, n_c = grasp.wrench_matrix.shape
    if grasp.points is None:
        w_given = given.get("wrench_matrix")
        w = [list(r) for r in w_given] if w_given is not None else [_fr(r) for r in grasp.wrench_matrix.tolist()]
        g_given = given.get("external_wrench")
        g = list(g_given) if g_given is not None else _fr(grasp.external_wrench.tolist())
        b_given = given.get("hand_normal_velocity")
        b = list(b_given) if b_given is not None else _fr(grasp.hand_normal_velocity.tolist())
        return ExactProblem(tuple(tuple(r) for r in w), tuple(g), tuple(b), "matrix")
    dim = grasp.points.shape[1]
    ref = given.get("reference_point")
    if ref is None:
        ref = _fr(grasp.reference_point.tolist()) if grasp.reference_point is not None else [Fraction(0)] * dim
    points, normals, tangent = [], [], []
    for i in range(n_c):
        p = given.get(f"contacts[{i}].point")
        points.append(list(p) if p is not None else _fr(grasp.points[i].tolist()))
        raw = given.get(f"contacts[{i}].normal")
        if raw is not None and sum(v * v for v in raw) == 1:
            normals.append(list(raw))  # an exactly unit normal is used as given
        else:
            normals.append(_fr(grasp.normals[i].tolist()))
        tangent.append(raw)
    cols = []
    for p, nrm in zip(points, normals, strict=True):
        rel = [a - c for a, c in zip(p, ref, strict=True)]
        cols.append([*nrm, *_cross(rel, nrm)])
    w = [[cols[j][k] for j in range(n_c)] for k in range(n_q)]
    # g_ext
    if grasp.gravity is not None:
        gv = grasp.gravity
        mass = given.get("gravity.mass")
        mass = mass if mass is not None else Fraction(float(gv.mass))
        com = given.get("gravity.center_of_mass")
        com = list(com) if com is not None else _fr(gv.center_of_mass.tolist())
        acc = given.get("gravity.acceleration")
        acc = list(acc) if acc is not None else _fr(gv.acceleration.tolist())
        f = [mass * a for a in acc]
        g = [*f, *_cross([a - c for a, c in zip(com, ref, strict=True)], f)]
    else:
        g_given = given.get("external_wrench")
        g = list(g_given) if g_given is not None else _fr(grasp.external_wrench.tolist())
    # J_n theta_dot
    if grasp.hand_velocity is not None and grasp.normal_jacobian is None:
        b = []
        for i in range(n_c):
            v = given.get(f"contacts[{i}].hand_velocity")
            v = list(v) if v is not None else _fr(grasp.hand_velocity[i].tolist())
            raw = tangent[i] if tangent[i] is not None else normals[i]
            if sum(a * c for a, c in zip(raw, v, strict=True)) == 0:
                b.append(Fraction(0))  # exactly tangent to the normal as given
            else:
                b.append(sum((a * c for a, c in zip(normals[i], v, strict=True)), Fraction(0)))
    else:
        b = _fr(grasp.hand_normal_velocity.tolist())
    for v in (*g, *b, *(x for r in w for x in r)):
        if not math.isfinite(float(v)):  # pragma: no cover - the file checks bound the magnitudes
            raise ValueError("non-finite number in the exact problem")
    return ExactProblem(tuple(tuple(r) for r in w), tuple(g), tuple(b), "contacts")


#: the numeric fields of a grasp file that may hold decimal strings (contact fields per contact)
_TOP_FIELDS = ("wrench_matrix", "external_wrench", "hand_normal_velocity", "reference_point", "joint_velocity")
_CONTACT_FIELDS = ("point", "normal", "hand_velocity", "jacobian")
_GRAVITY_FIELDS = ("mass", "center_of_mass", "acceleration", "inertia")


class NumberStringError(ValueError):
    """A string in a numeric field of a grasp file that is not a decimal number or fraction."""

    def __init__(self, field: str, problem: str) -> None:
        self.field, self.problem = field, problem
        super().__init__(f"{field}: {problem}")


def _convert(value: Any, field: str) -> tuple[Any, Any]:
    """``(floats, exact)`` of a number, or a (nested) list of them, with strings parsed."""
    if isinstance(value, str):
        try:
            exact = parse_number(value)
        except ValueError:
            raise NumberStringError(field, f"expected a number or a decimal string, got {value[:40]!r}") from None
        try:
            return float(exact), exact
        except OverflowError:
            raise NumberStringError(field, f"{value[:40]!r} is beyond the range of floats") from None
    if isinstance(value, list):
        pairs = [_convert(v, field) for v in value]
        return [p[0] for p in pairs], tuple(p[1] for p in pairs)
    if type(value) in (int, float):
        return value, Fraction(value) if math.isfinite(value) else value
    return value, value


def split_decimal_strings(data: Any) -> tuple[Any, dict[str, Any]] | None:
    """A grasp file's dictionary with the decimal strings of its numeric fields replaced by
    floats, and the exact values of the fields that held them (for :func:`attach_exact_input`);
    None when there is no such string. A string that is no number raises
    :class:`NumberStringError` naming the field."""
    if not isinstance(data, Mapping):
        return None
    out = dict(data)
    exact: dict[str, Any] = {}

    def visit(container: dict[str, Any], key: str, field: str) -> None:
        if key not in container or not _has_string(container[key]):
            return
        floats, values = _convert(container[key], field)
        container[key] = floats
        exact[field] = values

    for key in _TOP_FIELDS:
        visit(out, key, key)
    if isinstance(out.get("gravity"), Mapping):
        out["gravity"] = dict(out["gravity"])
        for key in _GRAVITY_FIELDS:
            visit(out["gravity"], key, f"gravity.{key}")
    if isinstance(out.get("contacts"), list):
        contacts = []
        for i, c in enumerate(out["contacts"]):
            if isinstance(c, Mapping):
                c = dict(c)
                for key in _CONTACT_FIELDS:
                    visit(c, key, f"contacts[{i}].{key}")
            contacts.append(c)
        out["contacts"] = contacts
    return (out, exact) if exact else None


def _has_string(value: Any, depth: int = 0) -> bool:
    if isinstance(value, str):
        return True
    if isinstance(value, list) and depth < 4:
        return any(_has_string(v, depth + 1) for v in value)
    return False
