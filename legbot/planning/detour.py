"""The drive-around's geometry (the centauro paper, sec. 2.2: A* on an occupancy grid inflated
by the robot's footprint): the grid around robot and goal, the detour's target past the
obstacle on the way to the goal, and the way back along the robot's own path.

World x-y, metres. A detour is planned with legbot.planning.occupancy.astar on ``detour_grid``
from the robot to ``target_beyond`` and followed through waypoints ``WAYPOINT_M`` apart.
"""

import math

import numpy as np

from legbot.planning.occupancy import build_grid, first_free_along

WAYPOINT_M = 0.25  # a detour's waypoints are this far apart (legbot.planning.occupancy.thin_path)
GRID_BORDER_M = 2.0  # the grid reaches this far beyond the robot and the goal on every side


def half_sizes(feet_xy, wheel_radius_m, wheel_half_width_m):
    """Half length and half width (m) of the footprint of wheels at body-frame ``feet_xy``
    (leg -> (x, y)): the farthest wheel centre plus the wheel's radius along x, plus its half
    width along y."""
    return (max(abs(f[0]) for f in feet_xy.values()) + wheel_radius_m,
            max(abs(f[1]) for f in feet_xy.values()) + wheel_half_width_m)


def detour_grid(cells, here_xy, goal_xy, cell_m, half_xy, margin_m):
    """The occupancy grid of obstacle ``cells`` (N, >= 2; x, y first) over robot and goal and
    GRID_BORDER_M around them, inflated by the footprint's ``half_xy`` (m) plus ``margin_m``."""
    here, goal = np.asarray(here_xy, float), np.asarray(goal_xy, float)
    points = cells[:, :2] if len(cells) else np.zeros((0, 2))
    inflate = (half_xy[0] + margin_m, half_xy[1] + margin_m)
    lo = np.minimum(here, goal) - GRID_BORDER_M
    hi = np.maximum(here, goal) + GRID_BORDER_M
    return build_grid(points, lo, hi, cell_m, inflate)


def target_beyond(grid, here_xy, goal_xy, boxes, half_length_m, margin_m):
    """The point on the line to the goal past ``boxes`` (segmentation Boxes, views of one
    obstacle) by the robot's ``half_length_m`` plus ``margin_m`` and two cells, or the goal
    when that is nearer; moved to a free cell of ``grid`` by first_free_along when another
    footprint covers it."""
    here, goal = np.asarray(here_xy, float), np.asarray(goal_xy, float)
    length = float(np.linalg.norm(goal - here))
    direction = (goal - here) / max(length, 1e-9)
    far = max(float(((box.corners() - here) @ direction).max()) for box in boxes)
    along = far + half_length_m + margin_m + 2 * grid.cell_m
    return tuple(goal) if along >= length else first_free_along(grid, here, goal, along, far)


def path_back(trail, here, length_m, spacing_m):
    """Waypoints back along ``trail`` (x-y points, newest last) from ``here``, about
    ``spacing_m`` apart, ending ``length_m`` along it or at the trail's oldest point."""
    waypoints, travelled, last = [], 0.0, tuple(here)
    for point in reversed(trail):
        travelled += math.dist(last, point)
        last = point
        if travelled >= length_m or math.dist(waypoints[-1] if waypoints else here, point) >= spacing_m:
            waypoints.append(point)
        if travelled >= length_m:
            return waypoints
    if trail and (not waypoints or waypoints[-1] != trail[0]):
        waypoints.append(trail[0])
    return waypoints
