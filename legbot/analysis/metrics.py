"""Run metrics as pure functions on arrays (no I/O, no PyBullet, no plotting).

Positions are in the world frame (m): x forward along a zero-yaw start, y left, z up; yaw is
counter-clockwise about z.

Goal-frame error, following Fig. 15 of the hexapod paper (Tactile sensing for obstacle
overcoming): the goal is the origin and the axes are the start heading. With
e = final position - goal position and h the start heading,

* dx = e . (cos h, sin h): along the start heading; positive = overshoot past the goal,
* dy = e . (-sin h, cos h): along the start heading's left normal; positive = left,
* dyaw = final yaw - start yaw, wrapped to (-180, 180] deg; positive = counter-clockwise.

Quadrants: I (+dx, +dy), II (-dx, +dy), III (-dx, -dy), IV (+dx, -dy); the paper pairs I and
II with +dyaw and III and IV with -dyaw.
"""

import dataclasses
import math

import numpy as np

FALL_TILT_RAD = math.radians(60.0)
FALL_RECOVER_RAD = math.radians(30.0)


@dataclasses.dataclass(frozen=True)
class GoalError:
    """Final error relative to the goal in the start-heading frame (m, deg)."""

    dx_m: float
    dy_m: float
    dyaw_deg: float
    distance_m: float

    @property
    def quadrant(self):
        """Fig. 15 quadrant of (dx, dy): "I", "II", "III" or "IV" (zero counts as positive)."""
        if self.dx_m >= 0:
            return "I" if self.dy_m >= 0 else "IV"
        return "II" if self.dy_m >= 0 else "III"


def wrap_deg(angle_deg):
    """Angle(s) in degrees wrapped to (-180, 180]."""
    wrapped = 180.0 - np.mod(180.0 - np.asarray(angle_deg, dtype=float), 360.0)
    return float(wrapped) if wrapped.ndim == 0 else wrapped


def yaw_from_quaternions(quaternions_xyzw):
    """Yaw (rad, counter-clockwise about world z) of (N, 4) quaternions x, y, z, w."""
    x, y, z, w = np.asarray(quaternions_xyzw, dtype=float).T
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def tilt_from_quaternions(quaternions_xyzw):
    """Angle (rad) between the body z axis and world z for (N, 4) quaternions x, y, z, w."""
    x, y, _, _ = np.asarray(quaternions_xyzw, dtype=float).T
    return np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0))


def path_length(xy):
    """Length (m) of the polyline through (N, 2) positions; 0 for fewer than two."""
    xy = np.asarray(xy, dtype=float)
    if len(xy) < 2:
        return 0.0
    return float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))


def mean_speed(length_m, duration_s):
    """Mean speed (m/s) along the path, or None for a zero duration."""
    return length_m / duration_s if duration_s > 0 else None


def goal_error(final_xy, final_yaw, goal_xy, start_yaw):
    """GoalError of the final position and yaw (rad) w.r.t. the goal, in the start-heading
    frame given by ``start_yaw`` (rad); see the module docstring for signs."""
    ex = final_xy[0] - goal_xy[0]
    ey = final_xy[1] - goal_xy[1]
    c, s = math.cos(start_yaw), math.sin(start_yaw)
    dyaw = wrap_deg(math.degrees(final_yaw - start_yaw))
    return GoalError(dx_m=c * ex + s * ey, dy_m=-s * ex + c * ey, dyaw_deg=dyaw,
                     distance_m=math.hypot(ex, ey))


def relative_error(error_distance_m, start_xy, goal_xy):
    """|final error| / straight-line start-goal distance, or None when start == goal."""
    span = math.hypot(goal_xy[0] - start_xy[0], goal_xy[1] - start_xy[1])
    return error_distance_m / span if span > 0 else None


def count_falls(tilt_rad, fall_rad=FALL_TILT_RAD, recover_rad=FALL_RECOVER_RAD):
    """Number of times the body tilt rises past ``fall_rad``; a new fall counts only after
    the tilt has come back below ``recover_rad`` (rad)."""
    falls = 0
    fallen = False
    for tilt in np.asarray(tilt_rad, dtype=float):
        if not fallen and tilt > fall_rad:
            falls += 1
            fallen = True
        elif fallen and tilt < recover_rad:
            fallen = False
    return falls


def cycle_mean_path(t, xy, cycle_t, cycle):
    """The path through the mean position of each whole gait cycle (m), with the first and
    last positions as its ends: a crawling body's side-to-side sway within a cycle averages
    out. ``t`` (N,) s and ``xy`` (N, 2) m are the poses; ``cycle`` (M,) the gait-cycle counter
    logged at times ``cycle_t`` (M,) s (fractional or whole); a pose belongs to the cycle
    floor(counter) of the latest counter sample at or before it. Returns (K, 2) positions."""
    t, xy = np.asarray(t, dtype=float), np.asarray(xy, dtype=float)
    cycle_t, cycle = np.asarray(cycle_t, dtype=float), np.asarray(cycle, dtype=float)
    if len(xy) < 2 or len(cycle_t) == 0:
        return xy
    index = np.searchsorted(cycle_t, t, side="right") - 1
    valid = index >= 0
    number = np.floor(cycle[np.clip(index, 0, None)])
    means = [xy[valid & (number == n)].mean(axis=0) for n in np.unique(number[valid])]
    return np.vstack([xy[:1], *means, xy[-1:]]) if means else xy
