"""Whether the LiDAR has seen where an obstacle box ends along its depth (near and far edge).

A segmented box (legbot.perception.segmentation) spans only the top points the LiDAR hit: a top
whose near part lay in the sensor's blind cone close to the robot, or whose far part was hidden
or fell between the beam lines, comes out too thin, and the planner (centauro paper, sec. 2.2:
the depth decides StepOver against StepOn and sets the stepping distance) would step short.
The evidence that a top really ends at an edge is free space: rays that passed the top's height
just beside that edge and went on down (to the ground in front of or behind the box, or to the
box's own front face). Had the top gone on there, they would have hit it. Map points therefore
carry the origin of the scan they came from; for each point lower than the top, the ray from
its origin crosses the plane of the top at one x-y point; an edge is observed when such
crossings lie within ``bracket_m`` of it along most of its length. Pure numpy, lengths in m.
"""

import math

import numpy as np


def ray_crossings(points, origins, z, drop_m=0.0):
    """Where the rays origin -> point cross the horizontal plane at world height ``z``, for the
    points more than ``drop_m`` below it seen from origins above it: (M, 2) x-y (m, world)."""
    down = (points[:, 2] < z - drop_m) & (origins[:, 2] > z)
    p, o = points[down], origins[down]
    t = (o[:, 2] - z) / (o[:, 2] - p[:, 2])
    return o[:, :2] + t[:, None] * (p[:, :2] - o[:, :2])


def edge_coverage(box, points, origins, bracket_m=0.06, drop_m=0.05, bin_m=0.1, min_free=0.2):
    """(near, far): the fraction of ``bin_m`` bins along the box's near and far edge (the faces
    across its depth axis ``yaw_deg``, near = towards -depth) where the rays that met the top's
    height within ``bracket_m`` of the edge (inside or outside it) went on down by more than
    ``drop_m`` at least ``min_free`` of the time, instead of ending on the top (within
    ``drop_m`` of it: range noise puts a few hits on the top lower, and a strip that lies on
    the top has a hit for nearly every ray). ``points``: (N, 3) world map points; ``origins``:
    (N, 3) the sensor position of each."""
    free = ray_crossings(points, origins, box.top_z, drop_m)
    hits = points[np.abs(points[:, 2] - box.top_z) <= drop_m, :2]
    yaw = math.radians(box.yaw_deg)
    axes = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]]).T
    half_d, half_w = box.depth_m / 2, box.width_m / 2
    bins = np.linspace(-half_w, half_w, max(1, int(round(box.width_m / bin_m))) + 1)
    coverage = []
    for sign in (-1.0, 1.0):
        counts = []
        for xy in (free, hits):
            u, v = ((xy - np.asarray(box.center_xy)) @ axes).T
            counts.append(np.histogram(v[np.abs(sign * u - half_d) <= bracket_m], bins)[0])
        n_free, n_hit = counts
        coverage.append(float(np.mean(n_free >= np.maximum(1, min_free * (n_free + n_hit)))))
    return tuple(coverage)
