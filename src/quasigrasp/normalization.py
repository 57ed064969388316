"""The normalisation of :mod:`quasigrasp.tolerances`, for one grasp or a whole batch.

``L`` (length scale): given by the caller (from contact points, see
:meth:`quasigrasp.grasp.Grasp.normalized`), or in matrix form
``max|moment rows of W| / max|force rows of W|`` (1 when the moments are at most 1e-12 of
the forces: no length); ``D = diag(1 on the force rows, 1/L on the moment rows)``;
``F = max|D g|`` and ``V = max|b|`` (1 when zero). The normalised problem is
``(D W, D g / F, b / V)``; twists map back as ``q_dot = V D q_dot_n``, intensities as
``c = F c_n``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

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


def drop_roundoff(twists: FloatArray, axis: int | None = None, rtol: float = 1e-14) -> FloatArray:
    """``twists`` with entries below ``rtol`` times the largest (at least 1; along ``axis``, or of
    the whole array) set to exactly 0: the roundoff of mapping a normalised twist back.

    >>> drop_roundoff(np.array([1.0, 3e-17])).tolist()
    [1.0, 0.0]
    """
    if twists.ndim == 1 and twists.size <= 6:  # one twist: Python floats beat five numpy calls
        vals = twists.tolist()
        cut = rtol * max(1.0, max(abs(v) for v in vals)) if vals else 0.0
        return np.array([0.0 if abs(v) < cut else v + 0.0 for v in vals])
    mags = np.abs(twists)
    if mags.size == 0:
        return twists + 0.0
    big = np.maximum(1.0, mags.max(axis=axis, keepdims=axis is not None))
    return np.where(mags < rtol * big, 0.0, twists) + 0.0


def normalize_arrays(
    W: ArrayLike, g: ArrayLike | None = None, b: ArrayLike | None = None, *,
    length_scale: ArrayLike | None = None,
) -> NormalizedArrays:
    """Normalise B grasps at once, with the formulas of ``Grasp.normalized()`` (matrix form).

    ``L = max|moment rows of W| / max|force rows of W|`` (1 when the moments are at most
    1e-12 of the forces: no length), ``F = max|D g|`` and ``V = max|b|`` (1 when zero).
    ``length_scale`` (B,) overrides L, for grasps whose L comes from their contact points.
    ``g`` and ``b`` default to zero. Accepts one grasp without the batch axis too.

    >>> n = normalize_arrays([[[1.0, 0.0], [0.0, 1.0], [2.0, -4.0]]], [[0.0, -3.0, 1.0]], [[0.5, 0.0]])
    >>> n.length_scale.tolist(), n.force_scale.tolist(), n.velocity_scale.tolist()
    ([4.0], [3.0], [0.5])
    >>> n.wrench_matrix[0, 2].tolist(), n.external_wrench[0].tolist()
    ([0.5, -1.0], [0.0, -1.0, 0.08333333333333333])
    """
    w = np.asarray(W, dtype=np.float64)
    if w.ndim == 2:
        w = w[None]
    if w.ndim != 3 or w.shape[1] not in (3, 6):
        raise ValueError(f"W: expected (B, 3 or 6, n_c), got shape {np.shape(W)}")
    nb, n_q, n_c = w.shape
    gv = np.zeros((nb, n_q)) if g is None else np.asarray(g, dtype=np.float64).reshape(nb, n_q)
    bv = np.zeros((nb, n_c)) if b is None else np.asarray(b, dtype=np.float64).reshape(nb, n_c)
    nf = 2 if n_q == 3 else 3
    if length_scale is None:
        aw = np.abs(w)
        force_part = aw[:, :nf].max(axis=(1, 2))
        moment_part = aw[:, nf:].max(axis=(1, 2))
        with np.errstate(divide="ignore", invalid="ignore"):
            length = np.where(moment_part <= 1e-12 * force_part, 1.0, moment_part / force_part)
    else:
        length = np.asarray(length_scale, dtype=np.float64)
        length = np.full(nb, float(length)) if length.ndim == 0 else length.reshape(nb).copy()
    row_scale = np.ones((nb, n_q))
    row_scale[:, nf:] = 1.0 / length[:, None]
    wn = row_scale[:, :, None] * w
    gs = row_scale * gv
    force = np.abs(gs).max(axis=1)
    force[force == 0.0] = 1.0
    vel = np.abs(bv).max(axis=1) if n_c else np.ones(nb)
    vel[vel == 0.0] = 1.0
    return NormalizedArrays(wn, gs / force[:, None], bv / vel[:, None], length, force, vel, row_scale)
