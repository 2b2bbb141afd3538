"""Heightmaps around a foothold (hyq paper, sec. IV-C) and the horizontal frame (sec. IV-B).

The horizontal frame has the base link's origin and yaw, with roll and pitch aligned with
gravity. A heightmap is a d x d grid of r-metre pixels centred on the foothold's xy in that
frame; each pixel is the mean z of the map points above it, a default z where it has none,
and the grid is smoothed with a 3 x 3 Gaussian (OpenCV). Row i grows along +x (forward),
column j along +y (left); pixel (d//2, d//2) holds the foothold. ``path_top`` reads the same
kind of map along a foot's swing path: the highest terrain the foot has to clear.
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


def mean_grid(points_xyz, corner_xy, shape, pixel_m, default_z, seen=False):
    """(rows, cols) grid of the mean z of ``points_xyz`` per ``pixel_m`` pixel, row i along +x and
    column j along +y from ``corner_xy`` (m), ``default_z`` where a pixel has no point; with
    ``seen``, also the (rows, cols) bool grid of the pixels that have points."""
    rows, cols = shape
    cell = np.floor((points_xyz[:, :2] - np.asarray(corner_xy, dtype=float)) / pixel_m).astype(int)
    keep = (cell[:, 0] >= 0) & (cell[:, 0] < rows) & (cell[:, 1] >= 0) & (cell[:, 1] < cols)
    index = cell[keep, 0] * cols + cell[keep, 1]
    counts = np.bincount(index, minlength=rows * cols)
    sums = np.bincount(index, weights=points_xyz[keep, 2], minlength=rows * cols)
    grid = np.full(rows * cols, float(default_z))
    has = counts > 0
    grid[has] = sums[has] / counts[has]
    return (grid.reshape(rows, cols), has.reshape(rows, cols)) if seen else grid.reshape(rows, cols)


def heightmap(points_hf, center_xy, default_z, side_px=SIDE_PX, pixel_m=PIXEL_M, edges=False):
    """The (side_px, side_px) heightmap (m) of horizontal-frame points around ``center_xy`` (m);
    with ``edges``, a 3 x 3 median instead of the Gaussian (it keeps a 5 cm bar's full height,
    which the Gaussian cuts by a third, and still removes a single noisy pixel)."""
    half = side_px * pixel_m / 2.0
    points_hf = np.asarray(points_hf, dtype=float)
    rel = np.column_stack([points_hf[:, :2] - np.asarray(center_xy, dtype=float) + half, points_hf[:, 2]])
    return _smooth(mean_grid(rel, (0.0, 0.0), (side_px, side_px), pixel_m, default_z), edges)


def _smooth(grid, edges):
    """A heightmap's smoothing of its grid of pixel means: the 3 x 3 Gaussian, or with ``edges`` the 3 x 3 median."""
    if edges:
        return cv2.medianBlur(grid.astype(np.float32), 3).astype(float)
    return cv2.GaussianBlur(grid, (3, 3), 0)  # mean z per pixel, default where empty, 3 x 3 Gaussian


def path_top(points_hf, start_xy, end_xy, half_width_m, default_z, pixel_m=PIXEL_M):
    """Highest terrain (m) under a straight foot path from ``start_xy`` to ``end_xy`` (m,
    horizontal frame) in a corridor ``half_width_m`` either side of it: the second-highest pixel
    of a path-aligned grid of mean z per pixel (``default_z`` where empty). Unlike the heightmap
    it is not smoothed, which took a third off a 5 cm bar's height; the second pixel, not the
    first, so that one noisy pixel does not raise the swing alone. Returns (height, share of the
    corridor's pixels that hold map points)."""
    start, end = np.asarray(start_xy, dtype=float), np.asarray(end_xy, dtype=float)
    length = float(np.linalg.norm(end - start))
    u = (end - start) / length if length > 1e-9 else np.array([1.0, 0.0])
    v = np.array([-u[1], u[0]])
    points_hf = np.asarray(points_hf, dtype=float)
    rel = points_hf[:, :2] - start
    along = np.column_stack([rel @ u, rel @ v, points_hf[:, 2]])
    rows = max(1, int(math.ceil(length / pixel_m)))
    cols = max(1, int(math.ceil(2.0 * half_width_m / pixel_m)))
    grid, seen = mean_grid(along, (0.0, -half_width_m), (rows, cols), pixel_m, default_z, seen=True)
    grid = grid.ravel()
    return (float(np.sort(grid)[-2]) if grid.size > 1 else float(grid[0])), float(seen.mean())


def _square_reach(half_m, yaw):
    """Half side (m) of the world-aligned square around a square of half side ``half_m`` turned
    by ``yaw`` (rad): the points a heightmap can hold, no more (the map has 2-4 points per 2 cm
    column, and each point read costs)."""
    return half_m * (abs(math.cos(yaw)) + abs(math.sin(yaw))) + 1e-6


class MapIndex:
    """World map points sorted by x, so a heightmap reads only the points near its foothold.

    Build it once per map update; ``heightmap`` then gives exactly what ``heightmap`` of the
    whole map in the horizontal frame gives (the same points summed in the same order, so the
    same values bit for bit), at a fraction of the cost: a real map holds 2-4 points per 2 cm
    column, and every array operation on them costs.
    """

    def __init__(self, points_w):
        points_w = np.asarray(points_w, dtype=float).reshape(-1, 3)
        self.points = points_w[np.argsort(points_w[:, 0], kind="stable")]
        self.x, self.y, self.z = (np.ascontiguousarray(self.points[:, k]) for k in range(3))

    def _rows(self, cx, cy, reach):
        """Rows of ``self.points`` within ``reach`` (m, in x and in y) of (``cx``, ``cy``) (m, world), in order."""
        lo, hi = np.searchsorted(self.x, [cx - reach, cx + reach])
        return lo + np.flatnonzero(np.abs(self.y[lo:hi] - cy) <= reach)

    def _world_xy(self, base_position, yaw, center_hf):
        """World x and y (m) of the horizontal-frame point ``center_hf``."""
        c, s = math.cos(yaw), math.sin(yaw)
        return base_position[0] + c * center_hf[0] - s * center_hf[1], base_position[1] + s * center_hf[0] + c * center_hf[1]

    def _near(self, base_position, yaw, center_hf, reach):
        """The map points within ``reach`` (m, in x and in y) of ``center_hf``, in the horizontal frame."""
        return to_horizontal(self.points[self._rows(*self._world_xy(base_position, yaw, center_hf), reach)],
                             base_position, yaw)

    def heightmap(self, base_position, yaw, center_hf, default_z, side_px=SIDE_PX, pixel_m=PIXEL_M, edges=False):
        """The heightmap around ``center_hf`` (m, horizontal frame of the base at
        ``base_position`` with ``yaw``), as ``heightmap(to_horizontal(all points), ...)``."""
        half = side_px * pixel_m / 2.0
        rows = self._rows(*self._world_xy(base_position, yaw, center_hf), _square_reach(half, yaw))
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = self.x[rows] - base_position[0], self.y[rows] - base_position[1]
        # each point's pixel (row i, column j) by the float operations of heightmap(to_horizontal(...)),
        # so that a point on a pixel border falls where it falls there; i and j in one array
        hf = np.array([[c], [-s]]) * dx + np.array([[s], [c]]) * dy
        ij = np.floor((hf - np.array([[center_hf[0]], [center_hf[1]]]) + half) / pixel_m).astype(np.int64)
        outside = (ij.view(np.uint64) >= side_px).any(axis=0)  # also i < 0 or j < 0
        cell = ij[0] * side_px + ij[1]
        cell[outside] = side_px * side_px  # one more bin for the points off the grid
        counts = np.bincount(cell, minlength=side_px * side_px + 1)[:-1]
        sums = np.bincount(cell, weights=self.z[rows] - base_position[2], minlength=side_px * side_px + 1)[:-1]
        grid = np.full(side_px * side_px, float(default_z))
        has = counts > 0
        grid[has] = sums[has] / counts[has]  # the points of a pixel summed in the order heightmap sums them
        return _smooth(grid.reshape(side_px, side_px), edges)

    def ground_z(self, base_position, half_m, default_z, min_points=100, pixel_m=PIXEL_M):
        """The lower quartile of the mean z (m, world) of the map's ``pixel_m`` pixels within
        ``half_m`` in x and y of the base (bars and a pallet that cover less than three quarters
        of it do not move it), or ``default_z`` when fewer than ``min_points`` lie there. Pixel
        means, as the heightmaps it is the ground of are: the lower quartile of the points
        themselves lies 2 cm below flat ground (2 cm depth noise), which read a flat landing
        spot as a step up."""
        near = self.points[self._rows(base_position[0], base_position[1], half_m)]
        if len(near) < min_points:
            return float(default_z)
        side = int(math.ceil(2.0 * half_m / pixel_m))
        grid, seen = mean_grid(near, np.asarray(base_position[:2], dtype=float) - half_m, (side, side), pixel_m, 0.0,
                               seen=True)
        return float(np.percentile(grid[seen], 25))

    def seen(self, base_position, yaw, center_hf, side_px=SIDE_PX, pixel_m=PIXEL_M):
        """(side_px, side_px) bool: which pixels of ``heightmap`` around ``center_hf`` hold map points."""
        half = side_px * pixel_m / 2.0
        near = self._near(base_position, yaw, center_hf, _square_reach(half, yaw))
        corner = np.asarray(center_hf[:2], dtype=float) - half
        return mean_grid(near, corner, (side_px, side_px), pixel_m, 0.0, seen=True)[1]

    def path_top(self, base_position, yaw, start_hf, end_hf, half_width_m, default_z):
        """``path_top`` of the map between ``start_hf`` and ``end_hf`` (m, horizontal frame): (height, seen share)."""
        start, end = np.asarray(start_hf[:2], dtype=float), np.asarray(end_hf[:2], dtype=float)
        reach = np.linalg.norm(end - start) / 2.0 + half_width_m + 2.0 * PIXEL_M
        points = self._near(base_position, yaw, (start + end) / 2.0, reach)
        return path_top(points, start, end, half_width_m, default_z)
