"""Leg kinds: the joint layouts a robot card can describe, each with its own analytic kinematics.

Every leg object, whatever its kind, offers the same interface to the locomotion layer:
``name``, ``kind``, ``joints`` (position-controlled joint names in the kind's role order),
``limits`` (a JointLimit per joint), ``foot_link``, ``tactile_link``, ``hip_xyz``,
``neutral_foot_xyz``, ``link_roles`` (URDF link name -> role such as "tibia" or "shin"),
``fk(q)`` and ``ik(foot_xyz)``. Callers never branch on the robot or the kind.

A kind is a module with ``ROLES`` (the card fields naming its joints, in order) and
``build(spec, where, urdf, base_link, problems)`` returning a leg or None after recording
every problem. Register a new kind in LEG_KINDS.
"""

from legbot.legs import coxa_femur_tibia, sagittal, wheeled
from legbot.legs.common import JointLimit, UnreachableError

LEG_KINDS = {
    "coxa_femur_tibia": coxa_femur_tibia,
    "sagittal": sagittal,
    "wheeled": wheeled,
}

__all__ = ["LEG_KINDS", "JointLimit", "UnreachableError"]
