"""`unread_sensors: skip` switches off the kit sensors a method never reads: each method's run is
the same message for message (trajectory, commands, decisions, contacts and the sensors it keeps,
noise included) as with the robot's whole kit, and a switched-off sensor is neither simulated nor
logged."""

import dataclasses

import pytest
from golden_logs import log_digest

from legbot.benchmark.cells import cell_data
from legbot.benchmark.suite import Cell, load_suite
from legbot.scenario import build_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

SAME = ("/robot/pose", "/controller/commands", "/controller/state", "/controller/decisions", "/contacts")

#: each method on a robot whose kit holds sensors it does not read, on a course with obstacles
CASES = [("walk", "aquro", "flat"), ("tactile", "aquro", "scattered"), ("titan8", "hyq", "low-box"),
         ("hyq", "aquro", "bars"), ("cpg", "hyq", "low-bar")]


def _run(suite, cell, unread, out):
    data = cell_data(dataclasses.replace(suite, unread_sensors=unread), cell, 7)
    data.update(duration_s=1.5, recording={"transforms_rate_hz": 10})
    scenario = build_scenario(data, source=f"{cell.key} {unread}")
    return [s.name for s in scenario.sensors], log_digest(run_scenario(scenario, out / f"{unread}.mcap").log_path)


@pytest.mark.parametrize("method,robot,course", CASES)
def test_skipping_unread_sensors_changes_nothing_the_method_sees(tmp_path, method, robot, course):
    suite = load_suite(SCENARIOS / "benchmark" / "suite.yaml")
    cell = Cell(method, robot, course)
    all_names, full = _run(suite, cell, "simulate", tmp_path)
    kept, lean = _run(suite, cell, "skip", tmp_path)
    assert 0 < len(kept) < len(all_names)
    for name in set(all_names) - set(kept):
        assert not any(topic.startswith(f"/sensors/{name}") for topic in lean["topics"]), name
    topics = [t for t in SAME if t in full["topics"]] + [t for t in lean["topics"] if t.startswith("/sensors/")]
    assert "/robot/pose" in topics and len(topics) > 3
    for topic in topics:
        assert lean["topics"][topic] == full["topics"][topic], topic
