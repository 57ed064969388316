"""The contact record shared by the planar and spatial geometry modules.

A :class:`Contact` is one point of contact between the object and something pushing on it
(a fingertip, a link, the palm, another polygon). Its ``normal`` follows the package
convention (README, "Grasp files"): a unit vector pointing INTO the object, the direction of the contact
force on the object; the point lies on the object's surface, in world coordinates.

``gap`` is the signed distance between the two bodies along the normal: positive when they
are apart, zero when touching, negative when they interpenetrate. A contact is only
reported when ``gap <= tol``; ``gap < -tol`` marks a penetration deeper than the tolerance
(:attr:`Contact.penetrating`), which a caller building a grasp should treat as an error.

A sharp feature touching a sharp feature (a point fingertip on a polygon vertex, two
vertices touching, a fingertip exactly on a polyhedron's edge) has no unique normal: the
paper's C-functions leave the contact direction undefined there. Such a contact is
reported with ``ambiguous=True``, ``normal=None`` and ``normal_cone``: rows that span (by
non-negative combinations) every admissible inward normal. Pick one and call
:meth:`Contact.resolved`; nothing here guesses.

>>> c = Contact(point=np.array([0.0, 0.0]), normal=np.array([0.0, 1.0]), kind="edge",
...             feature=0, gap=0.0)
>>> c.penetrating, c.ambiguous
(False, False)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import GEOMETRY_TOLERANCES
from ..validation import GraspInputError, as_vector

__all__ = ["DEFAULT_CONTACT_TOLERANCE", "Contact"]

FloatArray = NDArray[np.float64]

#: Default geometric contact tolerance (a length, in the units of the geometry): a gap of at
#: most this counts as contact, a penetration deeper than this is flagged
#: (:attr:`quasigrasp.tolerances.GeometryTolerances.contact`).
DEFAULT_CONTACT_TOLERANCE = GEOMETRY_TOLERANCES.contact

_CONE_SLACK = GEOMETRY_TOLERANCES.cone  # relative slack when testing a chosen normal against a normal cone


@dataclass(frozen=True, eq=False)
class Contact:
    """One contact on the object: point, inward unit normal, feature and gap.

    ``kind`` names the object's feature touched: ``"edge"`` or ``"vertex"`` (planar),
    ``"face"``, ``"edge"`` or ``"vertex"`` (spatial). ``feature`` is its index on the object
    (edge i joins vertex i to vertex i+1 of a polygon). ``other_kind``/``other_feature``
    name the feature of the other body when it is a polygon or a palm, else ``None``.
    ``tolerance`` is the ``tol`` the contact was found with.
    """

    point: FloatArray
    normal: FloatArray | None
    kind: str
    feature: int
    gap: float
    ambiguous: bool = False
    normal_cone: FloatArray | None = None
    other_kind: str | None = None
    other_feature: int | None = None
    tolerance: float = DEFAULT_CONTACT_TOLERANCE

    def __post_init__(self) -> None:
        # float copies, read-only, with -0.0 shown as 0.0
        for name in ("point", "normal", "normal_cone"):
            value = getattr(self, name)
            if value is not None:
                arr = np.array(value, dtype=float) + 0.0
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)
        object.__setattr__(self, "gap", float(self.gap))

    @property
    def penetrating(self) -> bool:
        """True when the bodies interpenetrate by more than the tolerance (``gap < -tol``)."""
        return self.gap < -self.tolerance

    @property
    def dimension(self) -> int:
        return int(np.asarray(self.point).shape[0])

    def admits(self, normal: Any) -> bool:
        """Whether ``normal`` is an admissible inward normal (in the cone, or equal to it)."""
        n = as_vector(normal, "normal", length=self.dimension)
        length = float(np.linalg.norm(n))
        if length == 0.0:
            return False
        n = n / length
        if self.normal_cone is None:
            return self.normal is not None and bool(np.dot(n, self.normal) > 1.0 - _CONE_SLACK)
        return _in_cone(n, np.asarray(self.normal_cone))

    def resolved(self, normal: Any) -> Contact:
        """A copy with a chosen ``normal`` (from the normal cone of an ambiguous contact).

        >>> cone = np.array([[0.0, 1.0], [1.0, 0.0]])
        >>> c = Contact(np.zeros(2), None, "vertex", 2, 0.0, ambiguous=True, normal_cone=cone)
        >>> c.resolved([1, 1]).normal
        array([0.70710678, 0.70710678])
        """
        n = as_vector(normal, "normal", length=self.dimension)
        length = float(np.linalg.norm(n))
        if length == 0.0:
            raise GraspInputError("normal", "is zero")
        if not self.admits(n):
            raise GraspInputError("normal", "is outside the contact's cone of admissible normals")
        return replace(self, normal=n / length, ambiguous=False)


def _in_cone(n: FloatArray, generators: FloatArray) -> bool:
    """Whether the unit vector ``n`` is a non-negative combination of the rows ``generators``."""
    if generators.shape[0] == 0:
        return False
    if generators.shape[1] == 2 and generators.shape[0] == 2:
        a, b = generators
        cross_ab = a[0] * b[1] - a[1] * b[0]
        ca = a[0] * n[1] - a[1] * n[0]
        nb = n[0] * b[1] - n[1] * b[0]
        if abs(cross_ab) <= _CONE_SLACK:  # a single ray (or a degenerate pair)
            return bool(np.dot(n, a) > 1.0 - _CONE_SLACK or np.dot(n, b) > 1.0 - _CONE_SLACK)
        sign = np.sign(cross_ab)
        return bool(sign * ca >= -_CONE_SLACK and sign * nb >= -_CONE_SLACK)
    from scipy.optimize import nnls

    _, residual = nnls(generators.T, n)
    return bool(residual <= GEOMETRY_TOLERANCES.cone_residual)
