"""The decision maker's check of a foothold correction on the measured map (hyq paper, sec. VI-D).

The classifier (legbot.perception.foothold) proposes one of the 9 corrections; the decision
maker of sec. VI-D takes conservative actions away from the obstacle, but the paper gives no
rule for it. Here it reads the map around the foothold and passes over a class whose cell the
map shows unsafe, taking the best-scored class whose cell it shows safe; the classifier's
choice stands when the map shows no cell safe. A cell is safe by the rule the training labels
were made with (legbot.learning.foothold_labels: a flat landing square, within a step height,
no rise in the swing's approach behind it), and one more: no rise just ahead of it, where
the next swing lifts off; with the thresholds raised to the map's noise (2 cm depth noise: a
rise counts from 5 cm, flatness is the spread between the 10th and 90th percentile). The
labels' fixed 8 cm strip on the shin's side is replaced by the shin itself (``shin_margin``):
the leg's kinematics put its shin over the map at touch-down and through the stance, and the
shin of a HyQ front leg landing 10 cm forward lies at 35 deg to the ground, over 20 cm behind
its foot. A new obstacle geometry the linear classifier has not learned (held-out accuracy
on new patterns 0.71) then still does not put a foot on a face nor a shin on an edge.
Frames: the horizontal frame around the foothold, x forward, y left, z above the expected ground.
"""

import numpy as np

from legbot.learning.foothold_labels import APPROACH_M, LAND_HALF_M, MAX_STEP_M
from legbot.perception.foothold import CELL_M, CLASSES

CHECK_SIDE_PX = 31  # 62 cm: every cell's landing square and approach, and most of a shin (+-0.30 m)
LIFT_CLEAR_M = 0.04  # the next swing lifts off here: no face this close ahead of the landing square
RISE_NOISY_M = 0.05  # a rise this high above the landing spot is a face (2.5 x the depth noise)
FLAT_NOISY_M = 0.04  # largest 10-90 % height spread of a landing square
MIN_SEEN = 0.5  # least share of a landing square's pixels that hold map points


def _window(hm, pixel_m, x_range, y_range):
    """The pixels of ``hm`` (centred on the foothold) whose centres lie in the x and y ranges (m)."""
    n = hm.shape[0]
    centres = (np.arange(n) - (n - 1) / 2.0) * pixel_m
    rows = (centres >= x_range[0] - 1e-9) & (centres <= x_range[1] + 1e-9)
    cols = (centres >= y_range[0] - 1e-9) & (centres <= y_range[1] + 1e-9)
    return hm[np.ix_(rows, cols)].ravel()


def _second_highest(values):
    return float(np.sort(values)[-2]) if values.size > 1 else float(values.max())


def safe_classes(hm, pixel_m, seen=None):
    """(9,) bool: which classes' cells the heightmap ``hm`` (square, odd side, centred on the
    foothold, m above the expected ground) shows safe for the foot (the shin: ``shin_margin``);
    with ``seen`` (bool, as ``hm``: the pixels that hold map points), a move to a cell whose
    landing square the camera has mostly not seen is not safe (the map's default height is no
    ground); the nominal foothold there stays, as the blind trot's would."""
    safe = np.zeros(len(CLASSES), dtype=bool)
    for label, (_, (dx, dy)) in enumerate(CLASSES):
        cx, cy = dx * CELL_M, dy * CELL_M
        x_range, y_range = (cx - LAND_HALF_M, cx + LAND_HALF_M), (cy - LAND_HALF_M, cy + LAND_HALF_M)
        land = _window(hm, pixel_m, x_range, y_range)
        z = float(np.median(land))
        low, high = np.percentile(land, [10, 90])
        ok = high - low <= FLAT_NOISY_M and abs(z) <= MAX_STEP_M
        unseen = seen is not None and _window(seen, pixel_m, x_range, y_range).mean() < MIN_SEEN
        ok = ok and not (unseen and label != 0)
        behind = _window(hm, pixel_m, (cx - LAND_HALF_M - APPROACH_M, cx - LAND_HALF_M - pixel_m / 2), y_range)
        ok = ok and _second_highest(behind) <= z + RISE_NOISY_M
        ahead = _window(hm, pixel_m, (cx + LAND_HALF_M + pixel_m / 2, cx + LAND_HALF_M + LIFT_CLEAR_M), y_range)
        safe[label] = ok and _second_highest(ahead) <= z + RISE_NOISY_M
    return safe


def shin_margin(grid, pixel_m, underside, landing_z):
    """Smallest height (m) of a shin above the obstacles under it: ``underside`` (K, 3) are
    points of the shin's lower surface, x and y (m) from the foothold, z (m) above the expected
    ground; ``grid`` the unsmoothed map around the foothold (square, odd side, m above the
    expected ground), each point compared with the highest pixel within one pixel along x of
    it (the shin's width). Only terrain rising more than RISE_NOISY_M above ``landing_z`` (m,
    the foot's ground) counts: the lower shin ends a few mm above the ground the foot stands
    on. Points off the grid are not checked; +inf when nothing counts."""
    n = grid.shape[0]
    rows = np.rint(underside[:, 0] / pixel_m).astype(int) + n // 2
    cols = np.rint(underside[:, 1] / pixel_m).astype(int) + n // 2
    on = (rows >= 1) & (rows < n - 1) & (cols >= 0) & (cols < n)
    terrain = np.max([grid[rows[on] + k, cols[on]] for k in (-1, 0, 1)], axis=0)
    rise = terrain > landing_z + RISE_NOISY_M
    return float(np.min(underside[on, 2][rise] - terrain[rise])) if rise.any() else float("inf")
