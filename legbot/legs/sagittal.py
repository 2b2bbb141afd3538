"""The 3-DoF sagittal leg of HyQ and cat-like quadrupeds: hip abduction, hip and knee flexion.

A hip abduction/adduction joint (``haa``) rolls the leg about the base's x axis at the hip;
the hip flexion/extension joint (``hfe``) sits at a fixed offset from it (typically sideways)
and pitches the thigh about y; the knee flexion/extension joint (``kfe``) at the thigh's end
pitches the shin about y. In the zero pose thigh and shin hang straight down (-z), and a
positive pitch swings the leg's lower end backwards (-x), as a rotation about +y does. Lengths
in m, angles in rad, points in the base frame (x forward, y left, z up).

Both knee bends reach the same foot point; ``ik`` returns the one the knee joint's limits
allow, so a card describes front knees pointing backwards and hind knees forwards ("><") by
its URDF limits alone.
"""

import dataclasses
import math

import numpy as np

from legbot.legs.common import UnreachableError, check_limits, check_tactile, chain, close, foot_below, link_roles

ROLES = ("haa", "hfe", "kfe")
AXES = {"haa": (1.0, 0.0, 0.0), "hfe": (0.0, 1.0, 0.0), "kfe": (0.0, 1.0, 0.0)}
LINK_ROLES = ("hip", "thigh", "shin")


@dataclasses.dataclass(frozen=True)
class SagittalLeg:
    """One hip-abduction / hip-flexion / knee-flexion leg.

    ``hip_xyz`` is the haa joint origin (m, base frame), ``hfe_offset`` the hfe joint's origin
    in the haa frame (m), ``lengths`` (thigh, shin) in m: hfe to kfe and kfe to the foot point
    (the centre of the foot sphere). ``neutral_foot_xyz``: the foot point in neutral stance (m).
    """

    name: str
    joints: tuple
    foot_link: str
    tactile_link: str | None
    hip_xyz: tuple
    hfe_offset: tuple
    lengths: tuple
    neutral_foot_xyz: tuple
    limits: tuple
    link_roles: dict = dataclasses.field(default_factory=dict, compare=False)
    kind: str = "sagittal"

    def fk(self, q):
        """Foot point (m, base frame) for joint angles ``q`` = (haa, hfe, kfe) in rad."""
        q_haa, q_hfe, q_kfe = q
        thigh, shin = self.lengths
        ox, oy, oz = self.hfe_offset
        x = ox - thigh * math.sin(q_hfe) - shin * math.sin(q_hfe + q_kfe)
        z = oz - thigh * math.cos(q_hfe) - shin * math.cos(q_hfe + q_kfe)
        c, s = math.cos(q_haa), math.sin(q_haa)
        hx, hy, hz = self.hip_xyz
        return np.array([hx + x, hy + c * oy - s * z, hz + s * oy + c * z])

    def knee_xyz(self, q):
        """Knee (kfe joint) point (m, base frame) for joint angles ``q`` = (haa, hfe, kfe) in rad."""
        q_haa, q_hfe, _ = q
        ox, oy, oz = self.hfe_offset
        x = ox - self.lengths[0] * math.sin(q_hfe)
        z = oz - self.lengths[0] * math.cos(q_hfe)
        c, s = math.cos(q_haa), math.sin(q_haa)
        hx, hy, hz = self.hip_xyz
        return np.array([hx + x, hy + c * oy - s * z, hz + s * oy + c * z])

    def ik(self, foot_xyz):
        """Joint angles (haa, hfe, kfe) in rad putting the foot point at ``foot_xyz`` (m, base frame).

        The foot stays below the hfe joint. Raises UnreachableError when the target is out of
        reach or no knee bend keeps every joint within its limits.
        """
        thigh, shin = self.lengths
        ox, oy, oz = self.hfe_offset
        hx, hy, hz = self.hip_xyz
        fx, fy, fz = (float(v) for v in foot_xyz)
        where = f"leg {self.name}: foot target ({fx:.3f}, {fy:.3f}, {fz:.3f}) m"
        py, pz = fy - hy, fz - hz
        # Rolling about x keeps the lateral offset oy; the rest of the y-z distance is the leg's depth.
        depth_sq = py * py + pz * pz - oy * oy
        if depth_sq <= 1e-12:
            raise UnreachableError(f"{where} is within the hip's lateral offset {abs(oy):.3f} m of the haa axis")
        z_leg = -math.sqrt(depth_sq)
        q_haa = math.remainder(math.atan2(pz, py) - math.atan2(z_leg, oy), math.tau)
        sx, sz = fx - hx - ox, z_leg - oz
        reach = math.hypot(sx, sz)
        if not abs(thigh - shin) - 1e-9 <= reach <= thigh + shin + 1e-9:
            raise UnreachableError(f"{where} is {reach:.3f} m from the hfe joint; the leg reaches "
                                   f"{abs(thigh - shin):.3f}-{thigh + shin:.3f} m")
        cos_knee = (reach * reach - thigh * thigh - shin * shin) / (2 * thigh * shin)
        bend = math.acos(min(1.0, max(-1.0, cos_knee)))
        candidates = []
        for q_kfe in (bend, -bend):
            q_hfe = math.atan2(-sx, -sz) - math.atan2(shin * math.sin(q_kfe), thigh + shin * math.cos(q_kfe))
            candidates.append((q_haa, math.remainder(q_hfe, math.tau), q_kfe))
        for q in candidates:
            if all(limit.contains(angle) for angle, limit in zip(q, self.limits)):
                return q
        # Neither bend fits: name the joint that breaks its limits on the bend the knee allows.
        allowed = [q for q in candidates if self.limits[2].contains(q[2])]
        check_limits(self, (allowed or candidates)[0], where)


    def reaches(self, feet_xyz):
        """Per foot point of ``feet_xyz`` (K, 3) m, base frame: whether ``ik`` finds joint angles
        for it. The same tests as ``ik``, on all points in one numpy pass."""
        thigh, shin = self.lengths
        ox, oy, oz = self.hfe_offset
        hx, hy, hz = self.hip_xyz
        feet = np.asarray(feet_xyz, dtype=float).reshape(-1, 3)
        py, pz = feet[:, 1] - hy, feet[:, 2] - hz
        depth_sq = py * py + pz * pz - oy * oy
        ok = depth_sq > 1e-12
        z_leg = -np.sqrt(np.where(ok, depth_sq, 1.0))
        q_haa = _remainder(np.arctan2(pz, py) - np.arctan2(z_leg, oy))
        sx, sz = feet[:, 0] - hx - ox, z_leg - oz
        reach = np.hypot(sx, sz)
        ok &= (abs(thigh - shin) - 1e-9 <= reach) & (reach <= thigh + shin + 1e-9)
        cos_knee = (reach * reach - thigh * thigh - shin * shin) / (2 * thigh * shin)
        bend = np.arccos(np.clip(cos_knee, -1.0, 1.0))
        fits = np.zeros(len(feet), dtype=bool)
        for q_kfe in (bend, -bend):
            q_hfe = _remainder(np.arctan2(-sx, -sz) - np.arctan2(shin * np.sin(q_kfe), thigh + shin * np.cos(q_kfe)))
            fits |= np.all([(limit.lower - 1e-9 <= q) & (q <= limit.upper + 1e-9)
                            for q, limit in zip((q_haa, q_hfe, q_kfe), self.limits)], axis=0)
        return ok & fits


def _remainder(angle):
    """math.remainder(angle, tau) of angles (rad) within [-2 pi, 2 pi], exactly (a subtraction
    of tau from an angle in (pi, 2 pi] is exact)."""
    return np.where(angle > math.pi, angle - math.tau, np.where(angle < -math.pi, angle + math.tau, angle))


def build(spec, where, urdf, base_link, problems):
    """A SagittalLeg from one card entry, checking the URDF has the layout the IK assumes."""
    joints = chain(spec, ROLES, where, urdf, base_link, problems)
    if joints is None:
        return None
    for role, joint in zip(ROLES, joints):
        xyz, rpy = urdf.origin(joint)
        along_leg = role != "kfe" or close(xyz[:2], (0, 0))
        if not close(urdf.axis(joint), AXES[role]) or not close(rpy, (0, 0, 0)) or not along_leg:
            problems.append(f"{where}.{role}: joint {joint.get('name')!r} must have axis {AXES[role]} and no "
                            f"rotation{', offset along -z only' if role == 'kfe' else ''}; found axis "
                            f"{urdf.axis(joint)}, origin {xyz} rpy {rpy}")
            return None
    foot_xyz = foot_below(spec, where, urdf, urdf.child(joints[-1]), problems)
    if foot_xyz is None or not check_tactile(spec, where, urdf, joints, problems):
        return None
    return SagittalLeg(
        name=spec.name, joints=tuple(getattr(spec, role) for role in ROLES), foot_link=spec.foot_link,
        tactile_link=spec.tactile_link, hip_xyz=urdf.origin(joints[0])[0], hfe_offset=urdf.origin(joints[1])[0],
        lengths=(-urdf.origin(joints[2])[0][2], -foot_xyz[2]), neutral_foot_xyz=tuple(spec.neutral_foot_xyz),
        limits=tuple(urdf.limit(j) for j in joints), link_roles=link_roles(joints, LINK_ROLES, urdf, spec))
