"""Which way an unstable grasp falls: its initial acceleration, by Gauss's principle.

For an unstable grasp (no equilibrium, Theorem 4) the paper gives a certificate, a twist that
lowers the potential energy (``MotionResult.unstable_twist``); it is a vertex an LP picked, not
the motion. When the object's inertia is known and the hand is at rest, the motion that starts
is the one of rigid-body dynamics with frictionless contacts: at rest every contact touches, and
the twist acceleration ``a`` (about the reference point) is the one of Gauss's principle of least
constraint,

    min  1/2 (a - M^-1 g)^T M (a - M^-1 g)   s.t.   W_n^T a >= 0

(M the mass matrix about the reference point, g = g_ext). Its optimality conditions are
Newton-Euler ``M a = g + W_n c`` with contact forces ``c >= 0``, complementary to the normal
accelerations ``W_n^T a >= 0``: a contact either stays (``W_n^T a = 0``) or breaks (``c = 0``).
With ``M = L L^T`` this is the projection of ``L^-1 g`` onto the cone ``{y : (L^-1 W_n)^T y >= 0}``,
and by Moreau's decomposition the forces are the non-negative least squares solution
``c = argmin_{c >= 0} |L^-1 (g + W_n c)|`` (scipy's NNLS); then ``a = M^-1 (g + W_n c)``.
It is solved about the centre of mass (M block-diagonal, well conditioned) and mapped back.

A box on a frictionless plane tilted by theta slides down it at g sin theta:

>>> import math
>>> from quasigrasp import Grasp, Gravity
>>> th = 0.3
>>> down = [-math.sin(th), -math.cos(th)]          # gravity in the plane's frame (x along it)
>>> box = Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]],
...                    gravity=Gravity(1.0, [0, 1], [9.81 * d for d in down], inertia=0.5))
>>> f = falling_motion(box)
>>> f.acceleration.round(9).tolist(), round(9.81 * math.sin(th), 9)
([-2.899053227, 0.0, 0.0], 2.899053227)
>>> f.staying_contacts, f.breaking_contacts
((0, 1), ())
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..grasp import Grasp, as_grasp, wrench_shift
from ..results import Record
from ..validation import GraspInputError
from .least_norm import nnls

__all__ = ["FallingMotion", "falling_applies", "falling_motion"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FallingMotion(Record):
    """The start of the fall (module docstring), in the grasp's units, about its reference point.

    ``acceleration`` the twist acceleration ``(dv/dt, dw/dt)`` (at rest, the acceleration of the
    reference point's material point and the angular acceleration); ``direction`` it as a unit
    vector in the kinetic-energy metric (``direction^T M direction = 1``, the initial velocity's
    direction); ``contact_forces`` c at the start of the fall; ``staying_contacts`` (normal
    acceleration 0) and ``breaking_contacts`` (separating); ``normal_accelerations`` ``W_n^T a``.
    """

    acceleration: FloatArray
    direction: FloatArray
    contact_forces: FloatArray
    normal_accelerations: FloatArray
    staying_contacts: tuple[int, ...]
    breaking_contacts: tuple[int, ...]
    message: str = ""


def falling_applies(grasp: Grasp) -> str | None:
    """None when the falling motion can be computed for ``grasp`` (gravity with inertia, hand at
    rest in the normal directions), else why not."""
    if grasp.gravity is None or grasp.gravity.inertia is None:
        return "needs gravity with mass and inertia (gravity.inertia)"
    if np.any(grasp.hand_normal_velocity):
        return "needs the hand at rest (J_n theta_dot = 0)"
    return None


def falling_motion(grasp: Grasp) -> FallingMotion:
    """The initial acceleration of ``grasp``'s object released from rest with the hand at rest,
    by Gauss's principle of least constraint (module docstring). Any grasp with gravity and
    inertia may be given; for a stable one the answer is ``a = 0`` (it stays)."""
    grasp = as_grasp(grasp)
    why = falling_applies(grasp)
    if why is not None:
        raise GraspInputError("gravity.inertia" if "inertia" in why else "hand_normal_velocity", why)
    gv = grasp.gravity
    assert gv is not None
    dim = grasp.dimension
    ref = grasp.reference_point if grasp.reference_point is not None else np.zeros(dim)
    shift = wrench_shift(gv.center_of_mass - ref)  # wrenches about the reference -> about the com
    w = shift @ grasp.wrench_matrix
    g = shift @ grasp.external_wrench
    mass = gv.mass_matrix(gv.center_of_mass)
    assert mass is not None
    chol = np.linalg.cholesky(mass)
    b = np.linalg.solve(chol, w)
    y0 = np.linalg.solve(chol, g)
    tol = grasp.tolerances
    # min |y0 + B c| over c >= 0: scipy's NNLS of B c ~ -y0
    c, _ = nnls(b, -y0, max_iter=tol.nnls_iterations_per_variable * sum(b.shape))
    y = y0 + b @ c
    y = np.where(np.abs(y) <= tol.roundoff * (float(np.linalg.norm(y0)) or 1.0), 0.0, y)
    accel = shift.T @ np.linalg.solve(chol.T, y)  # at rest the twist acceleration maps as a twist does
    # normal accelerations and forces below the tolerances (relative to the problem's sizes) are 0
    normal = grasp.wrench_matrix.T @ accel
    lengths = np.linalg.norm(grasp.wrench_matrix, axis=0)
    normal = np.where(np.abs(normal) <= tol.feasibility * lengths * float(np.linalg.norm(accel)), 0.0, normal) + 0.0
    c = np.where(c <= tol.roundoff * (float(np.linalg.norm(g)) or 1.0), 0.0, c) + 0.0
    breaking = tuple(int(i) for i in np.flatnonzero(normal > 0))
    staying = tuple(int(i) for i in np.flatnonzero(normal <= 0))
    energy = float(accel @ grasp.mass_matrix @ accel) if grasp.mass_matrix is not None else 0.0
    direction = accel / np.sqrt(energy) if energy > 0 else np.zeros_like(accel)
    if energy > 0:
        msg = (f"Gauss's principle (frictionless contacts): {len(staying)} contact(s) stay, "
               f"{len(breaking)} break")
    else:
        msg = "no acceleration: the contacts hold the object at rest (an equilibrium exists)"
    return FallingMotion(accel + 0.0, direction + 0.0, c, normal, staying, breaking, msg)
