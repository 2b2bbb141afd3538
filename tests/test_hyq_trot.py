"""The hyq trot really trots in PyBullet: 10 m on flat ground at 0.25 and 0.5 m/s without
falling, at the commanded mean velocity, with the feet lifting high in swing."""

import numpy as np
import pytest

from legbot.analysis.analyze import analyze
from legbot.analysis.frames import frame_positions
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS


def _foot_heights(log_path, foot):
    """World z (m) of a foot link frame over the run, through the /tf_static + /tf tree."""
    messages = open_log(log_path).messages(["/tf_static", "/tf"])
    _, positions = frame_positions(messages, [foot])[foot]
    return positions[:, 2]


@pytest.mark.parametrize("velocity", [0.25, 0.5])
def test_trots_10_m_at_the_commanded_velocity(velocity, tmp_path):
    log = tmp_path / "trot.mcap"
    scenario = load_scenario(SCENARIOS / "hyq" / "base.yaml", [f"controller.params.velocity_mps={velocity}",
                                                                "recording.transforms_rate_hz=60"])
    result = run_scenario(scenario, log)
    run = analyze(log)
    assert result.status == "goal" and run.falls == 0  # walked past the 10 m goal line standing
    assert run.trajectory.xy[-1][0] >= 10.0
    assert run.mean_speed_mps == pytest.approx(velocity, rel=0.15)
    assert run.trajectory.tilt.max() < np.radians(10)
    feet = _foot_heights(log, "LF_foot")
    assert feet.max() > 0.02 + 0.08  # the swing lifts the foot well clear of the ground (0.12 m ellipse)
    assert np.mean(feet < 0.03) > 0.35  # and half of the time it stands on it (duty factor 0.5)
