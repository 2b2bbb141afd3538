"""A sudden obstacle on the intended foothold of a swinging fore paw: the quad-ToF DD-GNG map
sees it and the swing is redirected to a clear safe node within 0.11 s (paper Fig. 13B); the
analysis reports the latency from the log alone."""

import math

import pytest

from legbot.analysis.analyze import analyze
from legbot.analysis.metrics import yaw_from_quaternions
from legbot.recording.reader import open_log
from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS

STRIDE = 0.16


@pytest.fixture(scope="module")
def blind_log(tmp_path_factory):
    """A run without the ToF map, whose swings show when and where each paw aims."""
    log = tmp_path_factory.mktemp("blind") / "blind.mcap"
    run_scenario(load_scenario(SCENARIOS / "aquro" / "base.yaml",
                               ["duration_s=9", f"controller.params.step_length_m={STRIDE}"]), log)
    return log


def _first_lift_and_target(log, leg_name, after_s):
    """When ``leg_name`` first lifts (after its sway) once the map has had ``after_s`` to grow,
    and where it aims (world xy), from the blind run."""
    start = next(t for _, t, p in open_log(log).messages(["/controller/decisions"])
                 if p.get("kind") == "swing_start" and p["leg"] == leg_name and t >= after_s)
    lift = start + 0.4 * 1.2  # sway_fraction x swing_s (the defaults)
    pose = min(((abs(t - lift), p) for _, t, p in open_log(log).messages(["/robot/pose"])), key=lambda a: a[0])[1]
    q = pose.pose.orientation
    yaw = float(yaw_from_quaternions([[q.x, q.y, q.z, q.w]])[0])
    fx, fy, _ = load_robot("aquro").leg(leg_name).neutral_foot_xyz
    fx += STRIDE / 2
    x, y = pose.pose.position.x, pose.pose.position.y
    return lift, (x + math.cos(yaw) * fx - math.sin(yaw) * fy, y + math.sin(yaw) * fx + math.cos(yaw) * fy)


# LF's first swing after 6 s (the shipped scenario), and its first after 3 s with the block 2 cm
# further ahead: at the aim itself that block lies below the near edge of all four ToF views (seed
# 0: no return closer than 0.43 m in the paw's lane, block 0.39-0.42 m), which no map can see
@pytest.mark.parametrize("leg, after_s, ahead_m", [("LF", 6.0, 0.0), ("LF", 3.0, 0.02)])
def test_the_swing_is_redirected_within_0_11_s(tmp_path, blind_log, leg, after_s, ahead_m):
    lift, (x, y) = _first_lift_and_target(blind_log, leg, after_s)
    appear = round(lift + 0.1, 3)  # the paper: 0.1 s after the swing starts
    log = tmp_path / "sudden.mcap"
    overrides = [f"duration_s={appear + 0.5}", f"controller.params.step_length_m={STRIDE}",
                 f"obstacles=[{{type: box, position: [{x + ahead_m:.3f}, {y:.3f}], size: [0.03, 0.03, 0.02], "
                 f"appear_at_s: {appear}}}]"]
    run_scenario(load_scenario(SCENARIOS / "aquro" / "tof-base.yaml", overrides), log)
    result = analyze(log).to_json()
    found = result["swing_redirects"]
    assert [a["t"] for a in found["appearances"]] == [pytest.approx(appear, abs=1 / 240)]
    after = [r for r in found["redirects"] if r["latency_s"] is not None and r["leg"] == leg]
    assert after, found
    assert after[0]["latency_s"] <= 0.11
    assert after[0]["clear"]
    moved = math.dist(after[0]["from_xy"], after[0]["to_xy"])
    assert moved > 0.02  # the landing point really moved off the block
