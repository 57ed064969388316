"""The planar hand: fingers (serial revolute chains), a palm, the grasp Jacobian J_n and
the contacts the hand makes with a polygonal object."""

from .chain import Finger, Palm, PlanarHand, joint_torques, normal_jacobian_from_point_jacobians
from .contacts import HandContact, find_contacts, grasp_from_contacts

__all__ = [
    "Finger",
    "HandContact",
    "Palm",
    "PlanarHand",
    "find_contacts",
    "grasp_from_contacts",
    "joint_torques",
    "normal_jacobian_from_point_jacobians",
]
