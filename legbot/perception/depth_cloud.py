"""Depth image -> point cloud, for the RGB-D camera of legbot.sensors.camera.

The camera's optical axis is its frame's +x, image right its -y and image up its +z; depth is
metres along the optical axis (0 = nothing seen). Points come out in the camera frame or, with
the camera's world pose from the reading, in the world frame.
"""

import numpy as np

from legbot.sensors.frames import rotation_matrix


def camera_points(depth, fx, fy, cx, cy, stride=1):
    """(N, 3) points (m, camera frame: x along the axis, y left, z up) of the seen pixels.

    Pixel (u, v) has its centre at (u + 0.5, v + 0.5); ``stride`` keeps every n-th row and column.
    """
    rows, cols = np.mgrid[0:depth.shape[0]:stride, 0:depth.shape[1]:stride]
    d = depth[rows, cols]
    seen = d > 0
    d, u, v = d[seen], cols[seen] + 0.5, rows[seen] + 0.5
    return np.column_stack([d, -(u - cx) / fx * d, -(v - cy) / fy * d])


def world_points(reading, stride=1):
    """(N, 3) world-frame points (m) of a camera Reading's depth image."""
    values = reading.values
    points = camera_points(reading.depth, values["fx"], values["fy"], values["cx"], values["cy"], stride)
    rotation = rotation_matrix(values["orientation"])
    return points @ rotation.T + np.asarray(values["position"])
