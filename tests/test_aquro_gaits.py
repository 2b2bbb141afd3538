"""Gait transitions along an S_STIM ramp in PyBullet, measured from the log by
legbot.analysis.gaits: nothing but S_STIM changes during the run (paper Fig. 12A)."""

from legbot.analysis.gaits import analyze_gaits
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
