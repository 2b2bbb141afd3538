"""The AQuRo CPG network (paper eqs 1-7, Table 6) without physics: gains, rhythm, spikes."""

import math

import numpy as np
import pytest

from legbot.analysis.gaits import cycles, label_quadruped
from legbot.locomotion.cpg_network import LEG_ORDER, W_RG, CpgConstants, CpgNetwork, gain_a, gain_b


def test_feedback_gains_follow_eqs_4_and_5():
    assert gain_a(15 / 8) == pytest.approx(1.5)  # sigmoid midpoint at S = 1.875
    assert gain_a(0.0) == pytest.approx(3 / (1 + math.exp(15)))
    assert gain_b(2.0) == pytest.approx(2.0)  # peak at S = 2
    assert gain_b(1.5) == pytest.approx(1.0)  # half at |2 S - 4| = 1


def test_w_rg_row_4_is_read_as_1_32():
    assert W_RG[3, 1] == pytest.approx(1.32)
    assert sorted(W_RG[3]) == sorted(W_RG[0])


def _idealised(s_stim, steps=6000, swing_s=0.3, injured_leg=None, swing_sign=1.0):
    """Swing onsets per leg with feedback from an ideal body: a spiking leg swings swing_s and
    the stance legs share the weight."""
    net, left = CpgNetwork(CpgConstants(swing_sign=swing_sign), seed=0), np.zeros(4)
    onsets = [[] for _ in range(4)]
    injured = np.zeros(4)
    if injured_leg is not None:
        injured[LEG_ORDER.index(injured_leg)] = 1
    for k in range(steps):
        swing = (left > 0).astype(float)
        stance = 1 - swing
        spikes = net.step(s_stim, stance / max(1, stance.sum()), swing, injured)
        for i in np.flatnonzero(spikes & (left <= 0) & (injured == 0)):
            onsets[i].append(k * 0.01)
        left = np.where(spikes & (left <= 0), swing_s, left - 0.01)
    return [np.array(o) for o in onsets]


def _lags(onsets, after=30.0):
    ref = onsets[0][onsets[0] > after]
    period = np.diff(ref).mean()
    return period, [float(((o[o >= ref[0]][0] - ref[0]) / period) % 1) for o in onsets]


def _gait(s_stim, swing_s=0.3, **kw):
    """gaits.py's label of the idealised network's last cycles (lags relative to LH)."""
    period, lags = _lags(_idealised(s_stim, swing_s=swing_s, **kw))
    lags = dict(zip(LEG_ORDER, lags))
    return label_quadruped({n: (lags[n] - lags["LH"]) % 1 for n in LEG_ORDER}, 1 - swing_s / period)


@pytest.mark.parametrize("swing_s", [0.3, 0.8])
def test_the_gait_changes_with_the_stimulus_alone(swing_s):
    # only S_STIM changes: G_STIM,B's bell (eq 5) couples the ipsilateral legs through W_NS around
    # S = 1.5-1.75, G_STIM,A's sigmoid (eq 4) the diagonals through W_SR above it
    assert [_gait(s, swing_s) for s in (1.0, 1.25, 1.5, 1.75, 2.5)] == \
        ["diagonal walk", "diagonal walk", "pace", "pace", "trot"]


def test_with_eq_3_w_sr_sign_as_printed_no_trot_emerges():
    # the printed minus on the W_SR swing term: the diagonals never pair, S = 3 walks again
    assert [_gait(s, 0.8, swing_sign=-1.0) for s in (1.0, 1.75, 3.0)] == ["diagonal walk", "pace", "diagonal walk"]


def test_the_rhythm_speeds_up_with_the_stimulus():
    periods = [_lags(_idealised(s))[0] for s in (1.0, 1.5, 2.5)]
    assert periods[0] > periods[1] > periods[2]
    assert periods[0] / periods[2] > 2.5  # eqs 1-2 scale time by tau_f S_STIM, the swing feedback speeds it further


def test_no_stimulus_no_rhythm():
    assert all(len(o) <= 1 for o in _idealised(0.0, steps=2000))


@pytest.mark.parametrize("s_stim", [1.5, 2.0, 2.5, 3.0])
@pytest.mark.parametrize("leg", ["LF", "RH", "LH", "RF"])
def test_an_injured_leg_gets_no_swing_and_the_other_three_keep_stepping(leg, s_stim):
    onsets = _idealised(s_stim, swing_s=0.8, injured_leg=leg)
    hurt = LEG_ORDER.index(leg)
    assert len(onsets[hurt]) == 0
    counts = [len(onsets[i]) for i in range(4) if i != hurt]
    assert min(counts) >= 6, counts


def _ramp_gaits(order, per_step=0.0004):
    """gaits.py's labels of the idealised network's cycles along a ramp (S_STIM = step x per_step,
    to 4) with the paper's legs 1-4 read as ``order``; each swing lasts 0.4 of the leg's last
    cycle, at most 1.2 s (the cpg controller's defaults)."""
    net, left, last, swings = CpgNetwork(seed=0), np.zeros(4), [None] * 4, []
    steps = int(4.0 / per_step)
    for k in range(steps):
        swing = (left > 0).astype(float)
        stance = 1 - swing
        spikes = net.step(k * per_step, stance / max(1, stance.sum()), swing, np.zeros(4))
        for i in np.flatnonzero(spikes & (left <= 0)):
            left[i] = min(1.2, 0.4 * (k * 0.01 - last[i])) if last[i] is not None else 1.2
            last[i] = k * 0.01
        left -= 0.01
        swings.append(swing)
    swings, t = np.array(swings), np.arange(steps) * 0.01
    return [c.gait for c in cycles(t, {leg: swings[:, i] == 0 for i, leg in enumerate(order)})[1]]


def test_along_a_ramp_the_network_walks_paces_then_trots_in_the_papers_order():
    labels = _ramp_gaits(LEG_ORDER)
    assert {"diagonal walk", "pace", "trot"} <= set(labels)
    assert labels.index("diagonal walk") < labels.index("pace") < labels.index("trot")
    assert labels[-5:] == ["trot"] * 5  # the trot holds to S_STIM 4
    # read as LF, RH, LH, RF the same weights trot before they pace: not the paper's order
    other = _ramp_gaits(("LF", "RH", "LH", "RF"))
    assert other.index("trot") < other.index("pace")
