"""The local terrain map of the hyq paper, Alg. 1 (point cloud merging, sec. IV-A).

Every new camera cloud replaces the part of the map it covers: map points are kept only where
they lie outside the new cloud's xy border in the base frame (behind it, or beside it), or in
a hole of it (an xy cell of COVER_CELLS voxels that none of its points falls in): Alg. 1 drops
everything inside the border, but the self filter cuts the robot's own legs out of a cloud,
and dropping the map under those holes erased bars next to a swinging front leg, which then
read as flat ground at the map's default height. The union goes through a voxel-grid filter (Open3D, 2 cm voxels) and is cut to a box around the
robot (2 m x 3.5 m). The map is stored in the world frame; the base pose comes from the
body-pose sensor (the paper's motion capture). Lengths in m.
"""

import numpy as np

COVER_CELLS = 2  # side of the cells (in voxels) a new cloud must hold a point in to replace the map there


class CloudMapper:
    """Alg. 1. ``voxel_m``: voxel size; ``extent_x_m`` (behind, ahead) and ``half_width_m``: the
    map box around the robot in the base frame."""

    def __init__(self, voxel_m=0.02, extent_x_m=(-1.5, 2.0), half_width_m=1.0):
        import open3d  # imported here: ~1 s, and only vision runs need it
        self._o3d = open3d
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
            outside |= ~self._covered(cloud_b, map_b)  # ... or in one of its holes
            merged = np.vstack([cloud_b, map_b[outside]])  # line 5
        else:
            merged = map_b
        filtered = self._filter(merged)  # line 8
        self.points = filtered @ base_rotation.T + base_position  # line 9: M_w
        return self.points

    def _covered(self, cloud_b, points_b):
        """(len(points_b),) bool: whether each point's xy cell holds a point of ``cloud_b``."""
        cell = self.voxel_m * COVER_CELLS
        origin = cloud_b[:, :2].min(axis=0)
        cloud_cells = np.floor((cloud_b[:, :2] - origin) / cell).astype(np.int64)
        point_cells = np.floor((points_b[:, :2] - origin) / cell).astype(np.int64)
        width = int(cloud_cells[:, 1].max()) + 2
        seen = np.unique(cloud_cells[:, 0] * width + cloud_cells[:, 1])
        inside = (point_cells >= 0).all(axis=1) & (point_cells[:, 1] < width)
        keys = point_cells[:, 0] * width + point_cells[:, 1]
        return inside & np.isin(keys, seen)

    def _filter(self, points_b):
        """Voxel-grid filter and the cut to the map box (base frame)."""
        inside = ((points_b[:, 0] >= self.extent_x_m[0]) & (points_b[:, 0] <= self.extent_x_m[1])
                  & (np.abs(points_b[:, 1]) <= self.half_width_m))
        points_b = points_b[inside]
        if len(points_b) == 0:
            return points_b
        cloud = self._o3d.geometry.PointCloud(self._o3d.utility.Vector3dVector(points_b))
        return np.asarray(cloud.voxel_down_sample(self.voxel_m).points)
