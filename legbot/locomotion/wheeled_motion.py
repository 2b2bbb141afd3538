"""Quasi-static motion of a wheeled-legged robot: driving on steered wheels, rolling one wheel
in the body frame (Reshape), and lifting one leg along a swing path (the centauro paper's
primitives, sec. 2.2).

The ``Stance`` holds each wheel's contact point in the body frame, its heading and speed, and
which wheels are on the ground; ``joint_targets`` and ``wheel_velocities`` turn it into the
commands of one control step (leg IK with the steering axis vertical). Motions are generators:
each ``next()`` advances one control step, reading the body pose the controller last received.
A wheel on the ground only moves in the body frame by rolling (its wheel turns at the foot's
speed along its heading); a lifted wheel does not turn. The support margin is the distance
(m) of the estimated centre of mass inside the support polygon of the grounded wheels.
"""

import math

import numpy as np

from legbot.legs.common import Urdf
from legbot.legs.wheeled import JUMP_RAD

STEER_TOLERANCE = 0.05  # rad: a wheel rolls only once its steering is this close to the heading
STEER_ROOM = 0.5  # rad: a heading whose steering angle is nearer its limit than this is avoided
ON_TRACK_M = 0.002  # a foot target this close to a followed path's polyline takes its joint angles


class PlanError(RuntimeError):
    """A motion the robot cannot execute (unreachable foothold, centre of mass outside support)."""


def support_margin(points_xy, com_xy):
    """Signed distance (m) from ``com_xy`` to the border of the convex polygon of ``points_xy``;
    positive inside. Fewer than three points: minus the distance to the nearest point/segment."""
    pts = np.asarray(points_xy, float)
    com = np.asarray(com_xy, float)
    if len(pts) < 3:
        return -float(min(np.linalg.norm(pts - com, axis=1))) if len(pts) else -math.inf
    pts = _around(pts)
    margin = math.inf
    for a, b in zip(pts, np.roll(pts, -1, axis=0)):
        edge = b - a
        cross = edge[0] * (com[1] - a[1]) - edge[1] * (com[0] - a[0])  # > 0: left of a -> b (inside)
        margin = min(margin, cross / float(np.linalg.norm(edge)))
    return float(margin)


def _around(pts):
    """The points (n, 2) of a convex polygon in counter-clockwise order around their mean."""
    centre = pts.mean(axis=0)
    return pts[np.argsort(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))]


def support_margins(points_xy, coms_xy):
    """``support_margin`` of many centres of mass (n, 2) over one polygon, at once (the same
    arithmetic, element by element)."""
    pts = np.asarray(points_xy, float)
    coms = np.asarray(coms_xy, float).reshape(-1, 2)
    if len(pts) < 3:
        if not len(pts):
            return np.full(len(coms), -math.inf)
        return -np.linalg.norm(pts[None, :, :] - coms[:, None, :], axis=2).min(axis=1)
    pts = _around(pts)
    margins = np.full(len(coms), math.inf)
    for a, b in zip(pts, np.roll(pts, -1, axis=0)):
        edge = b - a
        cross = edge[0] * (coms[:, 1] - a[1]) - edge[1] * (coms[:, 0] - a[0])  # > 0: left of a -> b (inside)
        margins = np.minimum(margins, cross / float(np.linalg.norm(edge)))
    return margins


class Stance:
    """Wheel contact points (m, body frame), headings (rad, body frame), speeds (m/s) and the
    grounded set of a wheeled-legged robot card; the centre-of-mass model lumps each leg's mass
    halfway between its hip and its wheel and the rest at the base origin."""

    def __init__(self, card):
        self.card = card
        self.legs = {leg.name: leg for leg in card.legs}
        self.feet = {name: np.array(leg.neutral_foot_xyz, float) for name, leg in self.legs.items()}
        self.headings = {name: 0.0 for name in self.legs}
        self.speeds = {name: 0.0 for name in self.legs}
        self.grounded = set(self.legs)
        self.height = card.standing_height_m  # pelvis above the ground the wheels stand on (m)
        self.last_q = {}  # leg -> the joint angles last commanded (IK continuity)
        self.air_heading = {}  # lifted leg -> heading of its wheel (rad, body frame) or None
        self.tracks = {}  # leg -> (points (n, 3), joint angles (n, 5)) of the motion under way, followed on one branch
        urdf = Urdf(card.urdf_path)
        self.leg_mass = {name: sum(float(urdf.links[link].find("inertial/mass").get("value"))
                                   for link in leg.link_roles if link in urdf.links)
                         for name, leg in self.legs.items()}
        self.total_mass = card.mass_kg

    def com_xy(self):
        """Estimated centre of mass (m, body frame x-y)."""
        mx = my = 0.0  # in floats: the planner's replay asks this at every lift of every candidate plan
        for name, leg in self.legs.items():
            mass, foot = self.leg_mass[name], self.feet[name]
            mx += mass * (leg.hip_xyz[0] + float(foot[0])) / 2
            my += mass * (leg.hip_xyz[1] + float(foot[1])) / 2
        return np.array([mx / self.total_mass, my / self.total_mass])

    def margin(self, grounded=None):
        """Support margin (m) of the centre of mass over the wheels in ``grounded`` (default: on the ground)."""
        names = self.grounded if grounded is None else grounded
        return support_margin([self.feet[n][:2] for n in sorted(names)], self.com_xy())

    def joint_targets(self):
        """Joint name -> angle (rad) for every leg joint; raises PlanError for an unreachable foot
        or one the leg reaches only by flipping to another IK branch (which would whip the leg).
        A grounded wheel whose steering would pass its limit turns round (heading + pi, speed
        reversed); a lifted wheel points along ``air_heading`` (set by swing_foot; None: steering at
    0, the heading following the hip yaw)."""
        targets = {}
        for name, leg in self.legs.items():
            near = self.last_q.get(name)
            lifted = name not in self.grounded
            heading = self.air_heading.get(name) if lifted else self.headings[name]
            try:
                q = leg.ik(self.feet[name], heading=heading, near=near)
            except ValueError:
                try:
                    q = leg.ik(self.feet[name], heading=self.headings[name] + math.pi, near=near)
                    self.headings[name] = math.remainder(self.headings[name] + math.pi, math.tau)
                    self.speeds[name] = -self.speeds[name]
                except ValueError as exc:
                    q = self._on_track(name, heading)
                    if q is None:
                        raise PlanError(str(exc)) from None
            if near is not None and max(abs(a - b) for a, b in zip(q[:4], near[:4])) > JUMP_RAD:
                raise PlanError(f"leg {name}: the wheel target {np.round(self.feet[name], 3).tolist()} m is "
                                f"reachable only by flipping the leg to another joint configuration")
            if lifted:
                self.headings[name] = math.remainder(q[0] + q[4], math.tau)
            self.last_q[name] = q
            targets.update(zip(leg.joints, q))
        return targets

    def _on_track(self, name, heading):
        """The joint angles of leg ``name`` at its foot target interpolated between the samples
        of the path its motion follows (``tracks``; each sample's angles within the limits, so
        every blend is), or None off that path or with the steering past its limits. The
        motions check a path at 1 cm samples and move the target in smaller steps: between two
        samples the exact IK can pass a limit by a hair (a knee peaking at its limit mid-roll)."""
        if name not in self.tracks:
            return None
        points, joints = self.tracks[name]
        a, b = points[:-1], points[1:]
        span = b - a
        lengths = np.maximum((span * span).sum(axis=1), 1e-12)
        f = np.clip(((self.feet[name] - a) * span).sum(axis=1) / lengths, 0.0, 1.0)
        gaps = np.linalg.norm(a + span * f[:, None] - self.feet[name], axis=1)
        k = int(np.argmin(gaps))
        if gaps[k] > ON_TRACK_M:
            return None
        q = joints[k] + (joints[k + 1] - joints[k]) * f[k]
        leg = self.legs[name]
        steer = 0.0 if heading is None else leg.steering(q[0], heading)
        if not leg.limits[4].lower <= steer <= leg.limits[4].upper:
            return None
        return (*(float(v) for v in q[:4]), steer)

    def wheel_velocities(self):
        """Wheel joint name -> speed (rad/s); lifted wheels stand still."""
        return {leg.wheel_joint: (self.speeds[name] / leg.wheel_radius_m if name in self.grounded else 0.0)
                for name, leg in self.legs.items()}

    def steer(self, name, heading):
        """Point wheel ``name`` along ``heading`` or its reverse; returns +1 or -1 (the rolling
        direction along ``heading``). Of the two, the one whose steering angle stays farther
        inside the ankle-yaw limits at the current hip yaw wins (so a rolling wheel need not turn
        round at a limit, which would twist the body), the nearer to the current heading on a tie."""
        leg = self.legs[name]
        hip_yaw = self.last_q[name][0] if name in self.last_q else 0.0
        limit = leg.limits[4]
        current = self.headings[name]
        options = []
        for sign, option in ((1.0, math.remainder(heading, math.tau)), (-1.0, math.remainder(heading + math.pi, math.tau))):
            steer = leg.steering(hip_yaw, option)
            room = min(steer - limit.lower, limit.upper - steer)
            options.append((room < STEER_ROOM, abs(math.remainder(option - current, math.tau)), sign, option))
        _, _, sign, option = min(options)
        self.headings[name] = option
        return sign


def twist_to_wheels(stance, vx, vy, wz):
    """Set headings and speeds of the grounded wheels for a body twist (m/s, m/s, rad/s; body frame)."""
    for name in stance.grounded:
        x, y = stance.feet[name][:2]
        u, v = vx - wz * y, vy + wz * x
        speed = math.hypot(u, v)
        if speed < 1e-4:
            stance.speeds[name] = 0.0
            continue
        stance.speeds[name] = stance.steer(name, math.atan2(v, u)) * speed


def _stop(stance):
    for name in stance.legs:
        stance.speeds[name] = 0.0


def _smooth(s):
    return s * s * (3 - 2 * s)


def drive_to(stance, pose, target_xy, target_yaw, dt, speed=0.25, turn_rate=0.4, tolerance_m=0.01, stall_s=10.0,
             stall_m=0.02):
    """Drive on the grounded wheels until the body is within ``tolerance_m`` of ``target_xy``
    (m, world) facing ``target_yaw`` (rad): a proportional twist, limited in speed (m/s) and
    turn rate (rad/s), steering the wheels before they roll. ``pose()`` -> (x, y, yaw). Raises
    PlanError when the body has come no ``stall_m`` nearer the target for ``stall_s`` (a wheel
    against an obstacle)."""
    settle, nearest, since = 0, math.inf, 0.0
    while True:
        x, y, yaw = pose()
        ex, ey = target_xy[0] - x, target_xy[1] - y
        eyaw = math.remainder(target_yaw - yaw, math.tau)
        distance = math.hypot(ex, ey)
        if distance < nearest - stall_m:
            nearest, since = distance, 0.0
        since += dt
        if since > stall_s and distance >= tolerance_m:
            _stop(stance)
            raise PlanError(f"the drive to ({target_xy[0]:.2f}, {target_xy[1]:.2f}) stalled {distance:.2f} m short "
                            f"(no {stall_m} m nearer in {stall_s} s: a wheel against an obstacle?)")
        if distance < tolerance_m and abs(eyaw) < 0.02:
            settle += 1
            _stop(stance)
            if settle * dt > 0.3:
                return
            yield
            continue
        settle = 0
        c, s = math.cos(yaw), math.sin(yaw)
        bx, by = c * ex + s * ey, -s * ex + c * ey
        gain = 1.5
        vx, vy = gain * bx, gain * by
        norm = math.hypot(vx, vy)
        if norm > speed:
            vx, vy = vx * speed / norm, vy * speed / norm
        wz = max(-turn_rate, min(turn_rate, 2.0 * eyaw))
        before = dict(stance.headings)
        twist_to_wheels(stance, vx, vy, wz)
        if any(abs(math.remainder(stance.headings[n] - before[n], math.tau)) > STEER_TOLERANCE * 4 for n in stance.grounded):
            _stop(stance)  # a large steering change: turn the wheels first, standing
            for _ in range(int(0.4 / dt)):
                yield
            continue
        yield


def body_height(stance, height, dt, duration_s=1.5):
    """Raise or lower the pelvis to ``height`` (m) above the ground by moving every wheel's
    contact point in the body frame, the wheels braked."""
    start = {name: stance.feet[name].copy() for name in stance.legs}
    change = height - stance.height
    if abs(change) < 1e-6:
        return
    _stop(stance)
    steps = max(1, int(round(duration_s / dt)))
    for k in range(1, steps + 1):
        for name in stance.legs:
            stance.feet[name][2] = start[name][2] - change * _smooth(k / steps)
        yield
    stance.height = height


def roll_feet(stance, targets, dt, speed=0.08):
    """Roll the grounded wheels of ``targets`` (leg -> (x, y) m, body frame) there together with
    the body standing still (the other wheels brake): steer each along its motion (or against
    it, whichever keeps the steering inside its limits over the whole roll, so a wheel never
    turns round under load), then move the foot targets, the longest roll at ``speed`` (m/s),
    each wheel turning to match. Raises PlanError when a roll is impossible."""
    rolls = {}
    for name, target_xy in targets.items():
        start = stance.feet[name][:2].copy()
        delta = np.asarray(target_xy, float) - start
        length = float(np.linalg.norm(delta))
        if length < 1e-4:
            continue
        direction = math.atan2(delta[1], delta[0])
        leg, z = stance.legs[name], stance.feet[name][2]
        samples = [(*(start + delta * f), z) for f in np.linspace(0, 1, max(2, int(length / 0.01) + 1))]
        path = leg.track(samples, stance.last_q.get(name))
        heading = None if path is None else leg.roll_heading([q[0] for q in path], direction)
        if heading is None:
            raise PlanError(f"leg {name}: cannot roll its wheel from {np.round(start, 3).tolist()} to "
                            f"{np.round(target_xy, 3).tolist()} m without flipping the leg or passing a steering "
                            f"limit")
        rolls[name] = (start, delta, length, heading, math.copysign(1.0, math.cos(heading - direction)))
        stance.tracks[name] = (np.asarray(samples, float), np.asarray(path, float))
    if not rolls:
        return
    _stop(stance)
    for name, (_, _, _, heading, _) in rolls.items():
        stance.headings[name] = heading
    for _ in range(int(0.4 / dt)):  # the ankle yaws turn the wheels
        yield
    steps = max(1, int(math.ceil(max(r[2] for r in rolls.values()) / (speed * dt))))
    for k in range(1, steps + 1):
        for name, (start, delta, length, _, sign) in rolls.items():
            stance.feet[name][:2] = start + delta * k / steps
            stance.speeds[name] = sign * length / (steps * dt)
        yield
    _stop(stance)
    for name in rolls:
        stance.tracks.pop(name, None)
    for _ in range(int(0.3 / dt)):
        yield


def swing_points(points, spacing_m=0.01):
    """Points (n, 3) every ``spacing_m`` (m) along the polyline through ``points``: each segment
    a -> b in ceil(|b - a| / spacing) equal steps, then the last point."""
    corners = np.asarray(points, float)
    parts = []
    for a, b in zip(corners[:-1], corners[1:]):
        delta = b - a
        n = max(1, int(math.ceil(math.sqrt(delta.dot(delta)) / spacing_m)))  # |delta| as np.linalg.norm
        parts.append(a + delta * np.arange(n)[:, None] / n)
    parts.append(corners[-1:])
    return np.concatenate(parts)


def polylines(polys, spacing_m=0.01):
    """``swing_points`` of each polyline of ``polys`` (sequences of corner points, or an (M, K, 3)
    array of M polylines of K corners), built at once (the same arithmetic): a list of (n, 3)
    arrays."""
    points, ends = polyline_points(polys, spacing_m)
    bounds = [0, *ends.tolist()]
    return [points[start:end] for start, end in zip(bounds, bounds[1:])]


def polyline_points(polys, spacing_m=0.01):
    """The points of ``polylines(polys, spacing_m)`` one polyline after the other (N, 3), and
    where each one ends in them."""
    if isinstance(polys, np.ndarray):
        flat = polys.reshape(-1, 3).astype(float)
        last = np.arange(1, len(polys) + 1) * polys.shape[1] - 1  # each one's last corner in ``flat``
    elif any(isinstance(poly, np.ndarray) for poly in polys):
        # a polyline given as an array is taken as it is: numpy builds an array of array rows slowly
        parts = [poly if isinstance(poly, np.ndarray) else np.array(poly, float) for poly in polys]
        flat = np.concatenate(parts).reshape(-1, 3).astype(float, copy=False)
        last = np.cumsum([len(part) for part in parts]) - 1
    else:  # sequences of corners: all in one array
        flat = np.array([corner for poly in polys for corner in poly], float).reshape(-1, 3)
        last = np.cumsum([len(poly) for poly in polys]) - 1
    delta = np.zeros_like(flat)  # segment k runs from corner k to corner k + 1; a polyline's last corner is a
    delta[:-1] = flat[1:] - flat[:-1]  # segment of one point
    length = np.sqrt(delta[:, 0] * delta[:, 0] + delta[:, 1] * delta[:, 1] + delta[:, 2] * delta[:, 2])  # as d.dot(d)
    steps = np.maximum(1, np.ceil(length / spacing_m).astype(int))
    steps[last] = 1
    delta[last] = 0.0
    ends = np.cumsum(steps)
    k = np.arange(ends[-1]) - np.repeat(ends - steps, steps)  # the step within its segment
    points = (np.repeat(flat, steps, axis=0) + np.repeat(delta, steps, axis=0) * k[:, None]
              / np.repeat(steps, steps)[:, None])
    ends = ends[last]
    points[ends - 1] = flat[last]  # the corner itself, untouched by the arithmetic
    return points, ends


def swing_margin(stance, name, points, spacing_m=0.05):
    """The smallest support margin (m) of the other grounded wheels while wheel ``name`` moves
    along the body-frame polyline ``points`` (the leg's mass moves the centre of mass)."""
    others = stance.grounded - {name}
    path = swing_points(points, spacing_m)
    moment = np.zeros((len(path), 2))
    for leg_name, leg in stance.legs.items():  # Stance.com_xy with the lifted wheel at each point
        foot = path[:, :2] if leg_name == name else stance.feet[leg_name][:2]
        moment += stance.leg_mass[leg_name] * (np.asarray(leg.hip_xyz[:2]) + foot) / 2
    return float(support_margins([stance.feet[n][:2] for n in sorted(others)], moment / stance.total_mass).min())


def swing_foot(stance, name, path, dt, min_margin_m, min_swing_margin_m=0.0, speed=0.2, pause_s=0.6):
    """Lift wheel ``name`` and carry it through the body-frame waypoints ``path`` (m; the last
    one is where it is set down), each segment at up to ``speed`` (m/s) with a smooth start and
    stop (quasi-static: the other wheels brake). Raises PlanError, before the wheel leaves the
    ground, when the centre of mass would be less than ``min_margin_m`` inside the other
    wheels' support polygon at the lift (``min_swing_margin_m`` during the swing) or the leg
    cannot follow the path on one joint configuration."""
    others = stance.grounded - {name}
    start = stance.feet[name].copy()
    points = [start] + [np.asarray(p, float) for p in path]
    samples = swing_points(points)
    joints = stance.legs[name].track(samples, stance.last_q.get(name))
    if joints is None:
        raise PlanError(f"step of leg {name}: the swing {np.round(start, 3).tolist()} -> "
                        f"{np.round(points[-1], 3).tolist()} m is out of reach or flips the leg")
    # in the air the wheel points along x (its shortest footprint past the faces) if its steering allows
    stance.air_heading[name] = stance.legs[name].roll_heading([q[0] for q in joints], 0.0)
    _stop(stance)
    margin, swing = stance.margin(others), swing_margin(stance, name, points)
    if margin < min_margin_m or swing < min_swing_margin_m:
        raise PlanError(f"step of leg {name}: centre of mass {margin:.3f} m (during the swing {swing:.3f} m) "
                        f"inside the support polygon of {', '.join(sorted(others))}, below the "
                        f"{min_margin_m} m ({min_swing_margin_m} m) margin")
    stance.grounded = others
    stance.tracks[name] = (samples, np.asarray(joints, float))
    for a, b in zip(points, points[1:]):
        steps = max(1, int(round((pause_s + float(np.linalg.norm(b - a)) / speed) / dt)))
        for k in range(1, steps + 1):
            stance.feet[name] = a + (b - a) * _smooth(k / steps)
            yield
    stance.grounded = others | {name}
    stance.air_heading.pop(name, None)
    stance.tracks.pop(name, None)
    for _ in range(int(0.4 / dt)):
        yield
