"""The cpg controller in PyBullet: AQuRo walks on its CPG with real foot forces fed back, an
injured leg stops stepping without a fall, and bad parameters are one-line errors."""

import numpy as np
import pytest

from legbot.errors import UserError
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS


def _run(tmp_path, name, overrides=()):
    log = tmp_path / f"{name}.mcap"
    result = run_scenario(load_scenario(SCENARIOS / "aquro" / f"{name}.yaml", overrides), log)
    decisions = [p for _, _, p in open_log(log).messages(["/controller/decisions"])]
    poses = [(t, p.pose.position.x, p.pose.position.z) for _, t, p in open_log(log).messages(["/robot/pose"])]
    return result, decisions, np.array(poses)


def test_it_walks_forward_on_its_cpg_without_falling_and_repeats_itself(tmp_path):
    result, decisions, poses = _run(tmp_path, "base", ["duration_s=16"])
    again = _run(tmp_path, "base", ["duration_s=4"])[1]
    assert again == decisions[:len(again)]  # same scenario and seed: the same decisions
    assert result.status == "timeout"  # no fall, the run went the distance
    assert poses[-1, 1] - poses[0, 1] > 0.15  # forward, by the stance feet pushing back
    assert poses[:, 2].min() > 0.2  # the body never sagged to the ground
    swings = [d["leg"] for d in decisions if d["kind"] == "swing_start"]
    assert all(swings.count(leg) >= 3 for leg in ("LF", "RF", "LH", "RH"))


@pytest.mark.parametrize("leg, at_step", [("LH", 900), ("RF", 1000)])  # RF: the paper's forelimb case
def test_an_injured_leg_stops_stepping_and_the_robot_keeps_walking(tmp_path, leg, at_step):
    result, decisions, poses = _run(tmp_path, "base", ["duration_s=24", f"controller.params.injured=[{{leg: {leg}, at_step: {at_step}}}]"])
    assert result.status == "timeout"
    injury = [d for d in decisions if d["kind"] == "leg_injured"]
    assert [(d["leg"], d["cpg_step"]) for d in injury] == [(leg, at_step)]
    after = [d for d in decisions if d["kind"] == "swing_start" and d["t"] > at_step * 0.01]
    assert after and all(d["leg"] != leg for d in after)
    moving = poses[poses[:, 0] > at_step * 0.01 + 2]
    assert moving[-1, 1] - moving[0, 1] > 0.05  # still walking forward on three legs (~1 cm/s)


def test_an_unknown_injured_leg_is_a_one_line_error():
    with pytest.raises(UserError, match=r"controller.params.injured.0.leg: expected one of LF, LH, RH, RF, found 'XX'"):
        scenario = load_scenario(SCENARIOS / "aquro" / "base.yaml", ["controller.params.injured=[{leg: XX, at_step: 3}]"])
        run_scenario(scenario, "/dev/null")
