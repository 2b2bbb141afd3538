"""The 5-DoF wheeled leg of CENTAURO-like robots: hip yaw, hip pitch, knee pitch, ankle pitch,
ankle yaw (steering) and a continuously turning, velocity-controlled wheel.

Layout (checked against the URDF): ``hip_yaw`` turns the leg about the base's z axis at the
hip; ``hip_pitch`` sits at a fixed offset from it and pitches the thigh about y; ``knee_pitch``
at (0, oy, -thigh) and ``ankle_pitch`` at (0, oy, -shank) pitch about y, so every lateral offset
adds up along the pitch axes and the leg is planar in the hip-yaw frame; ``ankle_yaw`` at
(0, 0, -ankle) turns the wheel fork about its z axis; the ``wheel`` (continuous, about y) at
(0, 0, -fork) below it. The foot link is fixed to the fork at the wheel's ground-contact point
(wheel centre minus the wheel radius), straight below the steering axis.

Kinematics (lengths m, angles rad, points in the base frame x forward, y left, z up): the
contact point does not depend on the steering or wheel angle. ``ik`` keeps the steering axis
vertical (ankle pitch = -(hip pitch + knee)) and points the wheel along ``heading`` (rad, base
frame; 0 rolls along +x) with the ankle yaw. Of the two hip yaws it prefers the one that has the
wheel ahead of the hip pitch in the leg's plane, of the two knee bends the knee ahead of the
hip-ankle line (knee > 0), and takes the others when the limits demand it.
"""

import dataclasses
import math

import numpy as np

from legbot.legs.common import UnreachableError, check_limits, check_tactile, chain, close, foot_offset, link_roles

ROLES = ("hip_yaw", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_yaw", "wheel")
JOINT_ROLES = ROLES[:5]
AXES = {"hip_yaw": (0.0, 0.0, 1.0), "hip_pitch": (0.0, 1.0, 0.0), "knee_pitch": (0.0, 1.0, 0.0),
        "ankle_pitch": (0.0, 1.0, 0.0), "ankle_yaw": (0.0, 0.0, 1.0), "wheel": (0.0, 1.0, 0.0)}
LINK_ROLES = ("hip", "thigh", "shank", "ankle", "fork", "wheel")
JUMP_RAD = 0.3  # rad: a joint moving more than this between two close foot points flips its IK branch


@dataclasses.dataclass(frozen=True)
class WheeledLeg:
    """One hip-yaw / hip-pitch / knee / ankle-pitch / ankle-yaw leg ending in a wheel.

    ``hip_xyz``: hip-yaw joint origin (m, base frame). ``pitch_offset``: the hip-pitch joint's
    origin in the hip-yaw frame (m). ``lateral_m``: the sum of the y offsets of hip pitch, knee
    and ankle pitch (m, hip-yaw frame). ``lengths``: (thigh, shank, ankle pitch to contact
    point) in m. ``wheel_radius_m``: wheel radius (m). ``joints``: the five position-controlled
    joints in role order; ``wheel_joint``: the velocity-controlled wheel joint.
    """

    name: str
    joints: tuple
    wheel_joint: str
    foot_link: str
    wheel_link: str
    tactile_link: str | None
    hip_xyz: tuple
    pitch_offset: tuple
    lateral_m: float
    lengths: tuple
    wheel_radius_m: float
    neutral_foot_xyz: tuple
    limits: tuple
    link_roles: dict = dataclasses.field(default_factory=dict, compare=False)
    kind: str = "wheeled"

    def fk(self, q):
        """Contact point (m, base frame) for ``q`` = (hip_yaw, hip_pitch, knee, ankle_pitch,
        ankle_yaw) in rad; the ankle yaw does not move the point."""
        q_yaw, q_hip, q_knee, q_ankle = (float(v) for v in q[:4])
        thigh, shank, lower = self.lengths
        ox, _, oz = self.pitch_offset
        x = ox - thigh * math.sin(q_hip) - shank * math.sin(q_hip + q_knee) - lower * math.sin(q_hip + q_knee + q_ankle)
        z = oz - thigh * math.cos(q_hip) - shank * math.cos(q_hip + q_knee) - lower * math.cos(q_hip + q_knee + q_ankle)
        c, s = math.cos(q_yaw), math.sin(q_yaw)
        hx, hy, hz = self.hip_xyz
        return np.array([hx + c * x - s * self.lateral_m, hy + s * x + c * self.lateral_m, hz + z])

    def ik(self, foot_xyz, heading=0.0, near=None):
        """Joint angles (hip_yaw, hip_pitch, knee, ankle_pitch, ankle_yaw) in rad putting the
        contact point at ``foot_xyz`` (m, base frame) with the steering axis vertical and the
        wheel rolling along ``heading`` (rad, base frame; None: steering at 0, for a lifted wheel
        whose heading does not matter). With ``near`` (the current angles)
        the solution closest to it is taken, so a moving foot never jumps between branches.

        Raises UnreachableError when the point is out of reach or no solution keeps every
        joint within its limits.
        """
        thigh, shank, lower = self.lengths
        ox, _, oz = self.pitch_offset
        hx, hy, hz = self.hip_xyz
        fx, fy, fz = (float(v) for v in foot_xyz)
        where = f"leg {self.name}: wheel contact target ({fx:.3f}, {fy:.3f}, {fz:.3f}) m"
        dx, dy = fx - hx, fy - hy
        radial = math.hypot(dx, dy)
        if radial <= abs(self.lateral_m) + 1e-9:
            raise UnreachableError(f"{where} is within the leg's lateral offset {abs(self.lateral_m):.3f} m "
                                   f"of the hip-yaw axis")
        # the lateral offset stays fixed in the hip-yaw frame: r sin(phi - yaw) = lateral
        phi, tilt = math.atan2(dy, dx), math.asin(self.lateral_m / radial)
        # first the hip yaw that turns the leg's plane towards the wheel (the wheel ahead of the hip
        # pitch, the front legs' layout mirrored on the rear ones: most room to lift), then the smaller
        yaws = sorted((math.remainder(phi - tilt, math.tau), math.remainder(phi - math.pi + tilt, math.tau)),
                      key=lambda yaw: (math.cos(yaw) * dx + math.sin(yaw) * dy < 0, abs(yaw)))
        candidates, too_far = [], None
        for q_yaw in yaws:
            forward = math.cos(q_yaw) * dx + math.sin(q_yaw) * dy
            sx, sz = forward - ox, fz - hz - oz + lower  # the ankle-pitch joint, from the hip pitch
            reach = math.hypot(sx, sz)
            if not abs(thigh - shank) - 1e-9 <= reach <= thigh + shank + 1e-9:
                too_far = too_far or (f"{where} puts the ankle {reach:.3f} m from the hip pitch; the leg "
                                      f"reaches {abs(thigh - shank):.3f}-{thigh + shank:.3f} m")
                continue
            cos_knee = (reach * reach - thigh * thigh - shank * shank) / (2 * thigh * shank)
            bend = math.acos(min(1.0, max(-1.0, cos_knee)))
            for q_knee in (bend, -bend):
                q_hip = math.atan2(-sx, -sz) - math.atan2(shank * math.sin(q_knee), thigh + shank * math.cos(q_knee))
                q_hip = math.remainder(q_hip, math.tau)
                q_steer = 0.0 if heading is None else math.remainder(heading - q_yaw, math.tau)
                candidates.append((q_yaw, q_hip, q_knee, -(q_hip + q_knee), q_steer))
        bounds = [(limit.lower - 1e-9, limit.upper + 1e-9) for limit in self.limits]
        valid = [q for q in candidates if all(lo <= a <= hi for a, (lo, hi) in zip(q, bounds))]
        if valid:
            if near is not None:
                return min(valid, key=lambda q: sum((a - b) ** 2 for a, b in zip(q[:4], near[:4])))
            return valid[0]
        if not candidates:
            raise UnreachableError(too_far)
        check_limits(self, candidates[0], where)

    def track(self, points, near, max_jump=JUMP_RAD):
        """The joint angles (n, 5) along ``points`` (m, base frame, consecutive points close
        together) following one IK branch from ``near`` (steering ignored), or None where the leg
        cannot follow: a point out of reach, or the nearest solution within the limits more than
        ``max_jump`` rad away on some joint (a flip between branches, e.g. of the knee). Point by
        point this is ``ik(point, heading=None, near=previous)``, evaluated on all points at once."""
        tracks = track_paths([(self, points, near)], max_jump)
        return tracks.path(0) if tracks.followed(0) else None

    def roll_heading(self, hip_yaws, direction):
        """The heading (rad, base frame) of a wheel rolling along ``direction`` (rad) or its
        reverse whose steering stays inside the ankle-yaw limits at every hip yaw of
        ``hip_yaws`` (rad), the one with more room first; None if neither does."""
        limit = self.limits[4]
        best = None
        # the steering turns continuously: unwrap the hip yaw along the roll before comparing with the limits
        unwrapped = [hip_yaws[0]]
        for yaw in hip_yaws[1:]:
            unwrapped.append(unwrapped[-1] + math.remainder(yaw - unwrapped[-1], math.tau))
        low, high = min(unwrapped) - unwrapped[0], max(unwrapped) - unwrapped[0]
        for option in (math.remainder(direction, math.tau), math.remainder(direction + math.pi, math.tau)):
            start = math.remainder(option - unwrapped[0], math.tau)
            room = min(start - high - limit.lower, limit.upper - (start - low))
            if room >= 0 and (best is None or room > best[0]):
                best = (room, option)
        return None if best is None else best[1]

    def steering(self, q_hip_yaw, heading):
        """Ankle-yaw angle (rad) that points the wheel along ``heading`` (rad, base frame) with
        the steering axis vertical and the hip yaw at ``q_hip_yaw``."""
        return math.remainder(heading - q_hip_yaw, math.tau)


def _wrap(angles):
    """``math.remainder(angle, 2 pi)`` of an array of angles, in place (exact for |angle| < 4 pi)."""
    angles -= math.tau * np.rint(angles / math.tau)
    return angles


def _constants(leg):
    """The numbers ``ik`` computes with, as one row: hip x, y, z, pitch offset x, z, lateral
    offset, its bound, thigh, shank, lower, reach bounds, thigh^2, shank^2, 2 thigh shank."""
    thigh, shank, lower = leg.lengths
    return [*leg.hip_xyz, leg.pitch_offset[0], leg.pitch_offset[2], leg.lateral_m, abs(leg.lateral_m) + 1e-9,
            thigh, shank, lower, abs(thigh - shank) - 1e-9, thigh + shank + 1e-9, thigh * thigh, shank * shank,
            2 * thigh * shank]


def _table(legs):
    """The numbers of ``legs`` that ``branches`` computes with, remembered per tuple of legs:
    the entries of ``_constants``, then the lower and upper joint limits of the first four
    joints (rad, with the 1e-9 tolerance of ``ik``), then whether the steering may stand at 0;
    each a float (bool) when all legs share it, else an array over the legs (L,) to be indexed
    per point; and the indices of those arrays."""
    key = tuple(map(id, legs))
    if key not in _TABLES:
        bounds = np.array([[(lim.lower - 1e-9, lim.upper + 1e-9) for lim in leg.limits] for leg in legs])
        steer_ok = (bounds[:, 4, 0] <= 0.0) & (0.0 <= bounds[:, 4, 1])  # a lifted wheel's steering at 0
        rows = [*np.array([_constants(leg) for leg in legs]).T, *bounds[:, :4, :].transpose(1, 2, 0).reshape(8, -1),
                steer_ok]
        values = [row[0].item() if (row == row[0]).all() else row.copy() for row in rows]
        _TABLES[key] = (legs, values, [k for k, value in enumerate(values) if isinstance(value, np.ndarray)])
    return _TABLES[key][1:]


_TABLES = {}


def branches(legs, which, points):
    """Every IK solution of ``WheeledLeg.ik`` (steering at 0, which does not move the wheel) for
    many contact points at once, point k of leg ``legs[which[k]]``, by the same formulas:
    angles (4 joints: hip yaw, hip pitch, knee, ankle pitch; 4 branches; N points) and whether
    each branch exists within the leg's reach and joint limits (4, N). Branch 2 i + j: hip yaw
    i (0: turned towards the wheel), knee j (0: bent forward)."""
    p = np.asarray(points, float).reshape(-1, 3)
    n = len(p)
    values, varying = _table(legs)
    if varying:  # the numbers the legs do not share, per point
        values = list(values)
        for k in varying:
            values[k] = values[k][which]
    (hx, hy, hz, ox, oz, lateral, lateral_bound, thigh, shank, lower, reach_min, reach_max, tt, ss, tts,
     low0, high0, low1, high1, low2, high2, low3, high3, steer_ok) = values
    dx, dy = p[:, 0] - hx, p[:, 1] - hy
    radial = np.hypot(dx, dy)
    outside = radial > lateral_bound  # else within the lateral offset of the hip-yaw axis
    tilt = np.arcsin(lateral / np.maximum(radial, lateral_bound))
    phi = np.arctan2(dy, dx)
    yaw = np.empty((2, n))  # the two hip yaws
    np.subtract(phi, tilt, out=yaw[0])
    np.add(phi - math.pi, tilt, out=yaw[1])
    _wrap(yaw)
    sx = np.cos(yaw) * dx + np.sin(yaw) * dy - ox  # the ankle, from the hip pitch
    sz = p[:, 2] - hz - oz + lower
    reach = np.hypot(sx, sz)
    ok = (reach_min <= reach) & (reach <= reach_max)
    ok &= outside & steer_ok
    cos_knee = (reach * reach - tt - ss) / tts
    bend = np.arccos(np.minimum(np.maximum(cos_knee, -1.0), 1.0))
    base = np.arctan2(-sx, -sz)
    offset = np.arctan2(shank * np.sin(bend), thigh + shank * np.cos(bend))
    q = np.empty((4, 2, 2, n))  # [joint, hip yaw, knee forward/back, point]
    q[0] = yaw[:, None, :]
    np.subtract(base, offset, out=q[1, :, 0])
    np.add(base, offset, out=q[1, :, 1])
    _wrap(q[1])
    q[2, :, 0] = bend
    np.negative(bend, out=q[2, :, 1])
    np.add(q[1], q[2], out=q[3])
    np.negative(q[3], out=q[3])  # the steering axis vertical
    ok &= (low0 <= yaw) & (yaw <= high0)  # every joint in its limits: the hip yaw per yaw, the others per branch
    valid = (low1 <= q[1]) & (q[1] <= high1) & (low2 <= q[2]) & (q[2] <= high2) & (low3 <= q[3]) & (q[3] <= high3)
    valid &= ok[:, None, :]
    return q.reshape(4, 4, n), valid.reshape(4, n)


def reach_ranges(items, step=0.005):
    """Per (leg, y, z) of ``items`` (body frame, m), the (min, max) x that the leg reaches there
    (some IK branch of ``branches`` within the limits), scanned at ``step`` over -1 ... 1 m, NaNs
    when none; all in one IK evaluation, of the grid only where the ankle can be within thigh +
    shank of the hip pitch, 1 cm to spare (no IK branch exists elsewhere: the scan finds the same)."""
    xs, legs, parts = np.arange(-1.0, 1.0, step), {}, []
    for leg, y, z in items:
        (hx, hy, hz), (ox, _, oz), (thigh, shank, lower) = leg.hip_xyz, leg.pitch_offset, leg.lengths
        ankle = z - hz - oz + lower  # the ankle's height over the hip pitch (as WheeledLeg.ik)
        forward = abs(ox) + math.sqrt(max(0.0, (thigh + shank) ** 2 - ankle * ankle))  # farthest in the leg plane
        half = math.sqrt(max(0.0, forward * forward + leg.lateral_m ** 2 - (y - hy) ** 2)) + 0.01
        near = xs[(xs >= hx - half) & (xs <= hx + half)]
        parts.append((legs.setdefault(id(leg), (len(legs), leg))[0], near,
                      np.column_stack([near, np.full(len(near), y), np.full(len(near), z)])))
    points = np.concatenate([part[2] for part in parts])
    which = np.repeat([part[0] for part in parts], [len(part[1]) for part in parts])
    reached = branches([leg for _, leg in legs.values()], which, points)[1].any(axis=0)
    ranges, start = [], 0
    for _, near, _ in parts:
        found = near[reached[start:start + len(near)]]
        start += len(near)
        ranges.append((float(found.min()), float(found.max())) if len(found) else (math.nan, math.nan))
    return ranges


@dataclasses.dataclass
class Tracks:
    """What ``track_paths`` found: per path how many of its points the leg followed
    (``reached``; ``lengths`` when all) and the joint angles (rad) there."""

    q: np.ndarray  # (M, 4): the angles of the followed branch at every point of the concatenated paths
    starts: np.ndarray
    lengths: np.ndarray
    reached: np.ndarray

    def followed(self, k):
        """Whether the leg follows all of path ``k``."""
        return bool(self.reached[k] == self.lengths[k])

    def path(self, k):
        """(reached, 5) joint angles along the followed part of path ``k`` (steering 0)."""
        q = self.q[self.starts[k]:self.starts[k] + self.reached[k]]
        return np.concatenate([q, np.zeros((len(q), 1))], axis=1)

    def last(self, k):
        """The joint angles (5,) at the last followed point of path ``k``."""
        return np.append(self.q[self.starts[k] + self.reached[k] - 1], 0.0)


def track_paths(paths, max_jump=JUMP_RAD):
    """``WheeledLeg.track`` of many (leg, points, near) paths, of any legs, in one vectorised IK
    evaluation (``near`` None: the IK's first choice at the path's first point). Returns Tracks."""
    legs = list({id(leg): leg for leg, _, _ in paths}.values())
    index = {id(leg): k for k, leg in enumerate(legs)}
    lengths = np.array([len(points) for _, points, _ in paths], int)
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(int)
    points = np.concatenate([np.asarray(points, float).reshape(-1, 3) for _, points, _ in paths])
    nears = np.array([start_angles(leg, points, near) for leg, points, near in paths])
    return track_packed(legs, np.repeat(np.array([index[id(leg)] for leg, _, _ in paths]), lengths), points, starts,
                        lengths, nears, max_jump)


def track_packed(legs, which, points, starts, lengths, nears, max_jump=JUMP_RAD):
    """``track_paths`` of paths packed into arrays: ``points`` (N, 3) of all paths one after the
    other, point k of leg ``legs[which[k]]``, path i the ``lengths[i]`` points from ``starts[i]``
    followed from the angles ``nears[i]`` (4,). Returns Tracks."""
    return track_branches(*branches(legs, which, points), starts, lengths, nears, max_jump)


def track_branches(q, valid, starts, lengths, nears, max_jump=JUMP_RAD):
    """``track_packed`` of paths whose IK solutions ``branches`` already gave (``q``, ``valid``
    of their points one after the other)."""
    return _chase(q, valid, starts, lengths, nears, max_jump)


def start_angles(leg, points, near):
    """The first four joint angles a path starts from: ``near``, or the IK's first choice at its
    first point; NaN where there is none."""
    if near is None:
        try:
            near = leg.ik(points[0], heading=None)
        except ValueError:
            return np.full(4, np.nan)
    return np.asarray(near[:4], float)


def _chase(q, valid, starts, lengths, nears, max_jump):
    """Follow the IK branches of ``branches`` along concatenated paths as ``ik(near=previous)``
    does point by point: at each point the valid solution nearest the previous angles (at a
    path's first point: nearest ``nears[k]``), stopping where none is valid or the nearest moves
    a joint more than ``max_jump``. Vectorised on the assumption that a path stays on the branch
    it enters; point by point only from where it changes branch."""
    n = q.shape[2]
    flat = q.reshape(4, -1)  # joint angles of branch b at point i in column b n + i (taken: faster than q[:, b, i])
    entry, entry_ok = _nearest(q[:, :, starts], valid[:, starts], nears.T, max_jump)
    label = np.repeat(entry, lengths)
    before = label * n + np.arange(-1, n - 1)  # the point before on the same branch (point 0: the last, unused)
    before[0] += n
    taken, ok = _nearest(q, valid, flat.take(before, axis=1), max_jump)
    stay = (taken == label) & ok
    stay[starts] = entry_ok
    broken = np.append(np.flatnonzero(~stay), n)
    first_broken = broken[np.searchsorted(broken, starts)]
    reached = np.minimum(first_broken - starts, lengths)
    changes = (first_broken < starts + lengths) & (first_broken > starts)
    changes[changes] = ok[first_broken[changes]]  # else the leg stops there
    for k in np.flatnonzero(changes):
        i, end = int(first_broken[k]), int(starts[k] + lengths[k])
        label[i] = taken[i]  # the leg changes branch here: follow it point by point from there
        i += 1
        while i < end:
            b, b_ok = _nearest(q[:, :, i:i + 1], valid[:, i:i + 1], q[:, label[i - 1], i - 1:i], max_jump)
            if not b_ok[0]:
                break
            label[i] = b[0]
            i += 1
        reached[k] = i - starts[k]
    return Tracks(flat.take(label * n + np.arange(n), axis=1).T, starts, lengths, reached)


def _nearest(q, valid, previous, max_jump):
    """Per point, the valid branch of ``q`` (4 joints, 4 branches, N) nearest the angles
    ``previous`` (4, N), and whether it exists and moves no joint more than ``max_jump`` (NaN
    angles: never)."""
    difference = q - previous[:, None, :]
    square = difference * difference
    distance = square[0] + square[1] + square[2] + square[3]  # the squared distance, summed in joint order
    distance[~valid] = np.inf
    best = distance.argmin(axis=0)
    cols = np.arange(q.shape[2])
    jump = np.abs(difference).max(axis=0)[best, cols]  # the largest joint move to the best branch
    return best, (jump <= max_jump) & valid[best, cols]


def _check_layout(joints, where, urdf, problems):
    """Record a problem unless every joint has the axis and origin the kinematics assume."""
    for role, joint in zip(ROLES, joints):
        xyz, rpy = urdf.origin(joint)
        if role in ("knee_pitch", "ankle_pitch"):
            offset_ok = close((xyz[0],), (0,))
        elif role in ("ankle_yaw", "wheel"):
            offset_ok = close(xyz[:2], (0, 0))
        else:
            offset_ok = True
        if not close(urdf.axis(joint), AXES[role]) or not close(rpy, (0, 0, 0)) or not offset_ok:
            problems.append(f"{where}.{role}: joint {joint.get('name')!r} must have axis {AXES[role]} and no "
                            f"rotation{'' if role in ('hip_yaw', 'hip_pitch') else ', offset along y and -z only'}; "
                            f"found axis {urdf.axis(joint)}, origin {xyz} rpy {rpy}")
            return False
    return True


def _wheel_radius(urdf, link):
    """Radius (m) of a wheel link's collision cylinder, or None."""
    cylinder = urdf.links[link].find("collision/geometry/cylinder")
    return float(cylinder.get("radius")) if cylinder is not None else None


def build(spec, where, urdf, base_link, problems):
    """A WheeledLeg from one card entry, checking the URDF has the layout the IK assumes."""
    joints = chain(spec, JOINT_ROLES, where, urdf, base_link, problems)
    if joints is None:
        return None
    wheel = urdf.joints.get(spec.wheel)
    fork = urdf.child(joints[-1])
    if wheel is None or wheel.get("type") != "continuous" or urdf.parent(wheel) != fork:
        problems.append(f"{where}.wheel: expected a continuous joint of {urdf.path} that is a child of "
                        f"{fork!r}, found {spec.wheel!r}")
        return None
    if not _check_layout([*joints, wheel], where, urdf, problems):
        return None
    radius = _wheel_radius(urdf, urdf.child(wheel))
    foot_xyz = foot_offset(spec, where, urdf, fork, problems)
    if foot_xyz is None or radius is None:
        if radius is None:
            problems.append(f"{where}.wheel: the wheel link {urdf.child(wheel)!r} needs a collision cylinder")
        return None
    axle = urdf.origin(wheel)[0]
    if not close(foot_xyz, (0, 0, axle[2] - radius)):
        problems.append(f"{where}.foot_link: expected a link fixed to {fork!r} at the wheel's contact point "
                        f"(0, 0, {axle[2] - radius:.4f}), found {spec.foot_link!r} at {foot_xyz}")
        return None
    if not check_tactile(spec, where, urdf, [*joints, wheel], problems):
        return None
    origins = [urdf.origin(j)[0] for j in joints]
    roles = link_roles([*joints, wheel], LINK_ROLES, urdf, spec)
    return WheeledLeg(
        name=spec.name, joints=tuple(getattr(spec, role) for role in JOINT_ROLES), wheel_joint=spec.wheel,
        foot_link=spec.foot_link, wheel_link=urdf.child(wheel), tactile_link=spec.tactile_link,
        hip_xyz=origins[0], pitch_offset=origins[1], lateral_m=origins[1][1] + origins[2][1] + origins[3][1],
        lengths=(-origins[2][2], -origins[3][2], -origins[4][2] - foot_xyz[2]), wheel_radius_m=radius,
        neutral_foot_xyz=tuple(spec.neutral_foot_xyz), limits=tuple(urdf.limit(j) for j in joints),
        link_roles=roles)
