"""Friction: the paper's future work.

* :mod:`.cones`: Coulomb friction cones (planar exact, spatial inscribed pyramids) and their wrenches;
* :mod:`.closure`: force closure with friction, its LP measure and ``min_friction``;
* :mod:`.quality`: the Ferrari-Canny L1 quality epsilon (qhull);
* :mod:`.bound`: the friction bound of a frictionless prediction (the paper's future work);
* :mod:`.summary`: the ``friction`` section of ``analyze``.

Every analysis here reads the grasp's ``mu`` (:class:`quasigrasp.Grasp`); a grasp without it is
frictionless and the paper's analyses are unchanged.
"""

from .bound import FrictionBoundResult, friction_bound
from .closure import FrictionalClosureResult, frictional_closure, min_friction
from .cones import ContactCones, contact_cones, friction_coefficients, has_friction, tangent_bases
from .quality import FerrariCannyResult, ferrari_canny

__all__ = [
    "ContactCones",
    "FerrariCannyResult",
    "FrictionBoundResult",
    "FrictionalClosureResult",
    "contact_cones",
    "ferrari_canny",
    "friction_bound",
    "friction_coefficients",
    "frictional_closure",
    "has_friction",
    "min_friction",
    "tangent_bases",
]
