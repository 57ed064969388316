"""Quasi-static manipulation of a planar convex polygon by a planar hand.

* :mod:`.scene` - the scene model (:class:`Scene`); scene files are read and written by
  :mod:`quasigrasp.files.scene_file`;
* :mod:`.simulate` - the time stepping (:func:`simulate`);
* :mod:`.result` - :class:`SimulationResult`, :class:`SimulationStep`.

The second-order check of indeterminate steps is :mod:`quasigrasp.motion.second_order`, the
contact kinematics :mod:`quasigrasp.hand.kinematics`, the paper's study on random polygons
:mod:`quasigrasp.reproduction.study`.
"""

from .result import SimulationResult, SimulationStep
from .scene import Scene, polygon_inertia
from .simulate import integrate_twist, simulate

__all__ = [
    "Scene",
    "SimulationResult",
    "SimulationStep",
    "integrate_twist",
    "polygon_inertia",
    "simulate",
]
