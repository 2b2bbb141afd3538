"""The 3-DoF coxa/femur/tibia leg of the hexapod and titan8.

A coxa joint yaws about z at the hip, then a femur and a tibia joint pitch about the leg's y
axis (positive femur lifts the femur, positive tibia folds the knee down). In the zero pose
the coxa and femur point radially out and the tibia points straight down. Lengths in m,
angles in rad, points in the base frame (x forward, y left, z up).
"""

import dataclasses
import functools
import math

import numpy as np

from legbot.legs.common import (UnreachableError, check_limits, check_tactile, chain, close, foot_below,
                                link_roles)

ROLES = ("coxa", "femur", "tibia")

# The joint axes (in the joint frame) that the analytic IK assumes, per joint role.
AXES = {"coxa": (0.0, 0.0, 1.0), "femur": (0.0, -1.0, 0.0), "tibia": (0.0, 1.0, 0.0)}


@dataclasses.dataclass(frozen=True)
class CoxaFemurTibiaLeg:
    """One coxa/femur/tibia leg.

    ``hip_xyz`` is the coxa joint origin (m), ``hip_yaw`` the coxa direction at zero coxa angle
    (rad from +x towards +y), ``lengths`` (coxa, femur, tibia) in m, the tibia measured to the
    foot link origin (the centre of the foot sphere). ``neutral_foot_xyz`` is that foot point in
    neutral stance (m). ``limits`` are the three joints' JointLimit.
    """

    name: str
    joints: tuple
    foot_link: str
    tactile_link: str | None
    hip_xyz: tuple
    hip_yaw: float
    lengths: tuple
    neutral_foot_xyz: tuple
    limits: tuple
    link_roles: dict = dataclasses.field(default_factory=dict, compare=False)
    kind: str = "coxa_femur_tibia"

    def fk(self, q):
        """Foot point (m, base frame) for joint angles ``q`` = (coxa, femur, tibia) in rad."""
        q_coxa, q_femur, q_tibia = q
        coxa, femur, tibia = self.lengths
        radial = coxa + femur * math.cos(q_femur) + tibia * math.sin(q_femur - q_tibia)
        height = femur * math.sin(q_femur) - tibia * math.cos(q_femur - q_tibia)
        yaw = self.hip_yaw + q_coxa
        x, y, z = self.hip_xyz
        return np.array([x + radial * math.cos(yaw), y + radial * math.sin(yaw), z + height])

    def ik(self, foot_xyz):
        """Joint angles (coxa, femur, tibia) in rad putting the foot point at ``foot_xyz``.

        ``foot_xyz`` is in the base frame (m). The knee-up solution is returned. Raises
        UnreachableError when the target is out of reach or needs a joint beyond its limits.
        """
        coxa, femur, tibia = self.lengths
        hx, hy, hz = self.hip_xyz
        shortest, longest, f2t2, f2, t2, two_f, two_ft, bounds = self._ik_constants
        fx, fy, fz = foot_xyz
        fx, fy, fz = float(fx), float(fy), float(fz)
        dx, dy, dz = fx - hx, fy - hy, fz - hz
        horizontal = math.hypot(dx, dy)
        if horizontal < 1e-6:
            raise UnreachableError(f"{self._where(fx, fy, fz)} lies on the coxa axis")
        q_coxa = math.remainder(math.atan2(dy, dx) - self.hip_yaw, math.tau)
        radial = horizontal - coxa
        reach = math.hypot(radial, dz)
        if not shortest <= reach <= longest:
            raise UnreachableError(f"{self._where(fx, fy, fz)} is {reach:.3f} m from the femur joint; the leg "
                                   f"reaches {abs(femur - tibia):.3f}-{femur + tibia:.3f} m")
        r2 = reach ** 2
        knee = math.acos(min(1.0, max(-1.0, (f2t2 - r2) / two_ft)))
        lift = math.acos(min(1.0, max(-1.0, (f2 + r2 - t2) / (two_f * reach))))
        q = (q_coxa, math.atan2(dz, radial) + lift, math.pi / 2 - knee)
        for angle, (lower, upper) in zip(q, bounds):
            if not lower <= angle <= upper:
                check_limits(self, q, self._where(fx, fy, fz))  # raises, naming the joint
        return q

    @functools.cached_property
    def _ik_constants(self):
        # the terms of ik() that depend on the leg only, each computed as ik() wrote it before:
        # reach bounds, f^2 + t^2, f^2, t^2, 2 f, 2 f t, and the joint limits with
        # JointLimit.contains' tolerance
        _, femur, tibia = self.lengths
        bounds = tuple((limit.lower - 1e-9, limit.upper + 1e-9) for limit in self.limits)
        return (abs(femur - tibia) - 1e-9, femur + tibia + 1e-9, femur ** 2 + tibia ** 2, femur ** 2,
                tibia ** 2, 2 * femur, 2 * femur * tibia, bounds)

    def _where(self, fx, fy, fz):
        # the error messages' subject, formatted only when a target fails
        return f"leg {self.name}: foot target ({fx:.3f}, {fy:.3f}, {fz:.3f}) m"


def build(spec, where, urdf, base_link, problems):
    """A CoxaFemurTibiaLeg from one card entry, checking the URDF has the layout the IK assumes."""
    joints = chain(spec, ROLES, where, urdf, base_link, problems)
    if joints is None:
        return None
    for role, joint in zip(ROLES, joints):
        xyz, rpy = urdf.origin(joint)
        straight = role == "coxa" or close(xyz[1:], (0, 0)) and close(rpy, (0, 0, 0))
        if not close(urdf.axis(joint), AXES[role]) or not straight:
            problems.append(f"{where}.{role}: joint {joint.get('name')!r} must have axis {AXES[role]}, "
                            f"offset along x only; found axis {urdf.axis(joint)}, origin {xyz} rpy {rpy}")
            return None
    foot_xyz = foot_below(spec, where, urdf, urdf.child(joints[-1]), problems)
    if foot_xyz is None or not check_tactile(spec, where, urdf, joints, problems):
        return None
    hip_xyz, hip_rpy = urdf.origin(joints[0])
    return CoxaFemurTibiaLeg(
        name=spec.name, joints=tuple(getattr(spec, role) for role in ROLES), foot_link=spec.foot_link,
        tactile_link=spec.tactile_link, hip_xyz=hip_xyz, hip_yaw=hip_rpy[2],
        # the coxa length is the femur joint's offset, the femur length the tibia joint's
        lengths=(urdf.origin(joints[1])[0][0], urdf.origin(joints[2])[0][0], -foot_xyz[2]),
        neutral_foot_xyz=tuple(spec.neutral_foot_xyz), limits=tuple(urdf.limit(j) for j in joints),
        link_roles=link_roles(joints, ROLES, urdf, spec))
