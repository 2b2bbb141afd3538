"""A 2-D occupancy grid from obstacle points, inflated by the robot's footprint, and A* on it
(the centauro paper's drive-around: ROS navigation's A* global planner on an inflated grid).

The grid is world-aligned: cell (i, j) covers x in [x0 + i c, x0 + (i+1) c), y likewise.
Inflation grows every occupied cell by a rectangle of half sizes ``inflate_xy`` (m), the
robot's footprint plus a margin for a robot that keeps its heading along x (OpenCV dilate).
A* runs on the 8-connected free cells with networkx, Euclidean heuristic.
"""

import dataclasses
import math

import cv2
import networkx as nx
import numpy as np


@dataclasses.dataclass(frozen=True)
class Grid:
    """An occupancy grid: ``occupied`` (nx, ny) bool of raw obstacle cells, ``inflated`` the same
    grown by the footprint, origin (m) of cell (0, 0) and the cell size (m)."""

    occupied: np.ndarray
    inflated: np.ndarray
    origin: tuple
    cell_m: float

    def index(self, xy):
        """The (i, j) cell of world point ``xy``, or None outside the grid."""
        i = int(math.floor((xy[0] - self.origin[0]) / self.cell_m))
        j = int(math.floor((xy[1] - self.origin[1]) / self.cell_m))
        if 0 <= i < self.occupied.shape[0] and 0 <= j < self.occupied.shape[1]:
            return i, j
        return None

    def centre(self, ij):
        """World x-y (m) of the centre of cell ``ij``."""
        return (self.origin[0] + (ij[0] + 0.5) * self.cell_m, self.origin[1] + (ij[1] + 0.5) * self.cell_m)


def build_grid(points_xy, lo, hi, cell_m, inflate_xy):
    """The Grid over the box ``lo``..``hi`` (m, world x-y) with ``points_xy`` (N, 2) occupied."""
    shape = (max(1, int(math.ceil((hi[0] - lo[0]) / cell_m))), max(1, int(math.ceil((hi[1] - lo[1]) / cell_m))))
    occupied = np.zeros(shape, bool)
    if len(points_xy):
        ij = np.floor((np.asarray(points_xy) - np.asarray(lo)) / cell_m).astype(int)
        inside = (ij[:, 0] >= 0) & (ij[:, 0] < shape[0]) & (ij[:, 1] >= 0) & (ij[:, 1] < shape[1])
        occupied[ij[inside, 0], ij[inside, 1]] = True
    kx, ky = (2 * int(math.ceil(v / cell_m)) + 1 for v in inflate_xy)
    kernel = np.ones((kx, ky), np.uint8)
    inflated = cv2.dilate(occupied.astype(np.uint8), kernel).astype(bool)
    return Grid(occupied, inflated, (float(lo[0]), float(lo[1])), float(cell_m))


def free_graph(free):
    """networkx graph of the 8-connected free cells of the bool array ``free`` (node = i * ny + j;
    a diagonal step needs both cells beside it free), edge weights the step lengths in cells."""
    nx_, ny = free.shape
    graph = nx.Graph()
    graph.add_nodes_from((np.flatnonzero(free)).tolist())
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        a = free[: nx_ - di, max(0, -dj): ny - max(0, dj)]
        b = free[di:, max(0, dj): ny - max(0, -dj) if dj < 0 else ny]
        ok = a & b
        if di and dj:
            ok &= free[di:, max(0, -dj): ny - max(0, dj)] & free[: nx_ - di, max(0, dj): ny - max(0, -dj) if dj < 0 else ny]
        i, j = np.nonzero(ok)
        j = j + max(0, -dj)
        weight = math.sqrt(di * di + dj * dj)
        graph.add_weighted_edges_from(zip((i * ny + j).tolist(), ((i + di) * ny + j + dj).tolist(),
                                          [weight] * len(i)))
    return graph


def astar(grid, start_xy, goal_xy):
    """World x-y waypoints (m) of the shortest 8-connected free path from ``start_xy`` to
    ``goal_xy``, or None when either end is blocked or outside, or no path exists."""
    start, goal = grid.index(start_xy), grid.index(goal_xy)
    if start is None or goal is None or grid.inflated[start] or grid.inflated[goal]:
        return None
    ny = grid.inflated.shape[1]
    graph = free_graph(~grid.inflated)

    def distance(a, b):
        return math.hypot(a // ny - b // ny, a % ny - b % ny)

    try:
        nodes = nx.astar_path(graph, start[0] * ny + start[1], goal[0] * ny + goal[1], heuristic=distance)
    except nx.NetworkXNoPath:
        return None
    return [grid.centre((n // ny, n % ny)) for n in nodes]


def thin_path(path, spacing_m):
    """Waypoints at least ``spacing_m`` apart along ``path`` (first and last kept)."""
    if not path:
        return []
    kept = [path[0]]
    for point in path[1:-1]:
        if math.dist(point, kept[-1]) >= spacing_m:
            kept.append(point)
    kept.append(path[-1])
    return kept


def first_free_along(grid, start_xy, end_xy, from_m, back_to_m=None):
    """The point of the segment ``start_xy`` -> ``end_xy`` ``from_m`` (m) from its start when its
    cell of ``grid`` is free (not inflated); else the free point nearest it going back, no
    nearer the start than ``back_to_m`` (a gap between two obstacles' footprints); else the first
    free point after it; ``end_xy`` when there is none. Points are one cell apart. A detour
    target inside another obstacle's footprint so moves back into the gap before that obstacle,
    or on past it when the footprints leave no gap."""
    start, end = np.asarray(start_xy, float), np.asarray(end_xy, float)
    length = float(np.linalg.norm(end - start))
    back = [] if back_to_m is None else np.arange(from_m - grid.cell_m, back_to_m, -grid.cell_m)
    for along in [from_m, *back, *np.arange(from_m + grid.cell_m, length, grid.cell_m)]:
        point = start + (end - start) * (along / length)
        ij = grid.index(point)
        if ij is not None and not grid.inflated[ij]:
            return tuple(point)
    return tuple(end)
