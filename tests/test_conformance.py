"""Every registered robot with every registered controller loads, stands, steps and logs;
every shipped scenario validates; every command's --help shows an example."""

import subprocess
import sys

import pytest

import legbot.methods  # noqa: F401
from legbot.cli import cli
from legbot.errors import UserError
from legbot.methods.base import CONTROLLERS
from legbot.recording.reader import open_log
from legbot.robots import ROBOTS
from legbot.scenario import build_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

SENSOR_FOR_KIND = {"body_pose": {"type": "body_pose"}, "imu": {"type": "imu"},
                   "joint_state": {"type": "joint_state"}, "tactile": {"type": "tactile"},
                   "foot_contact": {"type": "foot_contact"}, "camera": {"type": "camera", "rate_hz": 10},
                   "ultrasonic": {"type": "ultrasonic"}, "lidar": {"type": "lidar", "rate_hz": 5},
                   "tof": {"type": "tof", "rate_hz": 10}}


@pytest.mark.parametrize("robot", ROBOTS.names())
@pytest.mark.parametrize("controller", CONTROLLERS.names())
def test_robot_and_controller_load_stand_step_and_log(robot, controller, tmp_path):
    cls = CONTROLLERS.get(controller)
    sensors = [{"name": kind, **SENSOR_FOR_KIND[kind]} for kind in cls.required_sensors]
    scenario = build_scenario({"name": "conformance", "duration_s": 2.0, "robot": {"name": robot},
                               "goal": {"position": [1.0, 0.0]}, "controller": {"name": controller},
                               "sensors": sensors})
    try:
        result = run_scenario(scenario, tmp_path / "run.mcap")
    except UserError as exc:  # a method that cannot drive this robot must say why, a line a reason
        assert exc.problems and all(robot in line and "\n" not in line for line in exc.problems)
        return
    assert result.status in ("timeout", "goal", "finished"), result.reason  # it did not fall
    log = open_log(tmp_path / "run.mcap")
    assert log.complete
    topics = {topic for topic, _, _ in log.messages()}
    assert {"/robot/pose", "/tf", "/controller/commands", "/run/status"} <= topics


# scenarios/benchmark/ holds suite and course files, not scenarios (tests/test_benchmark_courses.py checks them)
SCENARIO_FILES = sorted(p for p in SCENARIOS.rglob("*.yaml")
                        if not p.name.startswith("sweep") and "benchmark" not in p.relative_to(SCENARIOS).parts)


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: str(p.relative_to(SCENARIOS)))
def test_shipped_scenarios_validate(path):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "validate", str(path)], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("command", sorted(cli.commands))
def test_every_command_has_help_with_an_example(command):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", command, "--help"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "Example" in done.stdout
