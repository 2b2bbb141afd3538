"""What sensors hand to controllers and the recorder: one Reading per sensor sample."""

import dataclasses

import numpy as np


@dataclasses.dataclass
class Reading:
    """One sample of one sensor at simulation time ``t`` (s).

    ``values`` holds JSON-friendly fields (numbers, lists, strings, bools) in SI units.
    ``image`` is an (H, W, 3) uint8 RGB array, ``depth`` an (H, W) float32 array of metres
    along the optical axis, ``points`` an (N, 3) float32 array in the sensor frame (x forward,
    y left, z up); each is None when the sensor has none. ``frame_id``: the frame of image,
    depth and points in the log, None for the sensor's own frame (named after the sensor); a
    reading derived from another sensor's data names that sensor's frame (and "world" a map
    the controller built). ``markers``: a topological map to draw, {"nodes": (N, 3) world m,
    "edges": (E, 2) node indices, "colors": (N, 4) rgba}. ``boxes``: oriented boxes to draw in
    the frame ``frame_id`` names, dicts {position [x, y, z] centre (m), yaw (rad), size [sx, sy,
    sz] full extents (m), color [r, g, b, a] 0..1}. ``grid``: a GridMap (a 2-D map such as a
    heightmap), in the frame ``frame_id`` names.
    """

    sensor: str
    kind: str
    t: float
    values: dict
    image: np.ndarray | None = None
    depth: np.ndarray | None = None
    points: np.ndarray | None = None
    frame_id: str | None = None
    markers: dict | None = None
    boxes: list | None = None
    grid: "GridMap | None" = None


@dataclasses.dataclass
class GridMap:
    """A 2-D grid of float values: ``cells`` (rows, cols), row i along the grid frame's x and
    column j along its y, ``cell_m`` the cell size (m); the grid frame's origin (the corner of
    cell (0, 0)) is at ``position`` (m) with ``orientation`` (x, y, z, w) in the reading's frame."""

    cells: np.ndarray
    cell_m: float
    position: tuple
    orientation: tuple = (0.0, 0.0, 0.0, 1.0)


def first_of_kind(readings, kind):
    """The reading of the first sensor of ``kind`` in a name -> Reading mapping, or None."""
    for reading in readings.values():
        if reading.kind == kind:
            return reading
    return None
