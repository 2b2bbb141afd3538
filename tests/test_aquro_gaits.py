"""Gait transitions along an S_STIM ramp in PyBullet, measured from the log by
legbot.analysis.gaits: nothing but S_STIM changes during the run (paper Fig. 12A)."""

from legbot.analysis.gaits import analyze_gaits
from legbot.recording import channels
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

WALKS = ("walk", "diagonal walk")


def test_a_faster_ramp_than_the_papers_gives_three_gaits_in_the_papers_order_without_a_fall(tmp_path):
    # a slope (1/1000 per CPG step from S = 0.8) and length no shipped scenario uses
    overrides = ["duration_s=28", "controller.params.stimulus={start: 0.8, per_step: 0.001, max: 4.0}"]
    log = tmp_path / "ramp.mcap"
    result = run_scenario(load_scenario(SCENARIOS / "aquro" / "ramp.yaml", overrides), log)
    assert result.status == "timeout"  # no fall: the run went the distance
    labels = [c["gait"] for c in analyze_gaits(open_log(log))["cycles"]]
    # the paper: walk, amble, pace, symmetrical walk, trot; here pace, a diagonal-sequence walk, trot
    assert "pace" in labels and "trot" in labels and set(WALKS) & set(labels)
    first_trot = labels.index("trot")
    assert labels.index("pace") < first_trot
    assert any(g in WALKS for g in labels[labels.index("pace"):first_trot])  # the walk between them
    assert labels[-3:] == ["trot"] * 3  # the trot holds at the top of the ramp


def test_a_fore_leg_injured_mid_swing_leaves_three_legs_stepping_without_a_fall(tmp_path):
    # LF injured at CPG step 1200 (no shipped scenario), 0.65 s into a swing; before the swing
    # was ended at the injury and a paw lifted by the body's tilt stopped counting as a swing
    # afferent, the other legs stopped stepping at 17.5 s (the injured leg's RG held up)
    overrides = ["duration_s=22", "controller.params.injured=[{leg: LF, at_step: 1200}]"]
    log = tmp_path / "injured-lf.mcap"
    result = run_scenario(load_scenario(SCENARIOS / "aquro" / "ramp.yaml", overrides), log)
    assert result.status == "timeout"  # no fall
    decisions = [(t, p) for _, t, p in open_log(log).messages([channels.DECISIONS.topic])]
    swings = [(t, p["leg"]) for t, p in decisions if p["kind"] == "swing_start" and t > 12.0]
    assert not [leg for _, leg in swings if leg == "LF"]  # the CPG sends the injured leg nothing
    assert {leg for t, leg in swings if t > 18.0} >= {"LH", "RF"}  # still stepping at the end
    state = [p for _, t, p in open_log(log).messages([channels.STATE.topic]) if t > 12.1]
    assert not any(s["swing"]["LF"] for s in state)  # its swing ended at the injury
