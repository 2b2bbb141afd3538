"""Remove the robot's own legs and trunk from a camera cloud before it enters the terrain map.

The camera of a trotting robot sees its own front legs; left in the map they would look like
obstacles at the footholds. Each leg is a chain of segments (hip -> knee -> foot, from the
commanded joint angles through the card's kinematics); points within ``radius_m`` of a segment
go, and so do points inside the trunk's box grown by ``radius_m``. Frames: the base frame.
"""

import numpy as np


def distance_to_segment(points, a, b):
    """Distance (m) of each point (N, 3) to the segment from ``a`` to ``b``."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ab = b - a
    t = np.clip((points - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * ab), axis=1)


def keep_mask(points_b, segments, trunk_half_m, radius_m):
    """True for base-frame points (N, 3) farther than ``radius_m`` from every (a, b) segment
    and outside the trunk box of half extents ``trunk_half_m`` (m) grown by ``radius_m``."""
    inside_trunk = np.all(np.abs(points_b) <= np.asarray(trunk_half_m) + radius_m, axis=1)
    keep = ~inside_trunk
    for a, b in segments:
        keep &= distance_to_segment(points_b, a, b) > radius_m
    return keep
