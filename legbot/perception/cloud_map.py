"""A point-cloud map merged from LiDAR scans with the sensor pose of each scan.

The paper (centauro, sec. 2.1) merges rotating-LiDAR scans with SLAM (octomap); here the pose
stored in each LiDAR reading (the simulator's, like motion capture) places the scan in the
world frame. The map keeps the last ``max_scans`` scans, and of the older ones a keyframe
every ``keyframe_m`` of the sensor's path, up to ``keyframes`` of them, so that the views
taken on the way stay (a box's near edge, close to the robot, is below the beams of the last
views; it was seen from farther back) while old views fade out. A robot that stands still
sees the same lines again and again: beyond ``scans_per_view`` scans from one sensor pose
(within STILL_M and STILL_RAD of it) a scan is left out. Each scan keeps its sensor origin,
so that the rays that went through free space can be told (legbot.perception.edge_evidence).
"""

import collections
import math

import numpy as np

from legbot.sensors.frames import rotation_matrix

STILL_M, STILL_RAD = 0.02, math.radians(1.0)  # a sensor that moved less than this is still at the same view


class CloudMap:
    """World-frame points of the last ``max_scans`` LiDAR scans, at most ``scans_per_view``
    (None: all) of them from one sensor pose, and up to ``keyframes`` older scans taken
    ``keyframe_m`` or more apart."""

    def __init__(self, max_scans, scans_per_view=None, keyframes=0, keyframe_m=0.1):
        self.scans, self.origins = collections.deque(), collections.deque()
        self.max_scans, self.keyframes, self.keyframe_m = max_scans, keyframes, keyframe_m
        self.n_keyframes = 0  # the oldest n_keyframes scans are keyframes, the rest the recent window
        self.scans_per_view = scans_per_view
        self.view = None  # (position, rotation, scans kept) of the last view
        self.last_t = None

    def add(self, reading):
        """Merge a LiDAR reading not seen before; returns True when it was new (also when it
        was left out as one more scan of a view that has its scans)."""
        if reading.t == self.last_t:
            return False
        self.last_t = reading.t
        position = np.asarray(reading.values["position"], dtype=np.float64)
        rotation = rotation_matrix(reading.values["orientation"])
        if self.view is not None and self._same_view(position, rotation):
            if self.scans_per_view is not None and self.view[2] >= self.scans_per_view:
                return True
            self.view = (*self.view[:2], self.view[2] + 1)
        else:
            self.view = (position, rotation, 1)
        if len(self.scans) - self.n_keyframes >= self.max_scans:
            self._retire_oldest_recent()
        self.scans.append(reading.points.astype(np.float64) @ rotation.T + position)  # the scan in the world frame
        self.origins.append(position)
        return True

    def _retire_oldest_recent(self):
        """The oldest recent scan leaves the window: kept as a keyframe when it lies keyframe_m
        or more from the last keyframe (the oldest keyframe goes when there are too many)."""
        k = self.n_keyframes
        last = self.origins[k - 1] if k else None
        if self.keyframes and (last is None or float(np.linalg.norm(self.origins[k] - last)) >= self.keyframe_m):
            if k == self.keyframes:
                del self.scans[0], self.origins[0]
            else:
                self.n_keyframes += 1
        else:
            del self.scans[k], self.origins[k]

    def _same_view(self, position, rotation):
        turned = math.acos(max(-1.0, min(1.0, (float(np.trace(rotation @ self.view[1].T)) - 1) / 2)))
        return float(np.linalg.norm(position - self.view[0])) < STILL_M and turned < STILL_RAD

    def clear(self):
        """Forget every scan."""
        self.scans.clear()
        self.origins.clear()
        self.n_keyframes = 0
        self.view = None

    def points(self):
        """All merged points, (N, 3) float64 in the world frame."""
        return np.concatenate(self.scans) if self.scans else np.zeros((0, 3))

    def ray_origins(self):
        """The sensor position of the scan of each point of ``points()``, (N, 3) world frame."""
        if not self.scans:
            return np.zeros((0, 3))
        return np.concatenate([np.broadcast_to(o, s.shape) for o, s in zip(self.origins, self.scans)])

    def __len__(self):
        return len(self.scans)
