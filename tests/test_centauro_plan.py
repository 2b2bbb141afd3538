"""The centauro primitive planner on boxes of sizes and poses of our own, disabled primitives,
the support margin, and A* on the inflated occupancy grid."""

import math

import numpy as np
import pytest

from legbot.errors import UserError
from legbot.locomotion.wheeled_motion import Stance, support_margin
from legbot.methods.centauro_plan import Geometry, PlannerParams, check_disabled, plan_crossing
from legbot.perception.segmentation import Box
from legbot.planning.occupancy import astar, build_grid, first_free_along
from legbot.robots import load_robot

PARAMS = PlannerParams()


@pytest.fixture(scope="module")
def geometry():
    return Geometry(load_robot("centauro"))


def _box(depth, width, height, x=2.0, y=0.0, yaw=0.0):
    return Box(depth, width, height, (x, y), yaw, height, 200)


def _plan(geometry, box, disabled=(), around=True):
    return plan_crossing(box, geometry, PARAMS, disabled, lambda: around)


@pytest.mark.parametrize("box, first_step", [
    (_box(0.12, 1.3, 0.10, yaw=12.0), "StepOver"),   # thin and low: one swing clears it
    (_box(0.18, 0.9, 0.17, y=0.3), "StepOver"),
    (_box(0.55, 1.2, 0.12), "StepOn"),               # too deep for one swing
    (_box(1.10, 1.0, 0.16, yaw=-8.0), "StepOn"),
    (_box(0.30, 1.1, 0.16, x=3.0), "StepOn"),        # too deep and tall for one swing
])
def test_stepping_primitive_follows_height_and_depth(geometry, box, first_step):
    plan = _plan(geometry, box)
    steps = [p for p in plan.primitives if p.startswith("Step")]
    assert steps[0] == first_step
    assert len(steps) == (4 if first_step == "StepOver" else 8)  # every wheel: over, or on and down
    assert all(a == "Reshape" for a, b in zip(plan.primitives, plan.primitives[1:]) if b.startswith("Step"))
    if first_step == "StepOn":
        assert steps.count("StepOn") == steps.count("StepDown") == 4
        heights = [a.u for a in plan.actions if a.kind == "height"]
        for action in (a for a in plan.actions if a.kind == "step"):  # clearance = estimated height + 7 cm
            assert action.apex_z == pytest.approx(-heights[0] + box.height_m + 0.07)


def test_long_box_puts_all_four_wheels_on_top(geometry):
    long_plan = _plan(geometry, _box(1.6, 1.0, 0.12))
    steps = [p for p in long_plan.primitives if p.startswith("Step")]
    assert steps[:4] == ["StepOn"] * 4 and steps[4:] == ["StepDown"] * 4
    short = [p for p in _plan(geometry, _box(0.45, 1.0, 0.12)).primitives if p.startswith("Step")]
    assert short == ["StepOn", "StepOn", "StepDown", "StepDown"] * 2


def test_low_narrow_and_tall_obstacles(geometry):
    assert _plan(geometry, _box(0.3, 1.0, 0.03)).primitives == ["Drive"]
    assert _plan(geometry, _box(0.2, 0.4, 0.18)).primitives == ["DriveAround"]
    assert _plan(geometry, _box(0.3, 1.5, 0.45)).primitives == ["DriveAround"]
    # this leg model steps onto at most ~0.16 m (the paper's robot ~0.32 m): beyond, go around
    assert _plan(geometry, _box(0.3, 1.1, 0.25)).primitives == ["DriveAround"]


def test_disabled_primitives_give_another_plan_or_a_clear_error(geometry):
    box = _box(0.20, 1.0, 0.15)
    assert "StepOver" in _plan(geometry, box).primitives
    without = _plan(geometry, box, disabled=("StepOver",)).primitives
    assert "StepOver" not in without and "StepOn" in without and "StepDown" in without
    assert _plan(geometry, box, disabled=("StepOver", "StepOn")).primitives == ["DriveAround"]
    with pytest.raises(UserError, match="no plan crosses the obstacle.*StepOver"):
        _plan(geometry, box, disabled=("StepOver", "StepOn"), around=False)
    with pytest.raises(UserError, match="disabled_primitives: unknown primitive 'Jump'"):
        check_disabled(["Jump"], "controller.params.disabled_primitives")


def test_support_margin():
    square = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    assert support_margin(square, (0, 0)) == pytest.approx(1.0)
    assert support_margin(square, (0.5, 0)) == pytest.approx(0.5)
    assert support_margin(square, (1.5, 0)) == pytest.approx(-0.5)
    assert support_margin([(1, 0), (-1, 1), (-1, -1)], (0, 0)) == pytest.approx(1 / math.sqrt(5))


def test_reshape_enlarges_the_support_triangle_of_a_front_lift(geometry):
    stance = Stance(load_robot("centauro"))
    three = {"FR", "HL", "HR"}
    before = stance.margin(three)
    stance.feet["FR"][1] = 0.0  # the partner wheel under the pelvis
    assert stance.margin(three) > before + 0.1


def test_a_detour_target_inside_another_footprint_moves_on_to_the_first_free_point():
    # two posts on the line to the goal, footprints overlapping: the point just past the first
    # lies in the second's footprint and there is no gap between them
    posts = np.array([(x, y) for x in (1.0, 1.6) for y in np.arange(-0.1, 0.1, 0.02)])
    grid = build_grid(posts, (-1.0, -2.0), (5.0, 2.0), 0.05, (0.3, 0.3))
    target = first_free_along(grid, (0.0, 0.0), (4.0, 0.0), 1.4, 1.0)
    assert 1.9 < target[0] < 2.0 and target[1] == 0.0  # the second post's footprint ends at 1.6 + 0.3
    assert astar(grid, (0.0, 0.0), target) is not None
    assert first_free_along(grid, (0.0, 0.0), (1.7, 0.0), 1.4) == (1.7, 0.0)  # nothing free before the end


def test_a_detour_target_inside_the_next_footprint_moves_back_into_the_gap_before_it():
    # a post, then a wide bar 1.0 m on: their footprints leave a gap from 1.3 to 1.7 m, and the
    # point past the post (1.75 m) lies in the bar's; the detour ends in the gap, before the bar
    post = [(1.0, y) for y in np.arange(-0.1, 0.1, 0.02)]
    bar = [(2.0, y) for y in np.arange(-1.0, 1.0, 0.02)]
    grid = build_grid(np.array(post + bar), (-1.0, -2.0), (5.0, 2.0), 0.05, (0.3, 0.3))
    target = first_free_along(grid, (0.0, 0.0), (4.0, 0.0), 1.75, 1.0)
    assert 1.6 < target[0] < 1.7 and target[1] == 0.0  # the free point nearest 1.75 m, going back
    assert first_free_along(grid, (0.0, 0.0), (4.0, 0.0), 1.5, 1.0) == (1.5, 0.0)  # a free point stays
    assert first_free_along(grid, (0.0, 0.0), (4.0, 0.0), 1.75)[0] > 2.3  # without a way back: past the bar


def test_astar_goes_around_an_inflated_obstacle():
    wall = np.array([(2.0, y) for y in np.arange(-0.3, 0.3, 0.02)])
    grid = build_grid(wall, (-1.0, -2.0), (5.0, 2.0), 0.05, (0.3, 0.3))
    path = astar(grid, (0.0, 0.0), (4.0, 0.0))
    assert path is not None and math.dist(path[-1], (4.0, 0.0)) < 0.05
    assert min(abs(y) for x, y in path if abs(x - 2.0) < 0.05) > 0.6  # passes beside the inflated wall
    blocked = build_grid(np.array([(2.0, y) for y in np.arange(-2.0, 2.0, 0.02)]), (-1.0, -2.0), (5.0, 2.0),
                         0.05, (0.3, 0.3))
    assert astar(blocked, (0.0, 0.0), (4.0, 0.0)) is None


@pytest.mark.parametrize("box", [_box(0.16, 1.1, 0.12, yaw=10.0), _box(0.5, 1.2, 0.14, y=-0.2)])
def test_plans_execute_on_one_joint_configuration_per_leg(geometry, box):
    """The executor's motions (no simulator; the body stands where the plan puts it) follow a
    plan of boxes of our own sizes without a leg flipping between IK branches, a steering limit
    or the centre of mass leaving the support polygon (each raises PlanError)."""
    from legbot.locomotion import wheeled_motion as motion

    plan = _plan(geometry, box)
    stance, dt = Stance(load_robot("centauro")), 1 / 30
    stance.joint_targets()
    lifts = 0
    for action in plan.actions:
        if action.kind == "stance":
            moves = motion.roll_feet(stance, action.feet, dt)
        elif action.kind == "reshape":
            moves = motion.roll_feet(stance, {action.leg: action.target}, dt)
        elif action.kind == "height":
            moves = motion.body_height(stance, action.u, dt)
        elif action.kind == "step":
            moves, lifts = motion.swing_foot(stance, action.leg, action.path, dt, PARAMS.min_support_margin_m,
                                             PARAMS.min_swing_margin_m), lifts + 1
        else:
            continue  # driving moves the body, not the legs
        for _ in moves:
            stance.joint_targets()
            assert stance.margin() > 0
    assert lifts == sum(p.startswith("Step") for p in plan.primitives)


def test_a_roll_whose_knee_peaks_at_its_limit_between_the_checked_samples_is_executed():
    """Sweep run C (start s2): the rear wheel's last Reshape on top of the box, checked at 1 cm
    samples, passes a point where the exact IK needs the knee a hair past its limit; the
    executor takes the angles interpolated along the followed path there, inside the limits."""
    from legbot.locomotion import wheeled_motion as motion

    stance = Stance(load_robot("centauro"))
    leg, z = stance.legs["HR"], -0.6273
    with pytest.raises(ValueError):
        leg.ik((-0.365, -0.146, z))  # between two samples of the roll below
    stance.feet["HR"] = np.array([-0.332, -0.3242, z])
    stance.joint_targets()
    knees = []
    for _ in motion.roll_feet(stance, {"HR": (-0.37325, -0.1013)}, 1 / 60, 0.12):
        knees.append(stance.joint_targets()["HR_knee_pitch"])
    assert stance.feet["HR"][:2] == pytest.approx((-0.37325, -0.1013))
    assert max(knees) <= leg.limits[2].upper and max(knees) > leg.limits[2].upper - 0.01
    assert not stance.tracks
