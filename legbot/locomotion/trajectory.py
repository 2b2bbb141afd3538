"""The foot trajectory of the tactile hexapod paper, eqs 2-4.

Units of the paper: time is counted in swing durations, so a leg swings for 1 and the gait
period T (> 1) is also in swing durations; lengths in m, the direction epsilon in rad in the
body frame (0 = forward, +x). Offsets are relative to the leg's neutral foot point.

The OCR'd support-phase branches of eqs 2-3 do not join the swing branch (at t = phi_i + 1
they give l (T + 1) / (2 (T - 1)) + l/2 instead of the swing's end). This module uses the
physically sensible reading: during swing (phi_i < t <= phi_i + 1) the foot moves forward by l
along epsilon, linearly in time, and rises as z = h sin(pi (t - phi_i)); during support (the
remaining T - 1) it returns by l, linearly, on the ground. The stroke is centred on the neutral
point (from -l/2 to +l/2), as the l/2 terms of eq 2 suggest.
"""

import math

import numpy as np


def swing_xyz(start_xy, end_xy, height, s):
    """Foot point (x, y, z) as floats at swing progress ``s`` in [0, 1] from ``start_xy`` to
    ``end_xy`` (m).

    x and y move linearly in time (eqs 2-3, swing branch); z = height * sin(pi s) (eq 4).
    """
    (x0, y0), (x1, y1) = start_xy, end_xy
    x0, y0, x1, y1 = float(x0), float(y0), float(x1), float(y1)
    return x0 + (x1 - x0) * s, y0 + (y1 - y0) * s, height * math.sin(math.pi * s)


def swing_point(start_xy, end_xy, height, s):
    """swing_xyz as an array (m)."""
    return np.array(swing_xyz(start_xy, end_xy, height, s))


def foot_offset(t, phase, period, length, height, direction):
    """Foot offset (x, y, z) in m from the neutral point at time ``t`` (swing durations).

    ``phase`` is the leg's lift-off time phi_i and ``period`` the gait period T, both in swing
    durations; ``length`` l and ``height`` h in m; ``direction`` epsilon in rad.
    """
    if period <= 1.0:
        raise ValueError(f"the gait period must be longer than one swing, got T = {period}")
    heading = np.array([math.cos(direction), math.sin(direction)])
    u = (t - phase) % period
    if 0.0 < u <= 1.0:
        # eqs 2-4, swing branch: phi_i < t <= phi_i + 1
        return swing_point(-heading * length / 2, heading * length / 2, height, u)
    # eqs 2-4, support branches (t <= phi_i or t > phi_i + 1): linear return of l over T - 1
    back = (u - 1.0) / (period - 1.0) if u > 1.0 else 1.0  # u == 0 ends the previous support
    xy = heading * length * (0.5 - back)
    return np.array([xy[0], xy[1], 0.0])
