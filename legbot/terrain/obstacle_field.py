"""The tactile hexapod paper's obstacle fields (sec. 2.2 and 3.2, Fig. 2 and 14).

Ellipsoids of length L (along the walking direction) 2-3 cm, height in the class's interval
(small 3-5 cm, large 6-8 cm) and free width, scattered over a corridor along the path. Density
classes by the distance R between obstacle centres: low R >= 15 cm; high 10 cm < R < 15 cm,
which we read as "every obstacle's nearest neighbour lies in (10, 15) cm".
"""

import dataclasses
import math

import numpy as np

from legbot.config import field

HEIGHT_CLASSES_M = {"small": (0.03, 0.05), "large": (0.06, 0.08)}  # sec. 2.2
DENSITY_SPACING_M = {"low": (0.15, math.inf), "high": (0.10, 0.15)}  # sec. 2.2
# Bounds that keep drawing a field to seconds: each attempt compares with every centre placed so far,
# and a 20 m x 5 m field holds at most a few thousand.
MAX_ATTEMPTS = 20_000  # 5 x the default, which already fills the paper's fields
MAX_LENGTH_M = 20.0  # the paper's fields are 1 and 2 m long
MAX_WIDTH_M = 5.0  # the paper's corridor is 0.5 m wide
MAX_START_X_M = 100.0
OBSTACLE_SIZE_M = (0.001, 5.0)  # obstacle length and width; sizes are rounded to 10 um, so never to 0


@dataclasses.dataclass(frozen=True)
class ObstacleField:
    density: str = field(doc="spacing class: low (R >= 15 cm) or high (10 < R < 15 cm)",
                         choices=tuple(DENSITY_SPACING_M))
    height: str = field(doc="height class: small (3-5 cm) or large (6-8 cm)", choices=tuple(HEIGHT_CLASSES_M))
    start_x: float = field(0.25, doc="first obstacle centre no nearer than this to the start, along the "
                                     "start heading; at most 100 m", unit="m", min=0, max=MAX_START_X_M)
    length_m: float = field(1.0, doc="length of the field along the start heading; at most 20 m (the paper's "
                                     "fields are 1 and 2 m long)", unit="m", gt=0, max=MAX_LENGTH_M)
    width_m: float = field(0.5, doc="width of the field across the start heading; at most 5 m (the paper's is "
                                    "0.5 m)", unit="m", gt=0, max=MAX_WIDTH_M)
    obstacle_length_m: tuple[float, float] = field((0.02, 0.03), doc="range [min, max] of obstacle length L, "
                                                   "each 1 mm to 5 m (sizes are rounded to 10 um)", unit="m",
                                                   min=OBSTACLE_SIZE_M[0], max=OBSTACLE_SIZE_M[1])
    obstacle_width_m: tuple[float, float] = field((0.03, 0.10), doc="range [min, max] of obstacle width W, "
                                                  "each 1 mm to 5 m", unit="m", min=OBSTACLE_SIZE_M[0],
                                                  max=OBSTACLE_SIZE_M[1])
    attempts: int = field(4000, doc=f"random placement attempts (more fills the field more densely), at most "
                                    f"{MAX_ATTEMPTS:,} (the default already fills the paper's fields; each "
                                    f"attempt costs time in `validate` and `run`)", min=1, max=MAX_ATTEMPTS)
    obstacle_mass_kg: float = field(0.0, doc="mass of each obstacle; 0 fixes them to the ground (the paper does "
                                             "not say whether its obstacles were loose)", unit="kg", min=0)
    obstacle_friction: float = field(0.8, doc="lateral friction coefficient of each obstacle", min=0)

    def __post_init__(self):
        for name in ("obstacle_length_m", "obstacle_width_m"):
            low_high = getattr(self, name)
            if low_high and None not in low_high and low_high[0] > low_high[1]:
                raise ValueError(f"{name}: expected a range [min, max] with min <= max, found {list(low_high)}")


def place_centres(spacing, length, width, attempts, rng):
    """Obstacle centres (N, 2) in a length x width rectangle whose nearest-neighbour distances
    all lie in ``spacing`` = (min, max) (m); dart throwing, every candidate drawn from ``rng``.
    """
    low, high = spacing
    centres = np.empty((64, 2))  # filled up to ``count``, doubled when full: no list re-copied per attempt
    count = 0
    for _ in range(attempts):
        candidate = rng.uniform((0.0, -width / 2), (length, width / 2))
        if count and not low <= np.min(np.linalg.norm(centres[:count] - candidate, axis=1)) < high:
            continue
        if count == len(centres):
            centres = np.concatenate([centres, np.empty_like(centres)])
        centres[count] = candidate
        count += 1
    return centres[:count].copy()


def generate(spec, start_xy, start_yaw, seed):
    """The obstacle dicts (scenario ``obstacles`` entries) of a field along the start heading."""
    rng = np.random.default_rng([seed, 1729])
    centres = place_centres(DENSITY_SPACING_M[spec.density], spec.length_m, spec.width_m, spec.attempts, rng)
    h_low, h_high = HEIGHT_CLASSES_M[spec.height]
    cos, sin = math.cos(start_yaw), math.sin(start_yaw)
    obstacles = []
    for along, across in centres:
        along += spec.start_x
        x = start_xy[0] + along * cos - across * sin
        y = start_xy[1] + along * sin + across * cos
        size = [float(rng.uniform(*spec.obstacle_length_m)), float(rng.uniform(*spec.obstacle_width_m)),
                float(rng.uniform(h_low, h_high))]
        obstacles.append({"type": "ellipsoid", "position": [round(float(x), 5), round(float(y), 5)],
                          "size": [round(s, 5) for s in size], "yaw_deg": round(math.degrees(start_yaw), 5),
                          "mass_kg": spec.obstacle_mass_kg, "friction": spec.obstacle_friction})
    return obstacles
