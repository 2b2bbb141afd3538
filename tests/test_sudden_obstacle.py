"""A sudden obstacle on the intended foothold of a swinging fore paw: the quad-ToF DD-GNG map
sees it and the swing is redirected to a clear safe node within 0.11 s (paper Fig. 13B); the
analysis reports the latency from the log alone."""

import math

import pytest

from legbot.analysis.analyze import analyze
from legbot.analysis.redirects import swing_aims
from legbot.recording.reader import open_log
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


# LF's first swing after 3 s with the block on its aim (seed 0: before the inner ToF pair was
# tilted, that aim lay below the near edge of every view) and RF's first after 5 s with the block
# 2 cm further ahead; bench/aquro_sudden_trials.py runs these and more (both fore legs, seeds)
@pytest.mark.parametrize("leg, after_s, ahead_m", [("LF", 3.0, 0.0), ("RF", 5.0, 0.02)])
def test_the_swing_is_redirected_within_0_11_s(tmp_path, blind_log, leg, after_s, ahead_m):
    swing = swing_aims(open_log(blind_log), leg, after_s, 1)[0]  # a third of the way through its flight
    appear = swing["appear"]
    x = swing["aim"][0] + ahead_m * math.cos(swing["yaw"])
    y = swing["aim"][1] + ahead_m * math.sin(swing["yaw"])
    log = tmp_path / "sudden.mcap"
    overrides = [f"duration_s={appear + 0.5}", f"controller.params.step_length_m={STRIDE}",
                 f"obstacles=[{{type: box, position: [{x:.3f}, {y:.3f}], size: [0.03, 0.03, 0.02], "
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
