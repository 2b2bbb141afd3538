"""drive_to on a synthetic pose: it arrives when the body moves, and names a stall when it does not."""

import pytest

from legbot.locomotion.wheeled_motion import PlanError, Stance, drive_to
from legbot.robots import load_robot

DT = 1 / 60


def test_a_drive_whose_body_moves_arrives_and_one_held_fast_stalls_with_the_reason():
    stance = Stance(load_robot("centauro"))
    pose = [0.0, 0.0, 0.0]

    def moving():
        pose[0] = min(1.0, pose[0] + 0.15 * DT)  # the body rolls on at 0.15 m/s
        return tuple(pose)

    steps = sum(1 for _ in drive_to(stance, moving, (1.0, 0.0), 0.0, DT, tolerance_m=0.01))
    assert pose[0] == 1.0 and steps * DT < 10
    held = drive_to(stance, lambda: (0.4, 0.0, 0.0), (1.0, 0.0), 0.0, DT)  # a wheel against a face
    with pytest.raises(PlanError, match=r"the drive to \(1.00, 0.00\) stalled 0.60 m short"):
        for steps, _ in enumerate(held):
            assert steps * DT < 11
    assert all(speed == 0.0 for speed in stance.speeds.values())
