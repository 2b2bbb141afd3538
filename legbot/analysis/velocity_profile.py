"""Trunk velocity against the distance walked (hyq paper, Fig. 10), from the logged trajectory.

The forward velocity is the time derivative of the progress along the start heading, averaged
over a sliding ``window_s`` (the paper's trot filters over 1 / (2 f_s) = 0.29 s); the profile
is its mean in ``bin_m`` bins of progress. Lengths in m, times in s.
"""

import numpy as np


def forward_velocity(t, xy, start_yaw, window_s=0.3):
    """(progress m, velocity m/s) at every pose: progress along the start heading and its
    derivative averaged over ``window_s``."""
    heading = np.array([np.cos(start_yaw), np.sin(start_yaw)])
    progress = (np.asarray(xy) - xy[0]) @ heading
    t = np.asarray(t, dtype=float)
    velocity = np.zeros_like(progress)
    for i in range(len(t)):
        j = np.searchsorted(t, t[i] - window_s)
        if t[i] > t[j]:
            velocity[i] = (progress[i] - progress[j]) / (t[i] - t[j])
    return progress, velocity


MAX_BINS = 2000  # the profile covers the first 2000 bins (200 m at 0.1 m) of progress


def velocity_profile(t, xy, start_yaw, bin_m=0.1, window_s=0.3):
    """{"distance_m": bin centres, "velocity_mps": mean velocity per bin, "min_velocity_mps"},
    over the poses with finite numbers (a simulation that blew up logs NaN) and the first
    MAX_BINS bins."""
    progress, velocity = forward_velocity(t, xy, start_yaw, window_s)
    finite = np.isfinite(progress) & np.isfinite(velocity)
    if not finite.all():
        progress, velocity = progress[finite], velocity[finite]
    if len(progress) < 2:
        return {"distance_m": [], "velocity_mps": [], "min_velocity_mps": None}
    edges = np.arange(0.0, min(max(progress.max(), 0.0), MAX_BINS * bin_m) + bin_m, bin_m)
    index = np.digitize(progress, edges) - 1
    distance, mean = [], []
    for k in range(len(edges) - 1):
        inside = index == k
        if inside.any():
            distance.append(round(float(edges[k] + bin_m / 2), 4))
            mean.append(round(float(velocity[inside].mean()), 4))
    return {"distance_m": distance, "velocity_mps": mean, "min_velocity_mps": float(min(mean)) if mean else None}
