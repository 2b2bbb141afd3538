"""Vertical-ladder rungs from a DD-GNG topological map (AQuRo paper, Affordance Detection for
Vertical Ladders: "inlier-outlier" analysis of the map's nodes).

Rungs are horizontal bars across the robot's path (along world y), rails vertical. Nodes above
``min_z_m`` are grouped by height into bands ``band_m`` thick (a 1-D clustering of the sorted
heights with gaps larger than the band). A band is a rung when its inliers (nodes within ``band_m`` of
the band's median height and depth x) spread across at least ``min_span_m`` in y with no gap
wider than ``max_gap_m``; other bands (nodes of one rail, or of both rails at one height with
the empty space between them) are outliers. A rung's position is the median x and z of
its inliers, its extent their y range; graspable points are spaced ``grasp_step_m`` along it,
inset ``grasp_inset_m`` from its ends (the hook paw's width).
"""

import numpy as np


def _bands(z, gap):
    """Index groups of the sorted heights ``z`` split wherever consecutive heights differ by > gap."""
    order = np.argsort(z)
    breaks = np.flatnonzero(np.diff(z[order]) > gap) + 1
    return np.split(order, breaks)


def detect_rungs(nodes, min_z_m=0.05, band_m=0.02, min_span_m=0.15, max_gap_m=0.1, min_nodes=4,
                 grasp_step_m=0.1, grasp_inset_m=0.03):
    """Rungs in ``nodes`` (N, 3) world m: a list of dicts {x, z, y_min, y_max, n_nodes,
    graspable: [[x, y, z], ...]}, lowest first."""
    nodes = np.asarray(nodes, dtype=float)
    high = nodes[nodes[:, 2] > min_z_m]
    rungs = []
    if len(high) < min_nodes:
        return rungs
    for band in _bands(high[:, 2], band_m / 2):
        members = high[band]
        if len(members) < min_nodes:
            continue
        x_med, z_med = np.median(members[:, 0]), np.median(members[:, 2])
        inliers = members[(np.abs(members[:, 0] - x_med) <= band_m) & (np.abs(members[:, 2] - z_med) <= band_m)]
        if len(inliers) < min_nodes:
            continue
        y = np.sort(inliers[:, 1])
        y_min, y_max = float(y[0]), float(y[-1])
        if y_max - y_min < min_span_m or np.diff(y).max() > max_gap_m:
            continue  # an outlier band: rail nodes, narrow across the path or with a gap between the rails
        x, z = float(np.median(inliers[:, 0])), float(np.median(inliers[:, 2]))
        ys = np.arange(y_min + grasp_inset_m, y_max - grasp_inset_m + 1e-9, grasp_step_m)
        rungs.append({"x": x, "z": z, "y_min": y_min, "y_max": y_max, "n_nodes": int(len(inliers)),
                      "graspable": [[x, float(y), z] for y in ys]})
    return rungs
