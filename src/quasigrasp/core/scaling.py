"""The dimensionless problem every analysis solves (the policy of :mod:`quasigrasp.tolerances`).

For a grasp ``(W, g, b)`` with moments about a point where the grasp's geometry is well above
roundoff, and a characteristic length ``L``:

* ``D = diag(1 on the force rows, 1/L on the moment rows)``; in matrix form (no contact points)
  ``L = max|moment rows of W| / max|force rows of W|``, or 1 when the moments are at most
  ``no_length`` times the forces;
* ``F = max|D g|`` and ``V = max|b|`` (1 when zero);
* the normalised problem is ``(D W, D g / F, b / V)``; twists map back as ``q_dot = V S^T D
  q_dot_n`` (``S`` the shift of the moments, identity in matrix form), intensities as
  ``c = F c_n``.

For a grasp given by contact points the moments are taken about the contacts' centroid and
``L`` is the largest distance of a contact (or the centre of mass) from it
(:func:`normalize_contacts`). Written once; used by :meth:`quasigrasp.grasp.Grasp.normalized`,
:func:`quasigrasp.normalization.normalize_arrays` and inside the batch kernels.

>>> import numpy as np
>>> w = np.array([[1.0, 0.0], [0.0, 1.0], [2.0, -4.0]])
>>> wn, gn, bn, rows = np.empty((3, 2)), np.empty(3), np.empty(2), np.empty(3)
>>> interpreted(scale_problem)(w, np.array([0.0, -3.0, 1.0]), np.array([0.5, 0.0]), 0.0, 1e-12,
...                            wn, gn, bn, rows)
(4.0, 3.0, 0.5)
>>> wn[2].tolist(), gn.tolist()
([0.5, -1.0], [0.0, -1.0, 0.08333333333333333])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..tolerances import DEFAULT_TOLERANCES
from .jit import interpreted, jit

__all__ = [
    "contact_arrays_into",
    "drop_roundoff_into",
    "interpreted",
    "normalize_contacts",
    "scale_batch",
    "scale_problem",
    "twist_to_physical",
    "warm_up",
    "wrench_shift_into",
]

FloatArray = NDArray[np.float64]


@jit(inline=True)
def scale_problem(w: FloatArray, g: FloatArray, b: FloatArray, length: float, no_length: float, wn: FloatArray,
                  gn: FloatArray, bn: FloatArray, row_scale: FloatArray) -> tuple[float, float, float]:
    """Into ``wn, gn, bn, row_scale``: ``D W``, ``D g / F``, ``b / V`` and the diagonal of D;
    returns ``(L, F, V)``. ``length <= 0``: L in matrix form (see the module docstring).
    Loops, not array expressions: these allocate, a tenth of a batch kernel's time per grasp."""
    n_q, n_c = w.shape
    nf = 2 if n_q == 3 else 3
    if length <= 0.0:
        force_part = 0.0
        moment_part = 0.0
        for k in range(n_q):
            for i in range(n_c):
                if k < nf:
                    force_part = max(force_part, abs(w[k, i]))
                else:
                    moment_part = max(moment_part, abs(w[k, i]))
        length = 1.0 if moment_part <= no_length * force_part else moment_part / force_part
    force = 0.0
    for k in range(n_q):
        row_scale[k] = 1.0 if k < nf else 1.0 / length
        for i in range(n_c):
            wn[k, i] = w[k, i] * row_scale[k]
        force = max(force, abs(g[k] * row_scale[k]))
    if force == 0.0:
        force = 1.0
    vel = 0.0
    for i in range(b.size):
        vel = max(vel, abs(b[i]))
    if vel == 0.0:
        vel = 1.0
    for k in range(n_q):
        gn[k] = g[k] * row_scale[k] / force
    for i in range(b.size):
        bn[i] = b[i] / vel
    return float(length), float(force), float(vel)


@jit
def scale_batch(w: FloatArray, g: FloatArray, b: FloatArray, length: FloatArray, no_length: float, wn: FloatArray,
                gn: FloatArray, bn: FloatArray, lengths: FloatArray, forces: FloatArray, velocities: FloatArray,
                row_scale: FloatArray) -> None:
    """:func:`scale_problem` for a stack of grasps (``length[i] <= 0``: matrix form)."""
    for i in range(w.shape[0]):
        lengths[i], forces[i], velocities[i] = scale_problem(w[i], g[i], b[i], length[i], no_length, wn[i], gn[i],
                                                             bn[i], row_scale[i])


@jit
def wrench_shift_into(d: FloatArray, s: FloatArray) -> None:
    """Into ``s``: S with ``S w`` the wrench w (about a point r) taken about ``r + d`` (the moment
    becomes ``m - d x f``); a twist about ``r + d`` maps back to one about r by ``S^T``."""
    n = s.shape[0]
    s[:, :] = 0.0
    for k in range(n):
        s[k, k] = 1.0
    if d.size == 2:
        s[2, 0] = d[1]
        s[2, 1] = -d[0]
    else:  # rows 3..5: -[d]x on the force part
        s[3, 1] = d[2]
        s[3, 2] = -d[1]
        s[4, 0] = -d[2]
        s[4, 2] = d[0]
        s[5, 0] = d[1]
        s[5, 1] = -d[0]


@jit
def normalize_contacts(w: FloatArray, g: FloatArray, b: FloatArray, points: FloatArray, reference: FloatArray,
                       com: FloatArray, no_length: float, wn: FloatArray, gn: FloatArray, bn: FloatArray,
                       row_scale: FloatArray, twist_map: FloatArray, center: FloatArray) -> tuple[float, float, float]:
    """The normalised problem of a grasp given by contact points (``points`` (n_c, dim); ``com``
    the centre of mass, or empty; W and g about ``reference``): moments about the centroid
    (into ``center``), ``L`` the largest distance of a contact or the centre of mass from it (1
    when all coincide), ``twist_map = S^T D``. Returns ``(L, F, V)``; the arrays as
    :func:`scale_problem`."""
    n_c, dim = points.shape
    n_q = w.shape[0]
    center[:] = points.sum(axis=0) / n_c
    far = 0.0
    for i in range(n_c):
        s = 0.0
        for k in range(dim):
            s += (points[i, k] - center[k]) ** 2
        far = max(far, s)
    length = float(np.sqrt(far))
    if com.size:
        s = 0.0
        for k in range(dim):
            s += (com[k] - center[k]) ** 2
        length = max(length, float(np.sqrt(s)))
    if length <= 0.0:
        length = 1.0
    shift = np.empty((n_q, n_q))
    wrench_shift_into(center - reference, shift)
    result = scale_problem(shift @ w, shift @ g, b, length, no_length, wn, gn, bn, row_scale)
    twist_map[:, :] = shift.T * row_scale.reshape((1, n_q))
    return result


@jit(inline=True)
def drop_roundoff_into(v: FloatArray, rtol: float) -> None:
    """Set the entries of ``v`` below ``rtol`` times its largest (at least 1) to exactly 0, and
    -0.0 to 0.0: the roundoff of mapping a normalised twist back."""
    big = 1.0
    for k in range(v.size):
        big = max(big, abs(v[k]))
    for k in range(v.size):
        v[k] = 0.0 if abs(v[k]) < rtol * big else v[k] + 0.0


@jit(inline=True)
def twist_to_physical(twist_map: FloatArray, scale: float, x: FloatArray, rtol: float, out: FloatArray) -> None:
    """Into ``out``: ``scale * (S^T D x)`` with its roundoff dropped (:func:`drop_roundoff_into`)."""
    n = x.size
    for i in range(n):
        s = 0.0
        for k in range(n):
            s += twist_map[i, k] * x[k]
        out[i] = s
    drop_roundoff_into(out, rtol)
    for i in range(n):
        out[i] = scale * out[i] + 0.0


@jit
def contact_arrays_into(points: FloatArray, normals: FloatArray, hand: FloatArray, first: NDArray[np.int64],
                        n_c: NDArray[np.int64], gravity: NDArray[np.bool_], wrench: FloatArray, mass: FloatArray,
                        com: FloatArray, acc: FloatArray, order: NDArray[np.int64], w_at: NDArray[np.int64],
                        roundoff: float, w_out: FloatArray, b_out: FloatArray, g_out: FloatArray,
                        length_out: FloatArray, center_out: FloatArray) -> None:
    """The batch kernels' inputs of many contact-form grasps of one dimension, with moments about
    each grasp's contacts' centroid (as :meth:`quasigrasp.grasp.Grasp.centered_arrays`): W_n (eq 2,
    column j ``(u_j, (p_j - c) x u_j)``, ``u_j`` the unit normal), g_ext (the given wrench with its
    moment taken about c, or the weight ``m a`` at the centre of mass), ``J_n theta_dot``
    (``u_j . v_j``, 0 within ``roundoff`` of ``|v_j|``) and the length scale L (the farthest contact
    or centre of mass from c; 1 when all coincide), without -0.0.

    Grasp ``k`` has contacts ``first[k] .. first[k] + n_c[k] - 1`` (rows of ``points``,
    ``normals`` and ``hand``, the hand's velocities; ``hand`` with no rows: every hand at rest),
    its weight (``mass[k]``, ``com[k]``, ``acc[k]``) when ``gravity[k]``, else ``wrench[k]``.
    The grasps are taken in ``order``: the t-th, k = order[t], writes its W row by row (n_q x
    n_c) at ``w_out[w_at[t]:]``, its b after those of the grasps before it in ``b_out``, and
    row t of ``g_out``, ``length_out`` and ``center_out``. The sums run contact after contact:
    the numbers of the vectorised construction of a Grasp, bit for bit.

    >>> one = np.array([0], dtype=np.int64)
    >>> w, b, g, length, c = np.empty(6), np.empty(2), np.empty((1, 3)), np.empty(1), np.empty((1, 2))
    >>> interpreted(contact_arrays_into)(np.array([[0.0, 0.0], [2.0, 0.0]]), np.array([[0.0, 1.0], [0.0, 2.0]]),
    ...     np.zeros((0, 2)), one, np.array([2]), np.array([False]), np.array([[0.0, -1.0, 0.0]]), np.zeros(1),
    ...     np.zeros((1, 2)), np.zeros((1, 2)), one, one, 1e-12, w, b, g, length, c)
    >>> w.reshape(3, 2).tolist(), g.tolist(), length.tolist(), c.tolist()
    ([[0.0, 0.0], [1.0, 1.0], [-1.0, 1.0]], [[0.0, -1.0, 1.0]], [1.0], [[1.0, 0.0]])
    """
    d = points.shape[1]
    moving = hand.shape[0] > 0
    rel = np.empty(3)
    u = np.empty(3)
    c = np.empty(3)
    f = np.empty(3)
    b_pos = 0
    for t in range(order.size):
        k = order[t]
        n = n_c[k]
        at = first[k]
        for x in range(d):
            s = 0.0
            for j in range(n):
                s += points[at + j, x]
            c[x] = s
        for x in range(d):
            c[x] = c[x] / n
            center_out[t, x] = c[x]
        far = 0.0
        base = w_at[t]
        for j in range(n):
            q = at + j
            nn = 0.0
            rr = 0.0
            for x in range(d):
                nn += normals[q, x] * normals[q, x]
                rel[x] = points[q, x] - c[x]
                rr += rel[x] * rel[x]
            far = max(far, rr)
            root = np.sqrt(nn)
            for x in range(d):
                u[x] = normals[q, x] / root
                w_out[base + x * n + j] = u[x] + 0.0
            if d == 2:
                w_out[base + 2 * n + j] = (rel[0] * u[1] - rel[1] * u[0]) + 0.0
            else:
                w_out[base + 3 * n + j] = (rel[1] * u[2] - rel[2] * u[1]) + 0.0
                w_out[base + 4 * n + j] = (rel[2] * u[0] - rel[0] * u[2]) + 0.0
                w_out[base + 5 * n + j] = (rel[0] * u[1] - rel[1] * u[0]) + 0.0
            bj = 0.0
            if moving:
                hh = 0.0
                for x in range(d):
                    bj += u[x] * hand[q, x]
                    hh += hand[q, x] * hand[q, x]
                if abs(bj) <= roundoff * np.sqrt(hh):
                    bj = 0.0
            b_out[b_pos + j] = bj + 0.0
        b_pos += n
        if gravity[k]:
            rr = 0.0
            for x in range(d):
                rel[x] = com[k, x] - c[x]
                rr += rel[x] * rel[x]
                f[x] = mass[k] * acc[k, x]
            far = max(far, rr)
            if d == 2:
                m0 = rel[0] * f[1] - rel[1] * f[0]
                g_out[t, 2] = m0 + 0.0
            else:
                g_out[t, 3] = (rel[1] * f[2] - rel[2] * f[1]) + 0.0
                g_out[t, 4] = (rel[2] * f[0] - rel[0] * f[2]) + 0.0
                g_out[t, 5] = (rel[0] * f[1] - rel[1] * f[0]) + 0.0
        else:
            for x in range(d):
                f[x] = wrench[k, x]
            if d == 2:
                g_out[t, 2] = (wrench[k, 2] - (c[0] * f[1] - c[1] * f[0])) + 0.0
            else:
                g_out[t, 3] = (wrench[k, 3] - (c[1] * f[2] - c[2] * f[1])) + 0.0
                g_out[t, 4] = (wrench[k, 4] - (c[2] * f[0] - c[0] * f[2])) + 0.0
                g_out[t, 5] = (wrench[k, 5] - (c[0] * f[1] - c[1] * f[0])) + 0.0
        for x in range(d):
            g_out[t, x] = f[x] + 0.0
        far = np.sqrt(far)
        length_out[t] = far if far > 0.0 else 1.0


def warm_up() -> None:
    """Compile (or load) the normalisations on tiny grasps: by contact points, in matrix form (as
    :meth:`quasigrasp.grasp.Grasp.normalized` calls them) and for a batch."""
    w = np.array([[[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, -0.5]]] * 2)
    nb = w.shape[0]
    one, pts = np.ascontiguousarray(w[0]), np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]])
    for com in (np.zeros(0), np.array([0.0, 0.5])):
        normalize_contacts(one, np.zeros(3), np.zeros(3), pts, np.zeros(2), com, DEFAULT_TOLERANCES.no_length,
                           np.empty((3, 3)), np.empty(3), np.empty(3), np.empty(3), np.empty((3, 3)), np.empty(2))
    scale_problem(one, np.zeros(3), np.zeros(3), 0.0, DEFAULT_TOLERANCES.no_length, np.empty((3, 3)), np.empty(3),
                  np.empty(3), np.empty(3))
    scale_batch(w, np.zeros((nb, 3)), np.zeros((nb, 3)), np.zeros(nb), DEFAULT_TOLERANCES.no_length, np.empty_like(w),
                np.empty((nb, 3)), np.empty((nb, 3)), np.empty(nb), np.empty(nb), np.empty(nb), np.empty((nb, 3)))
    one = np.zeros(1, dtype=np.int64)
    for d in (2, 3):  # the batch's kernel inputs: hands at rest and moving, planar and spatial
        n_q = 3 if d == 2 else 6
        for hand in (np.zeros((0, d)), np.zeros((1, d))):
            contact_arrays_into(np.zeros((1, d)), np.ones((1, d)), hand, one, np.ones(1, dtype=np.int64),
                                np.zeros(1, dtype=np.bool_), np.zeros((1, n_q)), np.zeros(1), np.zeros((1, d)),
                                np.zeros((1, d)), one, one, DEFAULT_TOLERANCES.roundoff, np.empty(n_q), np.empty(1),
                                np.empty((1, n_q)), np.empty(1), np.empty((1, d)))
