"""A point-cloud map merged from LiDAR scans with the sensor pose of each scan.

The paper (centauro, sec. 2.1) merges rotating-LiDAR scans with SLAM (octomap); here the pose
stored in each LiDAR reading (the simulator's, like motion capture) places the scan in the
world frame. The map keeps the last ``max_scans`` scans, so the robot's own motion never
smears it and old views fade out.
"""

import collections

import numpy as np

from legbot.sensors.frames import rotation_matrix


def scan_to_world(reading):
    """The points of a LiDAR reading (sensor frame) in the world frame, (N, 3) float64."""
    rotation = rotation_matrix(reading.values["orientation"])
    return reading.points.astype(np.float64) @ rotation.T + np.asarray(reading.values["position"])


class CloudMap:
    """World-frame points of the last ``max_scans`` LiDAR scans."""

    def __init__(self, max_scans):
        self.scans = collections.deque(maxlen=max_scans)
        self.last_t = None

    def add(self, reading):
        """Merge a LiDAR reading not seen before; returns True when it was new."""
        if reading.t == self.last_t:
            return False
        self.last_t = reading.t
        self.scans.append(scan_to_world(reading))
        return True

    def clear(self):
        """Forget every scan (the paper resets the perception after each crossing)."""
        self.scans.clear()

    def points(self):
        """All merged points, (N, 3) float64 in the world frame."""
        return np.concatenate(self.scans) if self.scans else np.zeros((0, 3))

    def __len__(self):
        return len(self.scans)
