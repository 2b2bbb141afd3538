"""What a scenario author reads in docs/scenario.md is what the loader accepts, and the seed
does what the reference says."""

import numpy as np

from legbot.recording import channels
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.schema_doc import scenario_reference
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS


def _row(text, field):
    return next(line for line in text.splitlines() if line.startswith(f"| `{field}` |"))


def test_reference_lists_allowed_values_of_enumerated_fields():
    text = scenario_reference()
    assert "`box`, `ellipsoid`, `cylinder`" in _row(text, "obstacles.type")
    assert "one of `flat`" in _row(text, "terrain.type")
    assert all(f"`{kind}`" in _row(text, "sensors.type") for kind in ("lidar", "camera", "tactile", "tof"))
    assert all(f"`{name}`" in _row(text, "controller.name") for name in ("walk", "tactile", "titan8"))
    assert "`wave`" in text and "`intermittent_crawl`" in text  # gaits of the controllers' tables


def test_reference_states_required_fields_and_sensor_fields_plainly():
    text = scenario_reference()
    assert _row(text, "controller").startswith("| `controller` | mapping |  | required |")
    assert "object" not in text and "`sensors.params`" not in text
    assert "no `params:` key" in _row(text, "sensors.<type field>")
    assert "the real device's 10 Hz" in text and "## The seed" in text


def _poses(path):
    return np.array([(p.pose.position.x, p.pose.position.y, p.pose.position.z)
                     for _, _, p in open_log(path).messages([channels.POSE.topic])])


def test_without_noise_read_by_the_controller_every_seed_gives_the_same_trajectory(tmp_path):
    # the demo's walk steers from body_pose (exact); the LiDAR and sonar are noisy but unread
    runs = {}
    for seed in (0, 7):
        scenario = load_scenario(SCENARIOS / "demo.yaml", ["duration_s=1.0"], seed=seed)
        runs[seed] = run_scenario(scenario, tmp_path / f"{seed}.mcap").log_path
    np.testing.assert_array_equal(_poses(runs[0]), _poses(runs[7]))
    clouds = [next(open_log(runs[s]).messages(["/sensors/lidar/points"]))[2].data for s in (0, 7)]
    assert clouds[0] != clouds[1]  # the seed changed the sensor noise
