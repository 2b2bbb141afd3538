"""Elliptical trot trajectories: stroke from the commanded velocity, origin shift through the
first-order filter eight times faster than the swing, continuous foot paths."""

import numpy as np
import pytest

from legbot.locomotion.elliptic_trot import EllipticTrot
from legbot.locomotion.gaits import GAITS

FEET = {"LF": (0.37, 0.32, -0.58), "RF": (0.37, -0.32, -0.58), "LH": (-0.37, 0.32, -0.58), "RH": (-0.37, -0.32, -0.58)}


def _run(trot, t0, t1, dt=1 / 240):
    return [(t, trot.update(t)) for t in np.arange(t0, t1, dt)]


def test_swing_is_the_upper_half_ellipse_and_stance_moves_back_at_the_commanded_velocity():
    trot = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    trot.command(0.5)
    samples = _run(trot, 0.0, 2.0)
    lf = np.array([feet["LF"] for _, feet in samples])
    stroke = 0.5 * 0.5 / 1.7
    assert lf[:, 2].max() == pytest.approx(-0.58 + 0.12, abs=1e-3)
    assert lf[:, 0].max() - lf[:, 0].min() == pytest.approx(stroke, abs=1e-3)
    stance = [(t, f["LF"]) for t, f in samples if not trot.phase("LF", t)[0] and t > 0.6]
    (t0, a), (t1, b) = stance[0], stance[5]
    assert (a[0] - b[0]) / (t1 - t0) == pytest.approx(0.5, rel=0.02)  # the foot moves back at v
    assert np.abs(np.diff(lf, axis=0)).max() < 0.01  # no jumps
    # diagonal pairs swing together, the other pair stands
    assert np.allclose([f["LF"][2] - f["RH"][2] for _, f in samples], 0)
    assert all(min(f["LF"][2], f["RF"][2]) == pytest.approx(-0.58) for _, f in samples)


def test_a_correction_moves_the_touchdown_by_the_offset_within_the_swing():
    trot = EllipticTrot(GAITS.get("trot"), FEET, 1.7, 0.12)
    trot.command(0.25)
    _run(trot, 0.0, 1.0 / 1.7)  # one cycle: LF is lifting off again
    nominal = np.array(FEET["LF"]) + trot.touchdown_offset("LF")
    trot.correct("LF", (0.10, 0.0, 0.0))
    touchdown = 1.0 / 1.7 + 0.5 / 1.7  # one swing later
    _run(trot, 1.0 / 1.7, touchdown)
    landed = trot.update(touchdown)["LF"]
    assert landed == pytest.approx(nominal + [0.10, 0, 0], abs=1e-3)  # filter settled (tau = swing / 8)
    assert trot.tau_s == pytest.approx(0.5 / 1.7 / 8)
