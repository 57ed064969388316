"""The normalisation of :mod:`quasigrasp.tolerances` for a whole batch (the formulas live in
:mod:`quasigrasp.core.scaling`, once).

``L`` (length scale): given by the caller (from contact points, see
:meth:`quasigrasp.grasp.Grasp.normalized`), or in matrix form
``max|moment rows of W| / max|force rows of W|`` (1 when the moments are at most
``no_length`` of the forces: no length); ``D = diag(1 on the force rows, 1/L on the moment rows)``;
``F = max|D g|`` and ``V = max|b|`` (1 when zero). The normalised problem is
``(D W, D g / F, b / V)``; twists map back as ``q_dot = V D q_dot_n``, intensities as
``c = F c_n``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .core.jit import interpreted, is_active
from .core.scaling import drop_roundoff_into, scale_batch
from .tolerances import DEFAULT_TOLERANCES

__all__ = ["NormalizedArrays", "drop_roundoff", "normalize_arrays"]

FloatArray = NDArray[np.float64]


class NormalizedArrays(NamedTuple):
    """The dimensionless problems of a batch (:class:`quasigrasp.grasp.NormalizedGrasp`, stacked).

    ``wrench_matrix = D W``, ``external_wrench = D g / F``, ``hand_normal_velocity = b / V``
    with ``D = diag(row_scale)`` (1 on the force rows, 1/L on the moment rows); twists map
    back as ``q_dot = V D q_dot_n`` and intensities as ``c = F c_n``.
    """

    wrench_matrix: FloatArray  # (B, n_q, n_c)
    external_wrench: FloatArray  # (B, n_q)
    hand_normal_velocity: FloatArray  # (B, n_c)
    length_scale: FloatArray  # (B,)  L
    force_scale: FloatArray  # (B,)  F
    velocity_scale: FloatArray  # (B,)  V
    row_scale: FloatArray  # (B, n_q)  diagonal of D


def drop_roundoff(twists: FloatArray, axis: int | None = None, rtol: float = DEFAULT_TOLERANCES.twist_roundoff
                  ) -> FloatArray:
    """``twists`` with entries below ``rtol`` times the largest (at least 1; along ``axis``, or of
    the whole array) set to exactly 0 (:func:`quasigrasp.core.scaling.drop_roundoff_into`): the
    roundoff of mapping a normalised twist back.

    >>> drop_roundoff(np.array([1.0, 3e-17])).tolist()
    [1.0, 0.0]
    """
    out = np.array(twists, dtype=np.float64)  # a copy
    run = interpreted(drop_roundoff_into)
    if axis is None or out.ndim <= 1:
        run(out.reshape(-1), rtol)
    else:
        moved = np.moveaxis(out, axis, -1)  # a view of out
        for idx in np.ndindex(moved.shape[:-1]):
            run(moved[idx], rtol)
    return out


def normalize_arrays(
    W: ArrayLike, g: ArrayLike | None = None, b: ArrayLike | None = None, *,
    length_scale: ArrayLike | None = None, no_length: float = DEFAULT_TOLERANCES.no_length,
) -> NormalizedArrays:
    """Normalise B grasps at once (:func:`quasigrasp.core.scaling.scale_problem` on each, compiled
    once the core is), the formulas of ``Grasp.normalized()`` in matrix form.

    ``L = max|moment rows of W| / max|force rows of W|`` (1 when the moments are at most
    ``no_length`` of the forces: no length), ``F = max|D g|`` and ``V = max|b|`` (1 when zero).
    ``length_scale`` (B,) overrides L, for grasps whose L comes from their contact points.
    ``g`` and ``b`` default to zero. Accepts one grasp without the batch axis too.

    >>> n = normalize_arrays([[[1.0, 0.0], [0.0, 1.0], [2.0, -4.0]]], [[0.0, -3.0, 1.0]], [[0.5, 0.0]])
    >>> n.length_scale.tolist(), n.force_scale.tolist(), n.velocity_scale.tolist()
    ([4.0], [3.0], [0.5])
    >>> n.wrench_matrix[0, 2].tolist(), n.external_wrench[0].tolist()
    ([0.5, -1.0], [0.0, -1.0, 0.08333333333333333])
    """
    w = np.ascontiguousarray(W, dtype=np.float64)
    if w.ndim == 2:
        w = w[None]
    if w.ndim != 3 or w.shape[1] not in (3, 6):
        raise ValueError(f"W: expected (B, 3 or 6, n_c), got shape {np.shape(W)}")
    nb, n_q, n_c = w.shape
    gv = np.zeros((nb, n_q)) if g is None else np.ascontiguousarray(np.reshape(g, (nb, n_q)), dtype=np.float64)
    bv = np.zeros((nb, n_c)) if b is None else np.ascontiguousarray(np.reshape(b, (nb, n_c)), dtype=np.float64)
    if length_scale is None:
        length = np.zeros(nb)
    else:
        length = np.asarray(length_scale, dtype=np.float64)
        length = np.full(nb, float(length)) if length.ndim == 0 else length.reshape(nb).copy()
    out = NormalizedArrays(np.empty_like(w), np.empty_like(gv), np.empty_like(bv), np.empty(nb), np.empty(nb),
                           np.empty(nb), np.empty((nb, n_q)))
    run = scale_batch if is_active() else interpreted(scale_batch)
    run(w, gv, bv, length, no_length, out.wrench_matrix, out.external_wrench, out.hand_normal_velocity,
        out.length_scale, out.force_scale, out.velocity_scale, out.row_scale)
    return out
