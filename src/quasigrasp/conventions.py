"""The order of the entries of twists and wrenches, and the conversion to Modern Robotics'.

quasigrasp writes the force (translational) part first, as the paper does:

==========  ======================================  ======================================
            quasigrasp (Trinkle 1992)                Modern Robotics (Lynch and Park 2017)
==========  ======================================  ======================================
planar      wrench ``(fx, fy, mz)``, twist          wrench ``(mz, fx, fy)``, twist
            ``(vx, vy, w)``                          ``(w, vx, vy)``
spatial     wrench ``(f, m)``, twist ``(v, w)``      wrench ``(m, f)``, twist ``(w, v)``
==========  ======================================  ======================================

Both take moments and twists about the same point (the grasp's reference point, default the
origin), so converting is only reordering: :func:`to_modern_robotics` and
:func:`from_modern_robotics` (its inverse). A matrix is converted along ``axis``: the columns
of ``W_n`` are wrenches (axis 0, the default); ``axis=(0, 1)`` reorders rows and columns (a
mass matrix).

>>> to_modern_robotics([1.0, 2.0, 3.0])          # planar (fx, fy, mz) -> (mz, fx, fy)
array([3., 1., 2.])
>>> from_modern_robotics([0, 0, 1, 0.5, 0, 0])   # spatial (w, v) -> (v, w)
array([0.5, 0. , 0. , 0. , 0. , 1. ])
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .validation import GraspInputError

__all__ = ["from_modern_robotics", "to_modern_robotics"]

#: index maps: quasigrasp -> Modern Robotics (``mr = ours[order]``), by the number of entries
_TO_MR = {3: np.array([2, 0, 1]), 6: np.array([3, 4, 5, 0, 1, 2])}
_FROM_MR = {3: np.array([1, 2, 0]), 6: np.array([3, 4, 5, 0, 1, 2])}


def _reorder(values: Any, dim: int | None, axis: int | tuple[int, ...], orders: dict[int, NDArray[np.intp]],
             field: str) -> NDArray[np.float64]:
    try:
        a = np.array(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise GraspInputError(field, "expected numbers (a twist, a wrench, or a matrix of them)") from None
    axes = (axis,) if isinstance(axis, int) else tuple(axis)
    if a.ndim == 0 or any(not -a.ndim <= ax < a.ndim for ax in axes):
        raise GraspInputError(field, f"has no axis {axis} (shape {a.shape})")
    if dim is not None and dim not in (2, 3):
        raise GraspInputError("dim", f"expected 2 (planar) or 3 (spatial), got {dim!r}")
    for ax in axes:
        n = a.shape[ax]
        if n not in orders or (dim is not None and n != (3 if dim == 2 else 6)):
            want = "3 or 6" if dim is None else str(3 if dim == 2 else 6)
            raise GraspInputError(field, f"expected {want} entries along axis {ax}, got {n}")
        a = np.take(a, orders[n], axis=ax)
    return a


def to_modern_robotics(values: Any, dim: int | None = None, axis: int | tuple[int, ...] = 0) -> NDArray[np.float64]:
    """A twist or wrench (or a matrix of them along ``axis``) in quasigrasp's order, force or
    velocity first, in Modern Robotics' order, moment or angular velocity first. ``dim``: 2
    (planar, 3 entries) or 3 (spatial, 6 entries); by default the number of entries decides.

    >>> import quasigrasp as qg
    >>> g = qg.Grasp.planar([[1, 0]], [[-1, 0]], external_wrench=[0, -1, 0])
    >>> to_modern_robotics(g.wrench_matrix).ravel().tolist()   # the column (mz, fx, fy)
    [0.0, -1.0, 0.0]
    """
    return _reorder(values, dim, axis, _TO_MR, "values")


def from_modern_robotics(values: Any, dim: int | None = None, axis: int | tuple[int, ...] = 0
                         ) -> NDArray[np.float64]:
    """The inverse of :func:`to_modern_robotics`: Modern Robotics' order (moment or angular
    velocity first) to quasigrasp's (force or velocity first).

    >>> from_modern_robotics(to_modern_robotics([1, 2, 3, 4, 5, 6])).tolist()
    [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    """
    return _reorder(values, dim, axis, _FROM_MR, "values")
