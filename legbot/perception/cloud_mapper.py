"""The local terrain map of the hyq paper, Alg. 1 (point cloud merging, sec. IV-A).

Every new camera cloud replaces the part of the map it covers: map points are kept only where
they lie outside the new cloud's xy border in the base frame (behind it, or beside it), or
where the cloud does not cover them: an xy cell of COVER_CELLS voxels is covered when it and
its four neighbours hold points of the new cloud. Alg. 1 drops everything inside the border,
but the self filter cuts the robot's own legs out of a cloud, and dropping the map under those
holes erased bars next to a swinging front leg, which then read as flat ground at the map's
default height; and the camera's view is a trapezoid, not its bounding box: a cell on the
view's slanted side edge holds a few new points and the rest of it lies outside the view, so
dropping it thinned the map along the edge frame after frame (a bar 0.45 m beside the trunk's
line, where the hind feet step, kept 2 of its ~100 top points, and the hind feet's swing
corridor was 10-30 % seen). The union goes through a voxel-grid filter (2 cm voxels, the grid
fixed in the world: a grid that moves with the robot, as Open3D's follows the cloud's bounds,
re-grids the whole map every frame and merges neighbouring points, and the map thinned
further where the camera no longer looked) and is cut to a box around the robot (2 m x 3.5 m).
The map is stored in the world frame; the base pose comes from the body-pose sensor (the
paper's motion capture). Lengths in m.
"""

import numpy as np

COVER_CELLS = 2  # side (voxels) of the cells a new cloud replaces where it holds points in them and their 4 neighbours


class CloudMapper:
    """Alg. 1. ``voxel_m``: voxel size; ``extent_x_m`` (behind, ahead) and ``half_width_m``: the
    map box around the robot in the base frame."""

    def __init__(self, voxel_m=0.02, extent_x_m=(-1.5, 2.0), half_width_m=1.0):
        self.voxel_m = voxel_m
        self.extent_x_m = extent_x_m
        self.half_width_m = half_width_m
        self.points = np.zeros((0, 3))  # M_w, world frame

    def update(self, cloud_w, base_position, base_rotation):
        """Merge a camera cloud (N, 3 world frame) taken at the base pose (position (3,), rotation
        (3, 3) with the base axes as columns); returns the new map (M, 3, world frame)."""
        base_position = np.asarray(base_position, dtype=float)
        cloud_b = (np.asarray(cloud_w, dtype=float) - base_position) @ base_rotation  # line 1: C_b
        map_b = (self.points - base_position) @ base_rotation  # line 2: M_b
        if len(cloud_b):
            outside = ((map_b[:, 0] < cloud_b[:, 0].min()) | (map_b[:, 1] < cloud_b[:, 1].min())
                       | (map_b[:, 1] > cloud_b[:, 1].max()))  # line 4: outside C_b's xy border
            outside |= ~self._covered(cloud_b, map_b)  # ... or not inside its footprint
            merged = np.vstack([cloud_b, map_b[outside]])  # line 5
        else:
            merged = map_b
        self.points = self._filter(merged, base_position, base_rotation)  # lines 8-9: M_w
        return self.points

    def _covered(self, cloud_b, points_b):
        """(len(points_b),) bool: whether each point's xy cell and its four neighbours hold points
        of ``cloud_b`` (the cell lies inside the cloud's footprint, not on its edge)."""
        cell = self.voxel_m * COVER_CELLS
        origin = cloud_b[:, :2].min(axis=0) - cell  # one empty row and column of cells around the cloud
        cloud_cells = np.floor((cloud_b[:, :2] - origin) / cell).astype(np.int64)
        shape = cloud_cells.max(axis=0) + 2
        held = np.zeros(shape, dtype=bool)
        held[cloud_cells[:, 0], cloud_cells[:, 1]] = True
        inner = np.zeros_like(held)
        inner[1:-1, 1:-1] = (held[1:-1, 1:-1] & held[:-2, 1:-1] & held[2:, 1:-1] & held[1:-1, :-2]
                             & held[1:-1, 2:])
        point_cells = np.floor((points_b[:, :2] - origin) / cell).astype(np.int64)
        inside = (point_cells >= 0).all(axis=1) & (point_cells < shape).all(axis=1)
        covered = np.zeros(len(points_b), dtype=bool)
        covered[inside] = inner[point_cells[inside, 0], point_cells[inside, 1]]
        return covered

    def _filter(self, points_b, base_position, base_rotation):
        """The cut to the map box (base frame), then the voxel-grid filter in the world frame:
        the mean of the points of each voxel of a grid fixed in the world (a map the camera
        does not refresh passes through it unchanged). Returns world points."""
        inside = ((points_b[:, 0] >= self.extent_x_m[0]) & (points_b[:, 0] <= self.extent_x_m[1])
                  & (np.abs(points_b[:, 1]) <= self.half_width_m))
        points_w = points_b[inside] @ base_rotation.T + base_position
        if len(points_w) == 0:
            return points_w
        return voxel_means(points_w, self.voxel_m)


def voxel_means(points, voxel_m):
    """(M, 3): the mean of the ``points`` (N, 3) in each occupied cube of a ``voxel_m`` grid
    with a corner at the origin, ordered by voxel. The same means as Open3D's
    ``voxel_down_sample_and_trace`` with the grid's bounds fixed (tests/test_hyq_perception.py),
    which costs ~95 ms CPU for a 40k-point map against ~8 ms here; Open3D's plain
    ``voxel_down_sample`` puts its grid at the cloud's bounds."""
    cells = np.floor(points / voxel_m).astype(np.int64)
    cells -= cells.min(axis=0)
    span = cells.max(axis=0) + 1
    keys = (cells[:, 0] * span[1] + cells[:, 1]) * span[2] + cells[:, 2]
    _, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
    sums = np.column_stack([np.bincount(inverse, weights=points[:, k], minlength=len(counts)) for k in range(3)])
    return sums / counts[:, None]
