"""CENTAURO obstacle A in PyBullet: whichever plan the LiDAR estimate leads to, it is executed
quasi-statically, with the centre of mass inside the support polygon at every control step and
no link but a wheel touching the box.

Not asserted: that A ends at the goal. The box estimate at the plan varies by about 1 mm
between processes on identical LiDAR input (0.2234 / 0.2235 / 0.2242 m deep; not yet traced:
some Open3D step), and at 0.2242 m the planner picks StepOn/StepDown instead of StepOver,
which then times out. Same-seed determinism of this run is an open bug (issue 7)."""

import pathlib

import pytest

from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

CENTAURO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "centauro"
WHEELS = {f"{leg}_wheel" for leg in ("FL", "FR", "HL", "HR")}


@pytest.fixture(scope="module")
def a_log(tmp_path_factory):
    log = tmp_path_factory.mktemp("A") / "A.mcap"
    return run_scenario(load_scenario(CENTAURO / "A.yaml"), log), log


def test_only_wheels_touch_the_box_and_the_com_stays_inside_the_support(a_log):
    log = a_log[1]
    touching = {p["link"] for topic, t, p in open_log(log).messages(["/contacts"]) if p["event"] == "begin"}
    assert touching <= WHEELS
    states = [p for topic, t, p in open_log(log).messages(["/controller/state"])]
    lifted = [s for s in states if len(s["grounded"]) == 3]
    assert lifted and min(s["support_margin_m"] for s in states) > 0  # quasi-static, every control step
