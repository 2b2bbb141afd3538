"""Static balance for a legged body: where to put the centre of mass over the feet that stay down.

``balance_shift(feet_xy, com_xy, margin_m, lifted_xy)`` gives the x-y shift (m) that moves
``com_xy`` to the nearest point at least ``margin_m`` inside the convex support polygon of
``feet_xy``; no shift when it already is. With two feet the polygon is their segment (a trot's
diagonal or a pace's side), on which no point is stable: the point is the nearest one on it,
held back ``margin_m`` towards the lifted feet when they all lie off to one side of it (a pace),
so that the body, if it tips, tips onto the feet about to land rather than away from them.
With one foot, that foot.
"""

import numpy as np

from legbot.locomotion.wheeled_motion import support_margin


def _nearest_on_segment(a, b, p):
    ab = b - a
    k = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return a + k * ab


def balance_shift(feet_xy, com_xy, margin_m, lifted_xy=()):
    """x-y shift (m) bringing ``com_xy`` ``margin_m`` inside the support of ``feet_xy``; the
    ``lifted_xy`` feet matter for a two-foot support only (see the module docstring)."""
    feet, com = np.asarray(feet_xy, float).reshape(-1, 2), np.asarray(com_xy, float)
    if len(feet) == 0:
        return np.zeros(2)
    if len(feet) == 1:
        return feet[0] - com
    if len(feet) == 2:
        point = _nearest_on_segment(feet[0], feet[1], com)
        lifted = np.asarray(lifted_xy, float).reshape(-1, 2)
        if len(lifted):
            away = lifted.mean(axis=0) - point
            if float(np.linalg.norm(away)) > margin_m:
                point = point + margin_m * away / float(np.linalg.norm(away))
        return point - com
    if support_margin(feet, com) >= margin_m:
        return np.zeros(2)
    centre = feet.mean(axis=0)
    order = np.argsort(np.arctan2(feet[:, 1] - centre[1], feet[:, 0] - centre[0]))
    ring = feet[order]
    edges = [_nearest_on_segment(a, b, com) for a, b in zip(ring, np.roll(ring, -1, axis=0))]
    border = min(edges, key=lambda q: float(np.linalg.norm(q - com))) if support_margin(feet, com) < 0 else com
    # walk from the border (or the com, if inside but too close) towards the centre until margin_m inside
    lo, hi = 0.0, 1.0
    if support_margin(feet, centre) <= margin_m:
        return centre - com  # a polygon too small for the margin: its centre
    for _ in range(30):
        mid = (lo + hi) / 2
        if support_margin(feet, border + mid * (centre - border)) >= margin_m:
            hi = mid
        else:
            lo = mid
    return border + hi * (centre - border) - com
