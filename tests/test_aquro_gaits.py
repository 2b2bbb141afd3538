"""Gait transitions along an S_STIM ramp in PyBullet, measured from the log by
legbot.analysis.gaits: nothing but S_STIM changes during the run (paper Fig. 12A)."""

from legbot.analysis.gaits import analyze_gaits
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

PAPER_ORDER = ("walk", "amble", "pace", "trot")  # the order the paper reports along its ramp


def test_a_faster_ramp_than_the_papers_walks_then_paces_without_a_fall(tmp_path):
    # a slope (1/1000 per CPG step from S = 0.8) and length no shipped scenario uses
    overrides = ["duration_s=28", "controller.params.stimulus={start: 0.8, per_step: 0.001, max: 4.0}"]
    log = tmp_path / "ramp.mcap"
    result = run_scenario(load_scenario(SCENARIOS / "aquro" / "ramp.yaml", overrides), log)
    assert result.status == "timeout"  # no fall: the run went the distance
    labels = [c["gait"] for c in analyze_gaits(open_log(log))["cycles"]]
    firsts = sorted({g: labels.index(g) for g in PAPER_ORDER if g in labels}.items(), key=lambda kv: kv[1])
    seen = [g for g, _ in firsts]
    assert len(seen) >= 2  # at least two of the paper's gaits emerge
    assert seen == [g for g in PAPER_ORDER if g in seen]  # in the paper's order
    assert seen[0] == "walk" and labels.count("walk") >= 2  # a walk at low S_STIM, for more than a cycle
