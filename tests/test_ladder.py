"""Ladder rungs from a DD-GNG map of a synthetic vertical ladder: every rung found within 2 cm,
on spacings of several sizes, rails rejected as outliers."""

import numpy as np
import pytest

from legbot.perception.ddgng import DDGng, GngParams
from legbot.perception.ladder import detect_rungs


def ladder_cloud(spacing, first=0.15, n_rungs=4, x=0.6, width=0.4, rung_r=0.012, seed=0):
    """Points on a ladder's front: n_rungs cylinders along y, two rails, the floor in front."""
    rng = np.random.default_rng(seed)
    parts = []
    heights = first + spacing * np.arange(n_rungs)
    for z in heights:
        a = rng.uniform(np.pi / 2, 3 * np.pi / 2, 1500)  # the half facing the robot (-x)
        parts.append(np.c_[x + rung_r * np.cos(a), rng.uniform(-width / 2, width / 2, 1500), z + rung_r * np.sin(a)])
    top = heights[-1] + 0.1
    for y in (-width / 2 - 0.02, width / 2 + 0.02):
        parts.append(np.c_[np.full(1500, x - 0.02), rng.uniform(y - 0.02, y + 0.02, 1500), rng.uniform(0, top, 1500)])
    parts.append(np.c_[rng.uniform(0.2, x - 0.05, 6000), rng.uniform(-0.4, 0.4, 6000), np.zeros(6000)])
    cloud = np.vstack(parts) + rng.normal(0, 0.002, (sum(len(q) for q in parts), 3))
    return cloud, heights


@pytest.mark.parametrize("spacing", [0.17, 0.23, 0.29])
def test_every_rung_is_found_within_2_cm(spacing):
    cloud, heights = ladder_cloud(spacing)
    gng = DDGng(GngParams(max_nodes=300), seed=1).fit(cloud, 600)
    rungs = detect_rungs(gng.nodes)
    assert len(rungs) == len(heights)
    for rung, z in zip(rungs, heights):
        assert abs(rung["z"] - z) < 0.02 and abs(rung["x"] - 0.6) < 0.02
        assert rung["y_max"] - rung["y_min"] > 0.25
        assert all(-0.2 <= y <= 0.2 for _, y, _ in rung["graspable"]) and rung["graspable"]


def test_rails_and_floor_alone_give_no_rungs():
    cloud, _ = ladder_cloud(0.2, n_rungs=1)
    cloud = cloud[np.abs(cloud[:, 2] - 0.15) > 0.03]  # remove the one rung: rails and floor stay
    gng = DDGng(GngParams(max_nodes=200), seed=1).fit(cloud, 400)
    assert detect_rungs(gng.nodes) == []


def test_rungs_of_a_simulated_ladder_are_found_within_2_cm(tmp_path):
    """In PyBullet, rungs 0.17 m apart (no shipped scenario uses it), seen by the quad ToF."""
    from legbot.analysis.analyze import analyze
    from legbot.scenario import load_scenario
    from legbot.sim.loop import run_scenario
    from conftest import SCENARIOS
    rails = "{type: box, position: [1.0, 0.23], size: [0.03, 0.03, 1.0]}, {type: box, position: [1.0, -0.23], size: [0.03, 0.03, 1.0]}"
    rungs = ", ".join(f"{{type: box, position: [1.0, 0.0], size: [0.025, 0.43, 0.025], z: {z}}}" for z in (0.12, 0.29, 0.46))
    log = tmp_path / "ladder.mcap"
    run_scenario(load_scenario(SCENARIOS / "aquro" / "ladder.yaml", ["duration_s=2.5", f"obstacles=[{rails}, {rungs}]"]), log)
    ladder = analyze(log).to_json()["ladder"]
    assert [round(r["z"], 2) for r in ladder["true_rungs"]] == [0.12, 0.29, 0.46]
    assert all(e["error_m"] is not None and e["error_m"] < 0.02 for e in ladder["errors"]), ladder["errors"]
