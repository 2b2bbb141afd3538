"""End to end: the demo hexapod really walks to the goal in PyBullet, the log stands alone,
runs are deterministic, and interrupted or killed runs still leave readable logs."""

import json
import signal
import subprocess
import sys
import time

import pytest

from legbot.analysis.analyze import analyze
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

DEMO = SCENARIOS / "demo.yaml"
TRIPOD = ["controller.params.gait=tripod", "controller.params.step_length_m=0.077",
          "controller.params.period_s=2.14"]


@pytest.fixture(scope="module")
def wave_log(tmp_path_factory):
    log = tmp_path_factory.mktemp("wave") / "demo.mcap"
    result = run_scenario(load_scenario(DEMO), log)
    assert result.status == "goal", result.reason
    return log


@pytest.mark.parametrize("gait", ["wave", "tripod"])
def test_demo_walks_one_metre_to_the_goal(gait, wave_log, tmp_path):
    if gait == "wave":
        log = wave_log
    else:
        log = tmp_path / "tripod.mcap"
        run_scenario(load_scenario(DEMO, TRIPOD, seed=0), log)
    result = analyze(log)
    assert result.status == "goal"
    assert result.complete
    assert result.relative_error <= 0.05
    assert result.path_length_m >= 0.95  # it walked the metre, it was not placed there
    assert result.falls == 0


def test_log_has_every_stream_with_schemas(wave_log):
    log = open_log(wave_log)
    topics = {topic for topic, _, _ in log.messages()}
    expected = {"/tf", "/robot/pose", "/scene", "/log", "/run/status", "/controller/commands",
                "/controller/state", "/controller/decisions", "/sensors/pose", "/sensors/imu",
                "/sensors/joints", "/sensors/feet", "/sensors/plates", "/sensors/sonar",
                "/sensors/camera", "/sensors/camera/image", "/sensors/camera/depth", "/sensors/lidar/points"}
    assert expected <= topics
    meta = log.metadata["legbot"]
    assert meta["seed"] == "0" and "hexapod" in meta["scenario_yaml"]
    assert [a.name for a in log.attachments] == ["hexapod.urdf"]
    assert log.attachments[0].data.startswith(b"<?xml") or b"<robot" in log.attachments[0].data


def test_demo_log_opens_in_the_reader_foxglove_uses(wave_log, mcap_core_report):
    report = mcap_core_report(wave_log)
    schemas = {c["topic"]: c["schema_name"] for c in report["channels"]}
    assert all(schemas.values())  # every channel has a schema
    assert schemas["/tf"] == "foxglove.FrameTransforms"
    assert schemas["/scene"] == "foxglove.SceneUpdate"
    assert schemas["/robot/pose"] == "foxglove.PoseInFrame"
    assert schemas["/sensors/camera/image"] == "foxglove.CompressedImage"
    assert schemas["/sensors/lidar/points"] == "foxglove.PointCloud"


def test_decisions_record_the_gait(wave_log):
    decisions = [payload for topic, _, payload in open_log(wave_log).messages(["/controller/decisions"])]
    assert decisions and all("kind" in d for d in decisions)


def test_same_seed_same_result(tmp_path):
    scenario = load_scenario(DEMO, TRIPOD + ["duration_s=6", "termination.stuck=false"])
    finals = []
    for name in ("a.mcap", "b.mcap"):
        run_scenario(scenario, tmp_path / name)
        finals.append(analyze(tmp_path / name).to_json()["final_error"])
    assert finals[0] == finals[1]


def _start_run(log, extra=()):
    return subprocess.Popen([sys.executable, "-m", "legbot.cli", "run", str(DEMO), "--out", str(log),
                             "--quiet", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for_log(log, min_bytes=200_000, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if log.exists() and log.stat().st_size > min_bytes:
            return
        time.sleep(0.2)
    raise AssertionError(f"{log} did not grow past {min_bytes} bytes")


def test_ctrl_c_leaves_a_complete_log_with_status_interrupted(tmp_path):
    log = tmp_path / "interrupted.mcap"
    process = _start_run(log)
    _wait_for_log(log)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err  # the log is complete, the run did not end on its own
    assert out.strip().endswith(str(log))
    result = analyze(log)
    assert result.complete and result.status == "interrupted"


def test_killed_run_still_analyses_as_incomplete(tmp_path):
    log = tmp_path / "killed.mcap"
    process = _start_run(log)
    _wait_for_log(log)
    process.kill()
    process.wait(timeout=30)
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "analyze", str(log), "--json"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["complete"] is False
    assert report["path_length_m"] > 0
    assert "incomplete" in done.stderr


def test_a_run_that_crashes_is_one_line_and_a_log_with_status_error(tmp_path, monkeypatch, capsys):
    from legbot import cli
    from legbot.methods.base import CONTROLLERS

    walk = CONTROLLERS.get("walk")

    def crash(self, t, readings):
        if t > 0.1:
            raise RuntimeError("foot target out of reach")
        return original(self, t, readings)

    original = walk.step
    monkeypatch.setattr(walk, "step", crash)
    log_path = tmp_path / "crash.mcap"
    monkeypatch.setattr(sys, "argv", ["legbot", "run", str(SCENARIOS / "demo.yaml"), "--set", "duration_s=1",
                                      "--quiet", "--out", str(log_path)])
    with pytest.raises(SystemExit) as ended:
        cli.main()
    assert ended.value.code == 1
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [f"error: the run stopped with RuntimeError: foot target out of reach; its log {log_path} ends "
                     "with status error (LEGBOT_TRACEBACK=1 shows where)"]
    result = analyze(log_path)
    assert result.complete and result.status == "error"
