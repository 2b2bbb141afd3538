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
    reading derived from another sensor's data names that sensor's frame. ``markers``: a topological map to
    draw, {"nodes": (N, 3) world m, "edges": (E, 2) node indices, "colors": (N, 4) rgba}.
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


def first_of_kind(readings, kind):
    """The reading of the first sensor of ``kind`` in a name -> Reading mapping, or None."""
    for reading in readings.values():
        if reading.kind == kind:
            return reading
    return None
