"""The decision maker's check of a foothold correction on the measured map (hyq paper, sec. VI-D).

The classifier (legbot.perception.foothold) proposes one of the 9 corrections; the decision
maker of sec. VI-D takes conservative actions away from the obstacle, but the paper gives no
rule for it. Here it reads the map around the foothold and passes over a class whose cell the
map shows unsafe, taking the best-scored class whose cell it shows safe; the classifier's
choice stands when the map shows no cell safe. A cell is safe by the rule the training labels
were made with (legbot.learning.foothold_labels: a flat landing square, within a step height,
no rise in the swing's approach behind it nor on the shin's side of it), and one more: no
rise just ahead of it, where the next swing lifts off; with the thresholds
raised to the map's noise (2 cm depth noise: a rise counts from 5 cm, flatness is the spread
between the 10th and 90th percentile). A new obstacle geometry the linear classifier has not
learned (held-out accuracy on new patterns 0.71) then still does not put a foot on a face.
Frames: the horizontal frame around the foothold, x forward, y left, z above the expected ground.
"""

import numpy as np

from legbot.learning.foothold_labels import APPROACH_M, LAND_HALF_M, MAX_STEP_M, SHIN_M
from legbot.perception.foothold import CELL_M, CLASSES

CHECK_SIDE_PX = 31  # 62 cm: every cell's landing square, approach and shin side (+-0.26 m)
LIFT_CLEAR_M = 0.04  # the next swing lifts off here: no face this close ahead of the landing square
RISE_NOISY_M = 0.05  # a rise this high above the landing spot is a face (2.5 x the depth noise)
FLAT_NOISY_M = 0.04  # largest 10-90 % height spread of a landing square


def _window(hm, pixel_m, x_range, y_range):
    """The pixels of ``hm`` (centred on the foothold) whose centres lie in the x and y ranges (m)."""
    n = hm.shape[0]
    centres = (np.arange(n) - (n - 1) / 2.0) * pixel_m
    rows = (centres >= x_range[0] - 1e-9) & (centres <= x_range[1] + 1e-9)
    cols = (centres >= y_range[0] - 1e-9) & (centres <= y_range[1] + 1e-9)
    return hm[np.ix_(rows, cols)].ravel()


def _second_highest(values):
    return float(np.sort(values)[-2]) if values.size > 1 else float(values.max())


def safe_classes(hm, pixel_m, shin_direction):
    """(9,) bool: which classes' cells the heightmap ``hm`` (square, odd side, centred on the
    foothold, m above the expected ground) shows safe; ``shin_direction`` +1 when the shin rises
    forwards from the foot (knee ahead), -1 backwards, 0 to ignore it."""
    safe = np.zeros(len(CLASSES), dtype=bool)
    for label, (_, (dx, dy)) in enumerate(CLASSES):
        cx, cy = dx * CELL_M, dy * CELL_M
        y_range = (cy - LAND_HALF_M, cy + LAND_HALF_M)
        land = _window(hm, pixel_m, (cx - LAND_HALF_M, cx + LAND_HALF_M), y_range)
        z = float(np.median(land))
        low, high = np.percentile(land, [10, 90])
        ok = high - low <= FLAT_NOISY_M and abs(z) <= MAX_STEP_M
        behind = _window(hm, pixel_m, (cx - LAND_HALF_M - APPROACH_M, cx - LAND_HALF_M - pixel_m / 2), y_range)
        ok = ok and _second_highest(behind) <= z + RISE_NOISY_M
        ahead = _window(hm, pixel_m, (cx + LAND_HALF_M + pixel_m / 2, cx + LAND_HALF_M + LIFT_CLEAR_M), y_range)
        ok = ok and _second_highest(ahead) <= z + RISE_NOISY_M
        if shin_direction:
            near, far = LAND_HALF_M + pixel_m / 2, LAND_HALF_M + SHIN_M
            x_range = (cx + near, cx + far) if shin_direction > 0 else (cx - far, cx - near)
            ok = ok and _second_highest(_window(hm, pixel_m, x_range, y_range)) <= z + RISE_NOISY_M
        safe[label] = ok
    return safe
