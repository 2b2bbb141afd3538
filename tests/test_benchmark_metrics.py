"""The benchmark's per-run metrics on synthetic logs with known answers: cost of transport from
logged joint torques and velocities, success and fall classification, time to goal; and the
controller timing channel, which a run logs only when its scenario asks."""

import math

import pytest
import yaml

from legbot.analysis.analyze import analyze
from legbot.analysis.benchmark_metrics import cell_metrics, representative, run_metrics
from legbot.analysis.cost_of_transport import GRAVITY_MPS2, cost_of_transport, mechanical_work_j
from legbot.analysis.outcome import outcome
from legbot.analysis.step_timing import step_timing
from legbot.readings import Reading
from legbot.recording import channels
from legbot.recording.writer import Recorder
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

URDF = b"""<robot name="two"><link name="base"><inertial><mass value="2.0"/></inertial></link>
<link name="leg"><inertial><mass value="3.0"/></inertial></link></robot>"""
SCENARIO = {"name": "synthetic", "robot": {"name": "hexapod"}, "sensors": [{"name": "joints", "type": "joint_state"}]}


def write_log(path, *, poses, status="goal", joints=None, tolerance_m=0.1, scenario=SCENARIO):
    """A synthetic run: ``poses`` [(t, x, y, roll rad)], goal at (1, 0); ``joints``: (torque,
    velocity) dicts held from t = 0 to 2 s at 100 Hz."""
    meta = {"scenario_name": "synthetic", "seed": "0", "scenario_yaml": yaml.safe_dump(scenario),
            "legbot_version": "0", "git_commit": "x"}
    with Recorder(path, meta, [("two.urdf", URDF, "application/xml")]) as rec:
        rec.scene(0.0, [], {"position": [1.0, 0.0], "tolerance_m": tolerance_m})
        rec.json(channels.RUN_STATUS.topic, 0.0, {"status": "running", "reason": ""})
        if joints:
            torque, velocity = joints
            for i in range(201):
                rec.reading(Reading("joints", "joint_state", i / 100, {"position": {j: 0.0 for j in torque},
                                                                      "velocity": velocity, "torque": torque}))
        for t, x, y, roll in poses:
            rec.pose(t, (x, y, 0.3), (math.sin(roll / 2), 0.0, 0.0, math.cos(roll / 2)))
        rec.json(channels.RUN_STATUS.topic, poses[-1][0], {"status": status, "reason": "", "t": poses[-1][0]})


def test_cost_of_transport_of_known_torques_and_velocities(tmp_path):
    path = tmp_path / "run.mcap"
    # |2 * 0.5| + |-1 * 3| = 4 W for 2 s = 8 J, 5 kg robot, over 1 m
    write_log(path, poses=[(0.0, 0.0, 0.0, 0.0), (2.0, 1.0, 0.0, 0.0)],
              joints=({"hip": 2.0, "knee": -1.0}, {"hip": 0.5, "knee": 3.0}))
    cot = cost_of_transport(path, 1.0)
    assert cot["mass_kg"] == pytest.approx(5.0)
    assert cot["work_j"] == pytest.approx(8.0)
    assert cot["cost_of_transport"] == pytest.approx(8.0 / (5.0 * GRAVITY_MPS2 * 1.0))
    assert cost_of_transport(path, 0.001)["cost_of_transport"] is None  # it did not move
    assert run_metrics(path)["cost_of_transport"] == pytest.approx(8.0 / (5.0 * GRAVITY_MPS2))  # net displacement 1 m
    assert mechanical_work_j([0.0, 1.0, 3.0], [2.0, 1.0, 50.0]) == pytest.approx(4.0)  # each sample held to the next


def test_no_joint_state_sensor_means_no_cost_of_transport(tmp_path):
    path = tmp_path / "run.mcap"
    write_log(path, poses=[(0.0, 0.0, 0.0, 0.0), (2.0, 1.0, 0.0, 0.0)], scenario={**SCENARIO, "sensors": []})
    assert cost_of_transport(path, 1.0) is None
    assert run_metrics(path)["cost_of_transport"] is None


@pytest.mark.parametrize("poses,status,success,fell,time_to_goal", [
    ([(0, 0, 0, 0), (4, 0.5, 0, 0), (8, 0.95, 0, 0)], "goal", True, False, 8.0),
    ([(0, 0, 0, 0), (4, 0.95, 0, 0), (9, 1.0, 0, 0)], "timeout", True, False, 4.0),  # ended inside, no goal status
    ([(0, 0, 0, 0), (4, 0.5, 0, 0)], "timeout", False, False, None),
    ([(0, 0, 0, 0), (4, 0.95, 0, 1.4)], "fall", False, True, None),
    ([(0, 0, 0, 0), (2, 0.5, 0, 1.3), (3, 0.6, 0, 0.0), (8, 0.95, 0, 0)], "goal", False, True, None),  # fell on the way
])
def test_success_means_goal_reached_without_a_fall(tmp_path, poses, status, success, fell, time_to_goal):
    path = tmp_path / "run.mcap"
    write_log(path, poses=poses, status=status)
    result = outcome(analyze(path))
    assert (result["success"], result["fell"]) == (success, fell)
    if success:
        assert result["time_to_goal_s"] == pytest.approx(time_to_goal)
    assert result["final_error_m"] == pytest.approx(1.0 - poses[-1][1])


def test_a_cells_metrics_over_its_seeds():
    runs = [{"seed": s, "log": f"s{s}", "success": ok, "time_to_goal_s": t, "final_error_m": e, "falls": f,
             "collisions": {"frontal_foot": 1, "leg": 2, "body": 0}, "cost_of_transport": cot, "step_time_s": None}
            for s, ok, t, e, f, cot in [(0, True, 10.0, 0.05, 0, 1.0), (1, False, None, 0.5, 1, None),
                                       (2, True, 20.0, 0.07, 0, 3.0)]]
    m = cell_metrics(runs)
    assert m["success_rate"] == pytest.approx(2 / 3) and m["time_to_goal_s"] == pytest.approx(15.0)
    assert m["falls"] == 1 and m["cost_of_transport"] == pytest.approx(2.0) and m["step_time_s"] is None
    assert m["collisions"] == {"frontal_foot": 1.0, "leg": 2.0, "body": 0.0}
    assert representative(runs)["seed"] == 0
    assert cell_metrics([]) is None


def test_controller_timing_is_logged_only_when_the_scenario_asks(tmp_path):
    light = ["duration_s=0.5", "termination.stuck=false", 'sensors=[{"name": "pose", "type": "body_pose"}]']
    default = run_scenario(load_scenario(SCENARIOS / "demo.yaml", light), tmp_path / "off.mcap")
    timed = run_scenario(load_scenario(SCENARIOS / "demo.yaml", light + ["recording.timing=true"]),
                         tmp_path / "on.mcap")
    assert step_timing(default.log_path) is None
    timing = step_timing(timed.log_path)
    assert timing["n"] == 61  # 120 Hz control over 0.5 s, both ends included
    assert 0.0 < timing["mean_s"] <= timing["max_s"] < 5.0
