"""The centauro report's check of the plans against the paper's (A stepped over, B stepped on,
C stepped on with all four wheels, D driven around), on plans and scenes with known answers."""

import math

from legbot.analysis.plans import crossing, crossings
from legbot.reports.centauro import paper_label, plan_problems

STEP_OVER = ["Drive", "Reshape", "StepOver", "Reshape", "StepOver", "Drive", "Reshape", "StepOver", "Reshape",
             "StepOver", "Drive"]
PAIR_ON_OFF = ["Drive", "Reshape", "StepOn", "Reshape", "StepOn", "Drive", "Reshape", "StepDown", "Reshape", "StepDown"]
STEP_ON = PAIR_ON_OFF * 2 + ["Drive"]
ALL_FOUR = (["Drive", "Reshape", "StepOn", "Reshape", "StepOn"] * 2
            + ["Drive", "Reshape", "StepDown", "Reshape", "StepDown"] * 2 + ["Drive"])


def box(x, y, size, yaw_deg=0.0):
    return {"type": "box", "position": [x, y, size[2] / 2], "yaw": math.radians(yaw_deg), "size": list(size)}


def plan(t, primitives, x, y):
    return {"t": t, "primitives": primitives, "planning_ms": 10.0, "obstacle": {"center_xy": [x, y]}}


A, B, C, D = (0.20, 1.0, 0.15), (0.40, 1.0, 0.15), (1.50, 0.8, 0.15), (0.15, 0.45, 0.19)


def test_a_plan_is_named_by_how_it_crosses():
    assert crossing(STEP_OVER) == "StepOver"
    assert crossing(STEP_ON) == "StepOn"
    assert crossing(ALL_FOUR) == "StepOn all four"
    assert crossing(["DriveAround"]) == "DriveAround"
    assert crossing(["Drive"]) == "Drive"


def test_the_paper_obstacles_are_known_by_size_a_wider_bar_too():
    assert [paper_label(box(0, 0, s)) for s in (A, B, C, D)] == ["A", "B", "C", "D"]
    assert paper_label(box(0, 0, (0.20, 1.2, 0.15), yaw_deg=15)) == "A"
    assert paper_label(box(0, 0, (0.30, 1.0, 0.15))) is None  # between A and B: not checked
    assert paper_label(box(0, 0, (0.20, 1.0, 0.25))) is None


def test_the_papers_plans_pass():
    scene = [box(2.0, 0.0, B), box(3.8, 0.0, D), box(5.6, 0.0, A)]
    found = [plan(1, STEP_ON, 2.01, 0.0), plan(80, ["DriveAround"], 3.79, 0.01), plan(120, STEP_OVER, 5.6, -0.01)]
    assert plan_problems(found, scene) == []


def test_an_obstacle_driven_around_with_the_one_before_it_is_not_planned():
    """The side-D-then-A regression of 106aec9: the detour around D went around A too."""
    scene = [box(1.8, 0.35, D), box(3.6, 0.0, A)]
    assert plan_problems([plan(1, ["DriveAround"], 1.79, 0.34)], scene) == ["A at (3.60, 0.00) not planned"]


def test_a_plan_other_than_the_papers_is_named():
    scene = [box(2.55, 0.0, C)]
    assert plan_problems([plan(1, STEP_ON, 2.56, 0.0)], scene) == ["C at (2.55, 0.00): StepOn, expected StepOn all four"]


def test_without_stepover_a_is_expected_to_be_stepped_on():
    scene = [box(2.0, 0.0, A)]
    assert plan_problems([plan(1, STEP_ON, 2.0, 0.0)], scene, disabled=("StepOver",)) == []
    assert plan_problems([plan(1, STEP_ON, 2.0, 0.0)], scene) == ["A at (2.00, 0.00): StepOn, expected StepOver"]


def test_a_plan_for_an_obstacle_that_is_not_there_is_named():
    scene = [box(2.0, 0.0, A)]
    found = [plan(1, STEP_OVER, 2.0, 0.0), plan(30, ["DriveAround"], 3.5, 1.0)]
    assert plan_problems(found, scene) == ["a plan at (3.50, 1.00) for no obstacle"]


def test_a_plan_belongs_to_the_turned_box_whose_footprint_holds_its_estimate():
    turned = box(2.0, 0.0, (0.20, 1.2, 0.15), yaw_deg=15)
    end = (2.0 - 0.5 * math.sin(math.radians(15)), 0.5 * math.cos(math.radians(15)))  # near the bar's end
    per_box, unmatched = crossings([plan(1, STEP_OVER, *end)], [turned])
    assert per_box[0][1] == ["StepOver"] and unmatched == []
    per_box, unmatched = crossings([plan(1, STEP_OVER, 2.0 + 0.5, 0.5)], [turned])  # off the turned footprint
    assert per_box[0][1] == [] and len(unmatched) == 1
