"""The AQuRo CPG network (paper eqs 1-7, Table 6) without physics: gains, rhythm, spikes."""

import itertools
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


@pytest.mark.parametrize("s_stim", [1.0, 2.0, 3.0])
def test_with_eq_3_swing_sign_as_printed_the_network_walks_at_every_stimulus(s_stim):
    period, lags = _lags(_idealised(s_stim, swing_sign=-1.0))
    # legs 1-4 = LF, RH, LH, RF a quarter cycle apart, LF -> RH -> RF -> LH: a lateral-sequence walk
    assert dict(zip(LEG_ORDER, lags)) == pytest.approx({"LF": 0.0, "RH": 0.25, "LH": 0.75, "RF": 0.5}, abs=0.06)


@pytest.mark.parametrize("swing_s", [0.3, 0.8])
def test_the_walk_turns_into_a_pace_when_the_swing_feedback_switches_on(swing_s):
    # only S_STIM changes; G_STIM,A (eq 4) rises from 0.14 at S = 1.5 to 2.9 at S = 2.3
    assert [_gait(s, swing_s) for s in (1.0, 1.5, 2.0, 2.5)] == ["walk", "walk", "pace", "pace"]


def test_the_rhythm_speeds_up_with_the_stimulus():
    periods = [_lags(_idealised(s, swing_sign=-1.0))[0] for s in (1.0, 2.0, 3.0)]
    assert periods[0] > periods[1] > periods[2]
    assert periods[0] / periods[2] == pytest.approx(3.0, rel=0.15)  # eqs 1-2 scale time by tau_f S_STIM
    walk, pace = (_lags(_idealised(s))[0] for s in (1.5, 2.5))
    assert pace < walk / 2  # the excitatory swing feedback speeds the pace up further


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


def _ramp_gaits(order, swing_s=0.3, steps=4800):
    """gaits.py's labels of the idealised network's cycles along the paper's ramp (S_STIM =
    step / 1200, to 4) with the paper's legs 1-4 read as ``order``."""
    net, left, swings = CpgNetwork(seed=0), np.zeros(4), []
    for k in range(steps):
        swing = (left > 0).astype(float)
        stance = 1 - swing
        spikes = net.step(k / 1200, stance / max(1, stance.sum()), swing, np.zeros(4))
        left = np.where(spikes & (left <= 0), swing_s, left - 0.01)
        swings.append(swing)
    swings, t = np.array(swings), np.arange(steps) * 0.01
    return {c.gait for c in cycles(t, {leg: swings[:, i] == 0 for i, leg in enumerate(order)})[1]}


def test_no_leg_order_gives_both_a_pace_and_a_trot():
    # W_SR's large weights pair legs 1-3 and 2-4, so the swing feedback can make one two-beat
    # gait only: a pace in our order, a trot in e.g. LH, LF, RF, RH, never both on one ramp.
    # (Swapping legs 1<->4 and 2<->3 maps Table 6 onto itself up to 2.059 vs 1.987: an order and its
    # reverse are one reading.)
    seen = {order: _ramp_gaits(order) for order in itertools.permutations(LEG_ORDER) if order <= order[::-1]}
    assert not [order for order, found in seen.items() if {"pace", "trot"} <= found]
    assert {"walk", "pace"} <= seen[LEG_ORDER]
    assert {"walk", "trot"} <= seen[("LH", "LF", "RF", "RH")]
