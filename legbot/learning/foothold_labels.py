"""Terrain patterns around a foothold and the correction that lands a foot on flat, safe ground.

The hyq paper trains its classifier on 33 terrain patterns (stairs, bars, logs, stones; sec.
V-A), each labelled per leg. A pattern here is a set of primitives (boxes, logs along y, a
lower ground for steps down) in the foothold frame: the nominal foothold at the origin, x
forward, y left, z up, z = 0 the ground the foot expects. ``label`` reads the exact terrain
height on a 1 cm grid and applies the rule of the decision maker's conservative actions
(sec. VI-D, Fig. 8), for one leg:

- a cell is safe when its landing square (the 4 cm foot and tracking margin around the cell
  centre) is flat (2 cm), within a step height of the expected ground, the last 6 cm of the
  swing's approach behind it rise no more than 3 cm above it (else the foot hits a vertical
  face: a frontal collision), and the 8 cm on the shin's side of it neither (else the shin
  hits it: front knees point back, hind knees forwards);
- the nominal foothold stays when it is safe; otherwise the safe cell with the smallest move
  wins, forward before backward before sideways (outward first), so that a whole cell (10 cm)
  separates the foothold from the obstacle's uncertain edge; with no safe cell, null.
"""

import dataclasses

import numpy as np

from legbot.perception.foothold import CLASSES, CELL_M

GRID_M = 0.01  # labelling resolution
HALF_EXTENT_M = 0.30  # the labelling grid covers +-0.30 m around the foothold
LAND_HALF_M = 0.04  # foot radius 2 cm + 2 cm tracking error (sec. VI-C3: 0.5-4 cm)
FLAT_M = 0.02
RISE_M = 0.03
APPROACH_M = 0.06
SHIN_M = 0.08
MAX_STEP_M = 0.12  # the step height


@dataclasses.dataclass(frozen=True)
class Box:
    """An axis-aligned box: x, y and z ranges (m) in the foothold frame."""

    x: tuple
    y: tuple
    z: tuple


@dataclasses.dataclass(frozen=True)
class Log:
    """A cylinder lying along y: centre x (m), radius (m), resting on z = ``base_z``."""

    x: float
    radius: float
    base_z: float = 0.0


@dataclasses.dataclass(frozen=True)
class Pattern:
    """A terrain pattern: its family, primitives and the height of the open ground (m)."""

    family: str
    parts: tuple
    ground_z: float = 0.0


def shifted(pattern, dx, dy):
    """``pattern`` seen from a foothold at (dx, dy) (m): every part moved by (-dx, -dy)."""
    parts = []
    for part in pattern.parts:
        if isinstance(part, Box):
            parts.append(Box((part.x[0] - dx, part.x[1] - dx), (part.y[0] - dy, part.y[1] - dy), part.z))
        else:
            parts.append(Log(part.x - dx, part.radius, part.base_z))
    return Pattern(pattern.family, tuple(parts), pattern.ground_z)


def height_grid(pattern, half=HALF_EXTENT_M, step=GRID_M):
    """(xs, ys, heights): the terrain height (m) on a square grid around the foothold."""
    xs = np.arange(-half, half + 1e-9, step)
    ys = np.arange(-half, half + 1e-9, step)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    h = np.full(gx.shape, pattern.ground_z)
    for part in pattern.parts:
        if isinstance(part, Box):
            inside = (gx >= part.x[0]) & (gx <= part.x[1]) & (gy >= part.y[0]) & (gy <= part.y[1])
            h = np.where(inside, np.maximum(h, part.z[1]), h)
        else:
            dx = gx - part.x
            top = part.base_z + part.radius + np.sqrt(np.clip(part.radius ** 2 - dx ** 2, 0, None))
            h = np.where(np.abs(dx) <= part.radius, np.maximum(h, top), h)
    return xs, ys, h


def _window(xs, ys, h, x_range, y_range):
    sel_x = (xs >= x_range[0] - 1e-9) & (xs <= x_range[1] + 1e-9)
    sel_y = (ys >= y_range[0] - 1e-9) & (ys <= y_range[1] + 1e-9)
    return h[np.ix_(sel_x, sel_y)]


def safe_cells(pattern, shin_direction):
    """class -> (safe, landing height m) for every decision-grid cell; ``shin_direction`` is
    +1 when the shin rises forwards from the foot (knee ahead), -1 backwards, 0 to ignore it."""
    xs, ys, h = height_grid(pattern)
    result = {}
    for label, (_, (dx, dy)) in enumerate(CLASSES):
        cx, cy = dx * CELL_M, dy * CELL_M
        y_range = (cy - LAND_HALF_M, cy + LAND_HALF_M)
        land = _window(xs, ys, h, (cx - LAND_HALF_M, cx + LAND_HALF_M), y_range)
        z = float(np.median(land))
        ok = land.max() - land.min() <= FLAT_M and abs(z) <= MAX_STEP_M
        behind = _window(xs, ys, h, (cx - LAND_HALF_M - APPROACH_M, cx - LAND_HALF_M), y_range)
        ok = ok and behind.max() <= z + RISE_M
        if shin_direction:
            near, far = LAND_HALF_M, LAND_HALF_M + SHIN_M
            x_range = (cx + near, cx + far) if shin_direction > 0 else (cx - far, cx - near)
            ok = ok and _window(xs, ys, h, x_range, y_range).max() <= z + RISE_M
        result[label] = (bool(ok), z)
    return result


def preference(left_side):
    """Class labels in the order the conservative rule tries them (after null)."""
    outward, inward = ("left", "right") if left_side else ("right", "left")
    names = ["forward", "back", outward, inward, f"forward_{outward}", f"forward_{inward}",
             f"back_{outward}", f"back_{inward}"]
    index = {name: i for i, (name, _) in enumerate(CLASSES)}
    return [index[name] for name in names]


def label(pattern, shin_direction, left_side):
    """The correction class of ``pattern`` for a leg (see the module docstring)."""
    cells = safe_cells(pattern, shin_direction)
    if cells[0][0]:
        return 0
    for candidate in preference(left_side):
        if cells[candidate][0]:
            return candidate
    return 0
