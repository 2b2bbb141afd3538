"""Gait analysis from foot contacts (legbot.analysis.gaits) on synthetic contact sequences of
known gaits: footfalls, duty factors, phase lags and labels."""

import numpy as np
import pytest

from legbot.analysis import gaits

DT = 0.005


def synthetic(lags, duty, period=1.0, cycles=6, chatter=False):
    """leg -> contact array: each leg lifts off at its lag and stays off (1 - duty) of a cycle,
    so its footfall (touchdown) comes at lag + (1 - duty)."""
    t = np.arange(0, cycles * period, DT)
    contacts = {}
    for leg, lag in lags.items():
        phase = (t / period - lag) % 1.0
        contact = phase >= (1.0 - duty)
        if chatter:  # 10 ms blips of lost contact mid-stance are chatter, not steps
            contact = contact & ~((phase > 0.7) & (phase < 0.71))
        contacts[leg] = contact
    return t, contacts


@pytest.mark.parametrize("lags, duty, expected", [
    ({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, 0.75, "walk"),
    ({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, 0.4, "amble"),
    ({"LH": 0.0, "LF": 0.75, "RH": 0.5, "RF": 0.25}, 0.7, "diagonal walk"),
    ({"LH": 0.0, "RF": 0.0, "RH": 0.5, "LF": 0.5}, 0.5, "trot"),
    ({"LH": 0.0, "LF": 0.0, "RH": 0.5, "RF": 0.5}, 0.5, "pace"),
    ({"LH": 0.0, "RH": 0.0, "LF": 0.5, "RF": 0.5}, 0.4, "bound"),
    ({"LH": 0.0, "RH": 0.0, "LF": 0.0, "RF": 0.0}, 0.4, "pronk"),
    ({"LH": 0.0, "RH": 0.2, "LF": 0.6, "RF": 0.75}, 0.35, "gallop"),
])
def test_known_quadruped_gaits_are_labelled(lags, duty, expected):
    t, contacts = synthetic(lags, duty, chatter=True)
    reference, run_cycles = gaits.cycles(t, contacts)
    assert reference == "LH"
    segs = gaits.segments(run_cycles)
    assert [s["gait"] for s in segs] == [expected]
    seg = segs[0]
    assert seg["n_cycles"] in (4, 5)  # 6 cycles; the first touchdown needs a lift-off before it
    assert seg["duty_factor"] == pytest.approx(duty, abs=0.02)
    for leg, lag in lags.items():
        assert min(abs(seg["phase_lags"][leg] - lag) % 1, 1 - abs(seg["phase_lags"][leg] - lag) % 1) < 0.02


def test_a_gait_change_splits_segments_at_the_right_time():
    t1, walk = synthetic({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, 0.75, cycles=4)
    t2, trot = synthetic({"LH": 0.0, "RF": 0.0, "RH": 0.5, "LF": 0.5}, 0.5, cycles=4)
    t = np.concatenate([t1, t2 + 4.0])
    contacts = {leg: np.concatenate([walk[leg], trot[leg]]) for leg in walk}
    segs = gaits.segments(gaits.cycles(t, contacts)[1])
    names = [s["gait"] for s in segs]
    assert names[0] == "walk" and names[-1] == "trot"
    assert segs[-1]["start"] == pytest.approx(4.0 + 0.5, abs=0.02)  # first trot footfall of LH


def test_a_leg_that_never_steps_makes_a_three_legged_gait_and_loses_the_reference():
    t, contacts = synthetic({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, 0.75)
    contacts["RF"][:] = True  # an injured leg held on the ground
    assert {c.gait for c in gaits.cycles(t, contacts)[1]} == {"three-legged"}
    contacts["LH"][:] = True
    reference, run_cycles = gaits.cycles(t, contacts)
    assert reference != "LH" and {c.gait for c in run_cycles} == {"irregular"}


def test_hexapod_tripod_and_wave():
    tripod = {"LF": 0.0, "RM": 0.0, "LH": 0.0, "RF": 0.5, "LM": 0.5, "RH": 0.5}
    t, contacts = synthetic(tripod, 0.5)
    assert {c.gait for c in gaits.cycles(t, contacts)[1]} == {"tripod"}
    wave = {"LH": 0.0, "LM": 1 / 6, "LF": 2 / 6, "RH": 3 / 6, "RM": 4 / 6, "RF": 5 / 6}
    t, contacts = synthetic(wave, 5 / 6)
    assert {c.gait for c in gaits.cycles(t, contacts)[1]} == {"wave"}


def test_footfalls_and_chatter_cleaning():
    t = np.arange(0, 1, 0.01)
    contact = ~((t > 0.1) & (t < 0.3)) & (t < 0.8)
    contact[50] = False  # a 10 ms blip
    clean = gaits.clean_contacts(t, contact)
    assert gaits.footfalls(t, clean) == pytest.approx([0.3])


def test_the_first_touchdown_of_a_dropped_robot_is_not_a_footfall():
    t = np.arange(0, 1, 0.01)
    contact = (t > 0.05) & ~((t > 0.5) & (t < 0.7))
    assert gaits.footfalls(t, contact) == pytest.approx([0.7])


def test_analyze_json_has_gaits_and_the_plot_draws_the_diagram(tmp_path):
    from legbot.analysis.analyze import analyze
    from legbot.analysis.plot import plot_analysis
    from legbot.scenario import load_scenario
    from legbot.sim.loop import run_scenario
    from conftest import SCENARIOS
    log = tmp_path / "walk.mcap"
    run_scenario(load_scenario(SCENARIOS / "aquro" / "base.yaml", ["duration_s=14"]), log)
    result = analyze(log)
    out = result.to_json()["gaits"]
    assert out["reference_leg"] == "LH" and set(out["stance"]) == {"LF", "RF", "LH", "RH"}
    assert out["segments"] and all(s["end"] > s["start"] for s in out["segments"])
    assert sum(s["n_cycles"] for s in out["segments"]) == len(out["cycles"]) >= 2
    plot_analysis(result, tmp_path / "walk.png")
    assert (tmp_path / "walk.png").stat().st_size > 10_000


def test_a_no_contact_spell_without_a_lift_is_no_step():
    t = np.arange(0, 3, 0.01)
    contact = ~(((t > 0.5) & (t < 0.9)) | ((t > 1.5) & (t < 1.9)))  # two 0.4 s no-contact spells
    z = np.full_like(t, 0.015)
    z[(t > 1.5) & (t < 1.9)] += 0.03 * np.sin(np.pi * (t[(t > 1.5) & (t < 1.9)] - 1.5) / 0.4)  # only the second lifts
    kept = gaits.grounded_spells(t, contact, t, z)
    assert kept[(t > 0.5) & (t < 0.9)].all()  # unloaded in place: contact throughout
    assert not kept[(t > 1.55) & (t < 1.85)].any()  # a real swing stays a swing
    assert gaits.footfalls(t, kept) == pytest.approx([1.9])


def test_a_leg_in_phase_with_the_reference_that_lands_a_little_early_is_not_missing():
    # a trot whose RF lands alternately 3 % of a cycle before and after LH (a CPG's phase jitter):
    # every cycle still has RF's footfall, at lag ~0.97 or ~0.03 (in phase), none is three-legged
    t = np.arange(0, 8, DT)
    jitter = {"LH": [0.0] * 8, "RH": [0.5] * 8, "LF": [0.5] * 8, "RF": [-0.03, 0.03] * 4}
    contacts = {}
    for leg, lags in jitter.items():
        falls = np.arange(8) + np.array(lags) + 0.5
        contacts[leg] = np.zeros(len(t), dtype=bool)
        for f in falls:  # stance for half a cycle from each footfall
            contacts[leg] |= (t >= f) & (t < f + 0.5)
    run_cycles = gaits.cycles(t, contacts)[1]
    assert len(run_cycles) >= 6 and {c.gait for c in run_cycles} == {"trot"}
    assert all(min(c.lag["RF"], 1 - c.lag["RF"]) == pytest.approx(0.03, abs=0.01) for c in run_cycles)
