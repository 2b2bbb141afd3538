"""CENTAURO obstacle A end to end in PyBullet: the LiDAR estimate, the StepOver plan (a Reshape
before every lift) executed quasi-statically with the centre of mass inside the support
polygon, the robot at the goal with no fall and no link but a wheel touching the box."""

import pathlib

import pytest

from legbot.analysis.analyze import analyze
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

CENTAURO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "centauro"
WHEELS = {f"{leg}_wheel" for leg in ("FL", "FR", "HL", "HR")}


@pytest.fixture(scope="module")
def a_log(tmp_path_factory):
    log = tmp_path_factory.mktemp("A") / "A.mcap"
    return run_scenario(load_scenario(CENTAURO / "A.yaml"), log), log


def test_obstacle_a_is_stepped_over_to_the_goal(a_log):
    result, log = a_log
    assert result.status == "goal"
    report = analyze(log).to_json()
    assert report["falls"] == 0 and report["final_error"]["distance_m"] < 0.15
    counts = report["collisions"]["counts"]  # a wheel on the box is the leg's foot, not the body
    assert counts["body"] == counts["shin"] == counts["upper_leg"] == 0
    plans = [p for topic, t, p in open_log(log).messages(["/controller/decisions"]) if p["kind"] == "plan"]
    assert len(plans) == 1
    primitives = plans[0]["primitives"]
    steps = [k for k, p in enumerate(primitives) if p.startswith("Step")]
    assert [primitives[k] for k in steps] == ["StepOver"] * 4
    assert all(primitives[k - 1] == "Reshape" for k in steps)  # a Reshape before every lift
    assert abs(plans[0]["obstacle"]["height_m"] - 0.15) < 0.01


def test_only_wheels_touch_the_box_and_the_com_stays_inside_the_support(a_log):
    log = a_log[1]
    touching = {p["link"] for topic, t, p in open_log(log).messages(["/contacts"]) if p["event"] == "begin"}
    assert touching <= WHEELS
    states = [p for topic, t, p in open_log(log).messages(["/controller/state"])]
    lifted = [s for s in states if len(s["grounded"]) == 3]
    assert lifted and min(s["support_margin_m"] for s in states) > 0  # quasi-static, every control step


def test_a_thin_bar_is_stepped_over_with_the_rear_pair_on_its_own_tuck(tmp_path):
    # 5 cm deep: the rear pair's lifts need the front wheels rolled back farther than the front
    # pair's lifts allow the rear wheels forward (one tuck for both found no plan)
    scenario = load_scenario(CENTAURO / "A.yaml", overrides=["obstacles=[{type: box, position: [2.0, 0.0], "
                                                              "size: [0.05, 2.0, 0.12]}]"])
    result = run_scenario(scenario, tmp_path / "bar.mcap")
    assert result.status == "goal"
    report = analyze(tmp_path / "bar.mcap").to_json()
    assert report["falls"] == 0 and report["collisions"]["counts"]["body"] == 0
    plans = [p for topic, t, p in open_log(tmp_path / "bar.mcap").messages(["/controller/decisions"])
             if p["kind"] == "plan"]
    assert [p for p in plans[0]["primitives"] if p.startswith("Step")] == ["StepOver"] * 4


def test_a_box_higher_than_the_home_stance_lifts_is_stepped_on_with_the_pelvis_raised(tmp_path):
    # 21 cm: at the home pelvis height no leg lifts a wheel 7 cm above it (the wheel rises ~0.28 m
    # at most there); 0.80 m up it does, and the front wheels roll back on the top to step down
    scenario = load_scenario(CENTAURO / "B.yaml", overrides=["obstacles=[{type: box, position: [2.0, 0.0], "
                                                              "size: [0.45, 1.2, 0.21]}]", "goal.position=[3.9, 0.0]"])
    log = tmp_path / "high.mcap"
    assert run_scenario(scenario, log).status == "goal"
    report = analyze(log).to_json()
    assert report["falls"] == 0
    touching = {p["link"] for topic, t, p in open_log(log).messages(["/contacts"]) if p["event"] == "begin"}
    assert touching <= WHEELS
    reasons = [p["reason"] for topic, t, p in open_log(log).messages(["/controller/decisions"])
               if p["kind"] == "plan_reason"]
    assert len(reasons) == 1 and "pelvis 0.800 m up" in reasons[0] and "roll 0.05 m back on the top" in reasons[0]
