"""The cpg controller stops at the goal (so a benchmark cell ends there instead of timing out):
fed body poses, it stops starting swings inside the goal's stop radius or past the goal along
its start heading, lands the swings under way, holds its stance and reports finished."""

import dataclasses

import pytest

from legbot.methods.base import CONTROLLERS, ControlContext
from legbot.methods.cpg_params import CpgParams
from legbot.readings import Reading
from legbot.robots import load_robot

RATE_HZ = 120.0


def _controller(**params):
    robot = load_robot("aquro")
    context = ControlContext(start_xy=(0.0, 0.0), start_yaw=0.0, goal_xy=(1.0, 0.0), goal_tolerance_m=0.2,
                             control_dt=1.0 / RATE_HZ, seed=3)
    return CONTROLLERS.get("cpg")(dataclasses.replace(CpgParams(), **params), robot, context), robot


def _readings(robot, t, xy):
    load = robot.mass_kg * 9.81 / 4
    feet = {"force": {leg.foot_link: load for leg in robot.legs},
            "in_contact": {leg.foot_link: True for leg in robot.legs}}
    return {"feet": Reading("feet", "foot_contact", t, feet),
            "pose": Reading("pose", "body_pose", t, {"position": [xy[0], xy[1], 0.27], "yaw": 0.0})}


def _drive(controller, robot, t0, seconds, xy):
    """(decisions, commands) of ``seconds`` of control steps from ``t0`` with the body held at ``xy``."""
    decisions, commands = [], []
    for i in range(int(seconds * RATE_HZ)):
        command = controller.step(t0 + i / RATE_HZ, _readings(robot, t0 + i / RATE_HZ, xy))
        decisions += command.decisions
        commands.append(command)
    return decisions, commands


@pytest.mark.parametrize("xy, reason", [((0.95, 0.02), "inside the goal tolerance"),
                                        ((1.05, 0.5), "past the goal along the start heading")])
def test_it_stops_stepping_at_the_goal_and_holds_its_stance(xy, reason):
    controller, robot = _controller()
    decisions, commands = _drive(controller, robot, 0.0, 6.0, (0.0, 0.0))
    assert sum(d["kind"] == "swing_start" for d in decisions) >= 4  # it walks while far from the goal
    assert not any(c.finished for c in commands)
    decisions, commands = _drive(controller, robot, 6.0, 3.0, xy)
    assert [d["reason"] for d in decisions if d["kind"] == "cpg_stop"] == [reason]
    stop = next(i for i, d in enumerate(decisions) if d["kind"] == "cpg_stop")
    assert not any(d["kind"] == "swing_start" for d in decisions[stop:])
    done = [i for i, c in enumerate(commands) if c.finished]
    assert done and done[0] < 1.5 * RATE_HZ  # the swing under way lands within its 1.2 s
    assert all(c.finished for c in commands[done[0]:])
    assert commands[-1].joint_positions == commands[done[0]].joint_positions  # the stance holds


def test_without_stop_at_goal_it_walks_on():
    controller, robot = _controller(stop_at_goal=False)
    decisions, commands = _drive(controller, robot, 0.0, 6.0, (0.95, 0.0))
    assert not any(d["kind"] == "cpg_stop" for d in decisions) and not any(c.finished for c in commands)
    assert sum(d["kind"] == "swing_start" for d in decisions) >= 4
