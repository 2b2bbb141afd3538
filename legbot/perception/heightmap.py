"""Heightmaps around a foothold (hyq paper, sec. IV-C) and the horizontal frame (sec. IV-B).

The horizontal frame has the base link's origin and yaw, with roll and pitch aligned with
gravity. A heightmap is a d x d grid of r-metre pixels centred on the foothold's xy in that
frame; each pixel is the mean z of the map points above it, a default z where it has none,
and the grid is smoothed with a 3 x 3 Gaussian (OpenCV). Row i grows along +x (forward),
column j along +y (left); pixel (d//2, d//2) holds the foothold.
"""

import math

import cv2
import numpy as np

SIDE_PX = 15  # d (sec. V-A)
PIXEL_M = 0.02  # r (sec. IV-C)


def to_horizontal(points_w, base_position, yaw):
    """World points (N, 3) in the horizontal frame of a base at ``base_position`` with ``yaw`` (rad)."""
    c, s = math.cos(yaw), math.sin(yaw)
    d = np.asarray(points_w, dtype=float) - np.asarray(base_position, dtype=float)
    return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]])


def heightmap(points_hf, center_xy, default_z, side_px=SIDE_PX, pixel_m=PIXEL_M):
    """The (side_px, side_px) heightmap (m) of horizontal-frame points around ``center_xy`` (m)."""
    half = side_px * pixel_m / 2.0
    rel = points_hf[:, :2] - np.asarray(center_xy, dtype=float) + half
    cell = np.floor(rel / pixel_m).astype(int)
    keep = np.all((cell >= 0) & (cell < side_px), axis=1)
    index = cell[keep, 0] * side_px + cell[keep, 1]
    counts = np.bincount(index, minlength=side_px * side_px)
    sums = np.bincount(index, weights=points_hf[keep, 2], minlength=side_px * side_px)
    grid = np.full(side_px * side_px, float(default_z))
    seen = counts > 0
    grid[seen] = sums[seen] / counts[seen]  # mean z per pixel, default where empty
    return cv2.GaussianBlur(grid.reshape(side_px, side_px), (3, 3), 0)


class MapIndex:
    """World map points sorted by x, so a heightmap reads only the points near its foothold.

    Build it once per map update; ``heightmap`` then gives exactly what ``heightmap`` of the
    whole map in the horizontal frame gives, at a fraction of the cost.
    """

    def __init__(self, points_w):
        points_w = np.asarray(points_w, dtype=float).reshape(-1, 3)
        self.points = points_w[np.argsort(points_w[:, 0], kind="stable")]

    def heightmap(self, base_position, yaw, center_hf, default_z, side_px=SIDE_PX, pixel_m=PIXEL_M):
        """The heightmap around ``center_hf`` (m, horizontal frame of the base at
        ``base_position`` with ``yaw``), as ``heightmap(to_horizontal(all points), ...)``."""
        c, s = math.cos(yaw), math.sin(yaw)
        cx = base_position[0] + c * center_hf[0] - s * center_hf[1]
        cy = base_position[1] + s * center_hf[0] + c * center_hf[1]
        reach = side_px * pixel_m / 2.0 * math.sqrt(2.0) + 1e-6  # the square's half diagonal
        lo, hi = np.searchsorted(self.points[:, 0], [cx - reach, cx + reach])
        near = self.points[lo:hi]
        near = near[np.abs(near[:, 1] - cy) <= reach]
        return heightmap(to_horizontal(near, base_position, yaw), center_hf, default_z, side_px, pixel_m)
