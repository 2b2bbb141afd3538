"""The hyq decision maker's shin check, unseen ground, the mapper's holes and the held landing
spot, on synthetic maps with known answers (HyQ's front knees point back, hind knees forwards)."""

import numpy as np
import pytest

from legbot.locomotion.elliptic_trot import EllipticTrot
from legbot.locomotion.gaits import GAITS
from legbot.perception.foothold_check import CHECK_SIDE_PX
from legbot.readings import Reading
from legbot.robots import load_robot

X = (np.arange(CHECK_SIDE_PX) - (CHECK_SIDE_PX - 1) / 2) * 0.02  # pixel centres along x (m from the foothold)


@pytest.fixture(scope="module")
def vision():
    from legbot.methods.hyq_footholds import FootholdVision

    robot = load_robot("hyq")
    trot = EllipticTrot(GAITS.get("trot"), {leg.name: leg.neutral_foot_xyz for leg in robot.legs}, 1.7, 0.12)
    for state in trot.legs.values():
        state.length = trot.stroke_m(0.25)
    return FootholdVision(robot), {leg.name: leg for leg in robot.legs}, trot


def _bar(far_face_x, height=0.10, depth=0.05):
    """A map (m above the expected ground) with a bar across y whose far face is at ``far_face_x``."""
    row = np.where((X >= far_face_x - depth - 1e-9) & (X <= far_face_x + 1e-9), height, 0.0)
    return row[:, None] * np.ones(CHECK_SIDE_PX)


def test_a_front_foot_landing_just_past_a_bar_puts_its_shin_on_it_and_a_far_one_does_not(vision):
    from legbot.methods.hyq_footholds import SHIN_CLEAR_M

    fv, legs, trot = vision
    near = fv._shin_margin(legs["LF"], trot, np.eye(3), (0, 0), 0.0, _bar(-0.10))
    far = fv._shin_margin(legs["LF"], trot, np.eye(3), (0, 0), 0.0, _bar(-0.28))
    assert near < 0.0 < SHIN_CLEAR_M <= far
    # the hind shin rises forwards: a bar behind the foot is never under it
    assert fv._shin_margin(legs["LH"], trot, np.eye(3), (0, 0), 0.0, _bar(-0.10)) == float("inf")
    # ... but one 10 cm ahead is
    assert fv._shin_margin(legs["LH"], trot, np.eye(3), (0, 0), 0.0, _bar(0.15)) < 0.0


def test_a_front_foot_moved_forward_tilts_its_shin_over_a_bar_it_clears_from_the_nominal_spot(vision):
    fv, legs, trot = vision
    # the same bar 18 cm behind the landing spot, for the nominal cell and for the forward cell
    nominal = fv._shin_margin(legs["RF"], trot, np.eye(3), (0, 0), 0.0, _bar(-0.18))
    forward = fv._shin_margin(legs["RF"], trot, np.eye(3), (1, 0), 0.0, _bar(-0.08))
    assert forward < nominal - 0.02


def test_the_map_check_does_not_move_a_foot_onto_unseen_ground():
    from legbot.perception.foothold import CLASSES
    from legbot.perception.foothold_check import safe_classes

    flat = np.zeros((CHECK_SIDE_PX, CHECK_SIDE_PX))
    seen = np.ones_like(flat, dtype=bool)
    seen[:, (X > 0.05)] = False  # the camera has not seen the left column
    names = {CLASSES[c][0] for c in np.flatnonzero(safe_classes(flat, 0.02, seen))}
    assert names == {"null", "forward", "back", "right", "forward_right", "back_right"}
    # nor the nominal foothold: it stays (what the blind trot would do), no move into the unknown
    names = {CLASSES[c][0] for c in np.flatnonzero(safe_classes(flat, 0.02, np.zeros_like(seen)))}
    assert names == {"null"}


def test_the_mapper_keeps_the_map_under_a_hole_the_self_filter_cut_in_the_new_cloud():
    from legbot.perception.cloud_mapper import CloudMapper

    mapper = CloudMapper()
    grid = np.stack(np.meshgrid(np.arange(0.0, 1.0, 0.01), np.arange(-0.3, 0.3, 0.01)), -1).reshape(-1, 2)
    bar = (np.abs(grid[:, 0] - 0.5) <= 0.025)
    mapper.update(np.column_stack([grid, np.where(bar, 0.10, 0.0)]), [0, 0, 0.6], np.eye(3))
    hole = (np.abs(grid[:, 0] - 0.5) <= 0.1) & (grid[:, 1] > 0.0)  # a leg in front of the bar's left half
    points = mapper.update(np.column_stack([grid[~hole], np.where(bar[~hole], 0.10, 0.0)]), [0, 0, 0.6], np.eye(3))
    left_bar = (np.abs(points[:, 0] - 0.5) <= 0.02) & (points[:, 1] > 0.05)
    assert left_bar.sum() > 20 and points[left_bar, 2] == pytest.approx(0.10)


def test_a_held_landing_follows_the_trunk_that_lags_its_prediction(vision):
    fv, legs, trot = vision
    t = 0.35  # RF swings second in the trot's clock
    assert trot.phase("RF", t)[0]
    trot.legs["RF"].step = 7
    fv.held["RF"] = (7, np.array([1.0, -0.3]), np.array([0.0, 0.0]))

    def pose(x):
        return Reading("pose", "body_pose", t, {"position": [x, 0.0, 0.6], "yaw": 0.0})

    fv.hold_landings(t, trot, pose(1.0 - 0.3708 - trot.touchdown_offset("RF")[0]))
    on_time = trot.legs["RF"].target.copy()
    fv.hold_landings(t, trot, pose(1.0 - 0.3708 - trot.touchdown_offset("RF")[0] - 0.05))  # 5 cm behind
    assert on_time[0] == pytest.approx(0.0, abs=1e-3)
    assert trot.legs["RF"].target[0] == pytest.approx(0.05, abs=1e-3)  # the foot reaches 5 cm further
