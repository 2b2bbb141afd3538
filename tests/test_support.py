"""Static balance shifts on synthetic feet with known answers."""

import numpy as np
import pytest

from legbot.locomotion.support import balance_shift
from legbot.locomotion.wheeled_motion import support_margin

SQUARE = {"LF": (0.2, 0.1), "RF": (0.2, -0.1), "LH": (-0.2, 0.1), "RH": (-0.2, -0.1)}


def test_no_shift_when_the_com_is_well_inside():
    assert balance_shift(list(SQUARE.values()), (0.0, 0.0), 0.03) == pytest.approx([0.0, 0.0])


def test_one_leg_up_moves_the_com_into_the_triangle_of_the_other_three_with_the_margin():
    feet = [SQUARE[n] for n in ("RF", "LH", "RH")]  # LF up: the com sits on the LH-RF diagonal
    shift = balance_shift(feet, (0.0, 0.0), 0.03)
    assert support_margin(feet, shift) == pytest.approx(0.03, abs=1e-4)
    assert shift[1] < 0 and shift[0] < 0  # away from the lifted LF corner


def test_a_pace_side_pair_puts_the_com_over_its_side_and_a_trot_diagonal_needs_nothing():
    assert balance_shift([SQUARE["RF"], SQUARE["RH"]], (0.02, 0.0), 0.03) == pytest.approx([0.0, -0.1])
    # held back towards the lifted LF and LH: a tip lands on them
    pace = balance_shift([SQUARE["RF"], SQUARE["RH"]], (0.0, 0.0), 0.03, [SQUARE["LF"], SQUARE["LH"]])
    assert pace == pytest.approx([0.0, -0.07])
    trot = balance_shift([SQUARE["RF"], SQUARE["LH"]], (0.0, 0.0), 0.03, [SQUARE["LF"], SQUARE["RH"]])
    assert trot == pytest.approx([0.0, 0.0])


def test_one_foot_down_and_none():
    assert balance_shift([(0.1, 0.2)], (0.0, 0.0), 0.03) == pytest.approx([0.1, 0.2])
    assert np.all(balance_shift([], (0.0, 0.0), 0.03) == 0)
