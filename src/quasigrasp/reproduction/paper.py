"""The paper's worked examples, as data and as computations (Trinkle 1992).

* Example 1 / Table I: form closure of a rectangle with four contacts, as alpha varies;
* Example 2 / Table II: strong force closure of a square, as a varies;
* Fig. 4: an object on a palm perpendicular to gravity, pushed by a finger (first-order
  indeterminate velocity, determinate forces);
* Fig. 5: an object in a V whose normals meet above the centre of gravity (indeterminate),
  and the same with the centre of gravity beside that point (unstable).

>>> rows = table_one()
>>> [(r.alpha, r.form_closure) for r in rows][:3]
[(1.04, False), (1.06, True), (1.1, True)]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..closure import closure_type, form_closure, strong_force_closure
from ..grasp import Grasp, Gravity

__all__ = [
    "TABLE_ONE",
    "TABLE_TWO",
    "TableOneRow",
    "TableTwoRow",
    "figure_five",
    "figure_four",
    "table_one",
    "table_one_grasp",
    "table_two",
    "table_two_grasp",
]

#: Table I as printed: alpha, d. Form closure for atan(7/4) < alpha < pi/2.
TABLE_ONE: tuple[tuple[float, float], ...] = (
    (1.04, 0.0), (1.06, 0.020), (1.1, 0.097), (1.2, 0.300), (1.3, 0.267),
    (1.4, 0.170), (1.5, 0.071), (1.56, 0.010), (1.5707, 0.0), (1.58, 0.0),
)
#: Table II as printed: a, objective, closure type, c_null,1..4.
TABLE_TWO: tuple[tuple[float, float, str, tuple[float, float, float, float]], ...] = (
    (-1.001, 0.0, "force", (0.0, 0.0, 0.0, 0.0)),
    (-1.000, 2.0, "strong_force", (0.0, 0.0, 1.0, 1.0)),
    (-0.5, 2.0, "strong_force", (0.0, 0.25, 0.75, 1.0)),
    (0.0, 2.0, "strong_force", (0.0, 0.5, 0.5, 1.0)),
    (0.4, 2.0, "strong_force", (0.0, 0.7, 0.3, 1.0)),
    (0.7, 2.0, "strong_force", (0.0, 0.85, 0.15, 1.0)),
    (1.00, 2.0, "strong_force", (0.0, 1.0, 0.0, 1.0)),
    (1.001, 0.0, "force", (0.0, 0.0, 0.0, 0.0)),
)


def table_one_grasp(alpha: float, length: float = 1.0) -> Grasp:
    """Example 1's W_n (moments about the upper right-hand corner; l never given, d does not
    depend on it)."""
    w = [[0.0, 0.0, 1.0, -math.cos(alpha)],
         [1.0, 1.0, 0.0, -math.sin(alpha)],
         [-length, 0.0, 1.75 * length, 0.0]]
    return Grasp.from_matrices(w, [0.0, 0.0, 0.0])


def table_two_grasp(a: float) -> Grasp:
    """Example 2's W_n (moments about the centre of mass), with the weight on contact 1."""
    w = [[0.0, -1.0, -1.0, 1.0], [1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 1.0, a]]
    return Grasp.from_matrices(w, [0.0, -1.0, 0.0])


@dataclass(frozen=True)
class TableOneRow:
    alpha: float
    printed_d: float
    d: float
    form_closure: bool
    printed_form_closure: bool


@dataclass(frozen=True)
class TableTwoRow:
    a: float
    printed_objective: float
    objective: float
    printed_closure: str
    closure: str
    printed_null: tuple[float, ...]
    null_intensities: tuple[float, ...]


def table_one() -> list[TableOneRow]:
    """Table I recomputed beside the printed values."""
    rows = []
    threshold = math.atan(7.0 / 4.0)
    for alpha, printed in TABLE_ONE:
        r = form_closure(table_one_grasp(alpha))
        rows.append(TableOneRow(alpha, printed, r.measure, r.form_closure, threshold < alpha < math.pi / 2))
    return rows


def table_two() -> list[TableTwoRow]:
    """Table II recomputed beside the printed values."""
    rows = []
    for a, obj, kind, null in TABLE_TWO:
        g = table_two_grasp(a)
        fc = form_closure(g)
        sfc = strong_force_closure(g, form=fc, per_contact=False)
        c = sfc.null_intensities if sfc.null_intensities is not None else np.full(4, np.nan)
        rows.append(TableTwoRow(a, obj, sfc.objective, kind, closure_type(fc, sfc), null,
                                tuple(float(x) for x in c)))
    return rows


def figure_four(finger_speed: float = 0.1) -> Grasp:
    """Fig. 4: a 2 x 1 box on a palm perpendicular to gravity; a finger on its right side
    moves left (rotating counterclockwise). The box must move left at least as fast as the
    finger, but any faster speed is as good: first-order indeterminate velocity, with
    determinate forces (the palm carries the weight, the finger nothing)."""
    return Grasp.planar(
        [[-1.0, 0.0], [1.0, 0.0], [1.0, 0.5]],
        [[0.0, 1.0], [0.0, 1.0], [-1.0, 0.0]],
        gravity=Gravity(1.0, [0.0, 0.5], [0.0, -9.81], inertia=1.0 * (4 + 1) / 12),
        hand_velocity=[[0.0, 0.0], [0.0, 0.0], [-finger_speed, 0.0]],
    )


def figure_five(offset: float = 0.0) -> Grasp:
    """Fig. 5: an object resting in a V on two contacts whose normals meet at (0, 1); the
    centre of gravity at (offset, 0.5). With offset 0 it lies directly below the meeting
    point (the COR): indeterminate to first order (stable to higher order for a flat-sided
    object, see the simulator); with offset != 0 there is no equilibrium: unstable."""
    s = 1.0 / math.sqrt(2.0)
    return Grasp.planar(
        [[-1.0, 0.0], [1.0, 0.0]],
        [[s, s], [-s, s]],
        gravity=Gravity(1.0, [offset, 0.5], [0.0, -9.81], inertia=0.5),
    )
