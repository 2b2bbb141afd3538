"""The hyq trot with vision end to end: the camera builds the map, every leg's foothold is
classified from its heightmap while it swings, the decisions and heightmaps are in the log, and
the robot trots over a 10 cm bar to the goal."""

import numpy as np

from legbot.analysis.analyze import analyze
from legbot.recording.reader import open_log
from legbot.reports.hyq import write_report
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS


def test_vision_trot_crosses_a_bar_with_logged_foothold_decisions(tmp_path):
    log = tmp_path / "bar.mcap"
    result = run_scenario(load_scenario(SCENARIOS / "hyq" / "single-bar.yaml"), log)
    run = analyze(log)
    assert result.status == "goal" and run.falls == 0
    decisions, grids, maps = [], 0, 0
    for topic, _, message in open_log(log).messages():
        if topic == "/controller/decisions" and message["kind"] == "foothold":
            decisions.append(message)
        elif topic.startswith("/sensors/heightmap_") and topic.endswith("/grid"):
            grids += 1
            assert message.column_count == 15 and abs(message.cell_size.x - 0.02) < 1e-9
        elif topic == "/sensors/terrain_map/points":
            maps += 1
    assert {d["leg"] for d in decisions} == {"LF", "RF", "LH", "RH"}
    assert grids == len(decisions) and maps > 0
    first = decisions[0]
    assert set(first) >= {"kind", "leg", "class", "offset_xy_m", "probabilities"}
    assert len(first["probabilities"]) == 9 and first["class"] in ("null", "forward", "back", "left", "right",
                                                                    "forward_left", "forward_right", "back_left",
                                                                    "back_right")
    # on the flat ground before the bar (foothold ahead of x 1.2 m) the feet keep their footholds
    flat = [d for d in decisions if d["foothold_hf_m"][0] > 0 and d["t"] < 2.5]
    assert flat and np.mean([d["class"] == "null" for d in flat]) > 0.9
    # at the bar some foot moves
    assert any(d["class"] != "null" for d in decisions)
    # and the report reads the log: the single-bar table, its velocity plot and the reactions
    report = write_report(tmp_path, tmp_path / "report").read_text()
    assert "## single-bar" in report and "| vision | 1 | 1 |" in report and "Reactions of vision seed 0" in report
    assert (tmp_path / "report" / "velocity-single-bar.png").exists()


def test_a_vision_run_is_deterministic(tmp_path):
    def run(name):
        log = tmp_path / name
        run_scenario(load_scenario(SCENARIOS / "hyq" / "single-bar.yaml", ["duration_s=7"]), log)
        decisions = [m for topic, _, m in open_log(log).messages(["/controller/decisions"])]
        return decisions, analyze(log).trajectory.xy[-1].tolist()

    first, second = run("a.mcap"), run("b.mcap")
    assert len(first[0]) > 10 and first == second
