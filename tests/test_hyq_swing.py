"""The swing over an obstacle: the map's highest terrain under a foot's path (synthetic clouds
with known answers) and the shaped swing that lifts first and shifts after."""

import math

import numpy as np
import pytest

from legbot.locomotion.elliptic_trot import EllipticTrot
from legbot.locomotion.gaits import GAITS
from legbot.perception.heightmap import MapIndex, path_top, to_horizontal

FEET = {"LF": (0.37, 0.32, -0.58), "RF": (0.37, -0.32, -0.58), "LH": (-0.37, 0.32, -0.58), "RH": (-0.37, -0.32, -0.58)}


def _ground_with_bar(bar_x, bar_depth, bar_height, y_range=(-1.0, 1.0)):
    """A 1 cm point grid of flat ground (z 0) with a bar across y of the given x, depth and height."""
    xy = np.stack(np.meshgrid(np.arange(-0.5, 1.5, 0.01), np.arange(-1.0, 1.0, 0.01)), -1).reshape(-1, 2)
    on_bar = (np.abs(xy[:, 0] - bar_x) <= bar_depth / 2) & (xy[:, 1] >= y_range[0]) & (xy[:, 1] <= y_range[1])
    return np.column_stack([xy, np.where(on_bar, bar_height, 0.0)])


def test_path_top_is_the_bar_height_when_the_path_crosses_it_and_the_ground_when_it_passes_beside():
    points = _ground_with_bar(0.5, 0.05, 0.10)
    assert path_top(points, (0.35, 0.0), (0.65, 0.0), 0.04, default_z=0.0)[0] == pytest.approx(0.10, abs=0.015)
    assert path_top(points, (0.1, 0.0), (0.4, 0.0), 0.04, default_z=0.0)[0] == pytest.approx(0.0, abs=0.01)
    # a short bar beside the path (y 0.2 .. 0.6) is not under it; a diagonal path over the bar is
    beside = _ground_with_bar(0.5, 0.05, 0.12, y_range=(0.2, 0.6))
    assert path_top(beside, (0.35, 0.0), (0.65, 0.0), 0.04, default_z=0.0)[0] == pytest.approx(0.0, abs=0.01)
    assert path_top(beside, (0.35, 0.2), (0.65, 0.5), 0.04, default_z=0.0)[0] == pytest.approx(0.12, abs=0.02)


def test_the_map_index_reads_the_path_in_the_horizontal_frame_of_a_turned_base():
    points = _ground_with_bar(0.5, 0.05, 0.10)
    base, yaw = np.array([0.0, 0.6, 0.6]), -math.pi / 2  # facing -y: the bar across x lies to its left
    index = MapIndex(points)
    start, end = np.array([0.0, 0.35]), np.array([0.0, 0.65])  # a path to the left, across the bar
    expected = path_top(to_horizontal(points, base, yaw), start, end, 0.04, default_z=-0.6)
    assert expected[0] == pytest.approx(-0.5, abs=0.015) and expected[1] == 1.0  # every pixel seen
    assert index.path_top(base, yaw, start, end, 0.04, default_z=-0.6) == pytest.approx(expected, abs=1e-12)
    # beyond the mapped ground (world x > 1.5 m) the path is unseen: the caller is told so
    unseen = path_top(to_horizontal(points, base, yaw), (0.0, 2.1), (0.0, 2.3), 0.04, default_z=-0.6)
    assert unseen == (-0.6, 0.0)


def _swing(trot, leg, correction, apex, shaped=True, retreat=0.0, dt=1 / 240):
    """Run ``trot`` to ``leg``'s next lift-off, correct it there, and return the swing's foot targets."""
    t, period = 0.0, trot.period_s
    while not (trot.phase(leg, t)[0] and t > period / 2):  # past the first swing, at the next lift-off
        trot.update(t)
        t += dt
    trot.update(t)
    trot.correct(leg, correction, apex_m=apex, shaped=shaped, retreat_m=retreat)
    lift_off = np.array(FEET[leg]) + trot.lift_off_offset(leg)
    samples = []
    while trot.phase(leg, t)[0]:
        samples.append(trot.update(t)[leg])
        t += dt
    return lift_off, np.array(samples), trot


def test_a_shaped_swing_rises_to_its_apex_before_it_moves_and_lands_on_the_corrected_foothold():
    trot = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    trot.command(0.5)
    lift_off, path, trot = _swing(trot, "LF", (0.10, 0.0, 0.0), apex=0.18)
    nominal = np.array(FEET["LF"]) + [0.5 * 0.5 / 1.7 / 2, 0.0, 0.0]
    assert path[:, 2].max() == pytest.approx(-0.58 + 0.18, abs=1e-3)  # the raised apex
    low = path[:, 2] < -0.58 + 0.15  # below 15 cm the foot stays within 2 cm of its lift-off x ...
    first_high = int(np.argmax(~low))
    assert np.abs(path[:first_high, 0] - lift_off[0]).max() < 0.02
    assert path[-1] == pytest.approx(nominal + [0.10, 0, 0], abs=0.01)  # ... and lands 10 cm ahead
    assert np.abs(np.diff(path, axis=0)).max() < 0.02  # no jumps


def test_a_shaped_step_up_rises_first_and_an_unshaped_swing_is_the_ellipse():
    trot = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    trot.command(0.25)
    _, path, _ = _swing(trot, "RH", (0.0, 0.0, 0.10), apex=0.08)
    half = len(path) // 2
    assert path[:half, 2].max() == pytest.approx(-0.58 + 0.10 + 0.08, abs=0.01)  # over the step by mid-swing (filter lag)
    assert path[-1, 2] == pytest.approx(-0.58 + 0.10, abs=0.01)
    plain = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    plain.command(0.25)
    _, ellipse, _ = _swing(plain, "RH", (0.0, 0.0, 0.0), apex=None, shaped=False)
    s = (np.arange(len(ellipse)) + 0.5) / len(ellipse)
    assert ellipse[:, 2] == pytest.approx(-0.58 + 0.12 * np.sin(np.pi * s), abs=5e-3)


def test_the_map_check_passes_over_cells_on_a_bar_and_its_approach():
    from legbot.perception.foothold import CLASSES
    from legbot.perception.foothold_check import CHECK_SIDE_PX, safe_classes

    n = CHECK_SIDE_PX
    x = (np.arange(n) - (n - 1) / 2) * 0.02
    rng = np.random.default_rng(0)
    flat = rng.normal(0.0, 0.01, (n, n))  # the smoothed map's noise on flat ground
    assert safe_classes(flat, 0.02).all()
    # a 10 cm bar, 6 cm deep, across the path from x 0.12 to 0.18 ahead of the foothold
    bar = flat + np.where((x >= 0.12) & (x <= 0.18), 0.10, 0.0)[:, None]
    names = {CLASSES[c][0] for c in np.flatnonzero(safe_classes(bar, 0.02))}
    assert "null" in names and "left" in names  # landing 12 cm short of the face: safe
    assert "forward" not in names  # the forward cell (0.06 .. 0.14) lands on the face
    # a bar just behind the foothold (its far face 2 cm behind): the swing would come down on it
    behind = flat + np.where((x >= -0.08) & (x <= -0.02), 0.10, 0.0)[:, None]
    names = {CLASSES[c][0] for c in np.flatnonzero(safe_classes(behind, 0.02))}
    assert "null" not in names and "forward" in names


def test_a_shaped_swing_off_a_face_backs_off_while_it_lifts_and_still_lands_on_its_foothold():
    trot = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    trot.command(0.25)
    lift_off, path, _ = _swing(trot, "RF", (0.0, 0.0, 0.0), apex=0.16)
    backed = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    backed.command(0.25)
    _, retreating, _ = _swing(backed, "RF", (0.0, 0.0, 0.0), apex=0.16, retreat=0.04)
    risen = int(np.argmax(retreating[:, 2] > -0.58 + 0.15))
    assert retreating[risen, 0] < lift_off[0] - 0.02  # 2+ cm behind its lift-off point once up at 15 cm
    assert retreating[-1] == pytest.approx(path[-1], abs=1e-3)  # the same touchdown
