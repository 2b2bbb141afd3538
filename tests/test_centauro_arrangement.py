"""CENTAURO in PyBullet on the robustness sweep's side-D-then-A arrangement (scenarios/centauro/
sweep.yaml): D beside the line is driven around, then the 1 m bar A behind it is stepped over.
The detour around D is replanned on the way, from where the point past D lies inside A's
footprint; its target must stay in the gap before A, not move on past A (the robot then drove
around A as well and A's StepOver was lost)."""

import pathlib

from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

CENTAURO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "centauro"
SIDE_D_THEN_A = ["duration_s=300", "goal.position=[5.0, 0.0]", "robot.start.x=0.18", "robot.start.y=0.56",
                 "obstacles=[{type: box, position: [1.8, 0.35], size: [0.15, 0.45, 0.19]},"
                 " {type: box, position: [3.6, 0.0], size: [0.20, 1.0, 0.15]}]"]


def test_a_side_post_is_driven_around_and_the_bar_behind_it_stepped_over(tmp_path):
    log = tmp_path / "side-D-then-A.mcap"
    result = run_scenario(load_scenario(CENTAURO / "base.yaml", SIDE_D_THEN_A), log)
    assert result.status == "goal"
    plans = [p["primitives"] for topic, t, p in open_log(log).messages(["/controller/decisions"])
             if p["kind"] == "plan"]
    assert plans == [["DriveAround"], ["Drive", "Reshape", "StepOver", "Reshape", "StepOver", "Drive",
                                       "Reshape", "StepOver", "Reshape", "StepOver", "Drive"]]
    wheels = {f"{leg}_wheel" for leg in ("FL", "FR", "HL", "HR")}
    touching = {p["link"] for topic, t, p in open_log(log).messages(["/contacts"]) if p["event"] == "begin"}
    assert touching <= wheels
