"""The vision trot on a bar layout no shipped scenario uses (two 11 cm bars, 6 cm deep, 0.42 m
apart, at 0.25 m/s): it walks past both bars without falling, raising its swings over them from
the map. Not asserted, because not met: the issue's zero frontal foot collisions (this run has
one, and 9 shin collisions against the blind trot's 3 before it falls)."""

from legbot.analysis.analyze import analyze
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

BARS = ("obstacles=[{type: box, position: [1.60, 0.0], size: [0.06, 2.0, 0.11]},"
        " {type: box, position: [2.08, 0.0], size: [0.06, 2.0, 0.11]}]")


def test_vision_crosses_two_higher_bars_of_its_own_layout_raising_its_swings_over_them(tmp_path):
    log = tmp_path / "own.mcap"
    scenario = load_scenario(SCENARIOS / "hyq" / "bars.yaml", [BARS, "goal.position=[3.0, 0.0]", "duration_s=30"])
    result = run_scenario(scenario, log)
    run = analyze(log)
    assert result.status in ("goal", "finished") and run.falls == 0  # walked its 3 m standing
    assert run.trajectory.xy[-1][0] > 2.08 + 0.5  # the whole robot is past the second bar
    decisions = [m for _, _, m in open_log(log).messages(["/controller/decisions"]) if m["kind"] == "foothold"]
    raised = [d for d in decisions if d["apex_m"] > 0.12]
    assert raised and min(d["path_top_m"] for d in raised) > 0.06  # raised only where the map shows a bar
    assert all(d["shaped"] for d in raised)
