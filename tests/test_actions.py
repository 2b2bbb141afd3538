"""The titan8 actions: movement vectors (eqs 17-19), the crawl executor's schedule and reach
checks without a simulator, then A1-A4 executed open loop through the real run loop in PyBullet."""

import dataclasses
import math

import numpy as np
import pytest

from legbot.config import field
from legbot.locomotion.actions import (C1, ActionParams, ActionPlanner, MovementVector, ObstacleBox, PlanError, a1,
                                       cycles_needed)
from legbot.locomotion.crawl import CRAWL_ORDER, plan_cycle, stability_margin
from legbot.locomotion.crawl_executor import CrawlExecutor
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.recording.reader import open_log
from legbot.robots import UnreachableError, load_robot
from legbot.scenario import build_scenario
from legbot.sim.loop import run_scenario

TEST_CONTROLLER = "test_titan8_actions"


@pytest.fixture(scope="module")
def card():
    return load_robot("titan8")


@pytest.fixture
def executor(card):
    return CrawlExecutor(card)


def test_c1_is_eq_19_in_metres():
    assert C1.to_mm() == [200, 0, 0, 50, 50, 50, 50, 50, 50, 50, 50]
    assert C1.dx_m == pytest.approx(0.2) and C1.up("RH") == pytest.approx(0.05)
    with pytest.raises(ValueError, match="11 elements"):
        MovementVector.from_mm([200, 0, 0])
    with pytest.raises(ValueError, match=">= 0"):
        MovementVector(0.1, up_m=(-0.01, 0, 0, 0))


def test_a_cycle_moves_legs_4_2_3_1_one_at_a_time_and_the_body_by_dx(executor):
    phases = plan_cycle(executor.state, C1, executor.geometry, executor.timing)
    assert [p.leg for p in phases if p.kind == "swing"] == ["RH", "RF", "LH", "LF"]
    end = phases[-1].end
    assert end.body[0] == pytest.approx(0.2)
    for leg in CRAWL_ORDER:  # every foot travelled dx and is back on the ground
        assert end.feet[leg][0] - executor.state.feet[leg][0] == pytest.approx(0.2)
        assert end.feet[leg][2] == pytest.approx(executor.state.feet[leg][2])
    swings = [p for p in phases if p.kind == "swing"]
    assert all(p.apex_z - p.start.feet[p.leg][2] == pytest.approx(0.05) for p in swings)


def test_every_swing_keeps_the_body_inside_the_support_triangle(executor):
    state = executor.state
    for vector in [C1, C1, dataclasses.replace(C1, dx_m=0.0, dy_m=0.12), dataclasses.replace(C1, dx_m=0.0, dy_m=-0.12)]:
        for phase in plan_cycle(state, vector, executor.geometry, executor.timing):
            if phase.kind == "swing":
                tri = [phase.start.feet[leg][:2] for leg in CRAWL_ORDER if leg != phase.leg]
                assert stability_margin(phase.start.body_xyz()[:2], tri) >= executor.geometry.sway_margin_m - 1e-9
        state = phase.end


def test_executor_reports_action_cycle_and_swing_leg(executor):
    executor.enqueue(a1() * 2)
    cycle_s = executor.timing.cycle_s + executor.timing.transfer_s  # the first cycle sways first
    t, seen = 0.0, []
    while not executor.idle or t == 0.0:
        executor.joint_targets(t)
        status = executor.status()
        if status.swing_leg and (not seen or seen[-1] != status.swing_leg):
            seen.append(status.swing_leg)
            assert status.legs[status.swing_leg] == "swing" and list(status.legs.values()).count("swing") == 1
        t += 0.01
    assert seen == ["RH", "RF", "LH", "LF"] * 2
    assert status.cycle == 2 and status.phase == "idle"
    assert t == pytest.approx(cycle_s + executor.timing.cycle_s, abs=0.02)


def test_unreachable_targets_raise_instead_of_clamping(executor):
    with pytest.raises(UnreachableError, match="A1 cycle 1/1"):
        executor.enqueue(a1(dataclasses.replace(ActionParams(), default=dataclasses.replace(C1, dx_m=0.6))))
    assert executor.idle  # nothing was queued


def test_cycles_per_action_follow_the_obstacle(executor):
    planner = ActionPlanner(executor)
    state = executor.planning_state
    low = ObstacleBox(0.9, 1.0, -0.7, 0.7, 0.08)
    assert cycles_needed(planner, "A1", low, state) == 1
    assert cycles_needed(planner, "A2", low, state) == cycles_needed(planner, "A2", dataclasses.replace(
        low, x_near=0.9, x_far=1.0), state)
    near = cycles_needed(planner, "A2", low, state)
    far = cycles_needed(planner, "A2", dataclasses.replace(low, x_near=1.5, x_far=1.6), state)
    assert far > near  # a farther obstacle needs more approach cycles
    narrow = cycles_needed(planner, "A4", ObstacleBox(0.9, 1.2, -0.1, 0.1, 0.4), state)
    wide = cycles_needed(planner, "A4", ObstacleBox(0.9, 1.2, -0.4, 0.4, 0.4), state)
    assert wide > narrow
    with pytest.raises(PlanError):
        planner.a2(ObstacleBox(0.9, 1.4, -0.7, 0.7, 0.08), state)  # 0.5 m deep: too deep to stride


# --- A1-A4 in PyBullet through the real loop -------------------------------------------------

# plan name -> function(planner, executor) -> PlannedCycles; obstacles in the world frame, which
# is the executor's plan frame because every run starts at the origin heading +x
A2_BOX = ObstacleBox(0.9, 1.0, -0.7, 0.7, 0.08)  # 10 cm deep, 8 cm high, wider than the feet
A3_BOX = ObstacleBox(0.9, 1.3, -0.7, 0.7, 0.10)  # 40 cm deep, 10 cm high
A4_BOX = ObstacleBox(0.9, 1.2, -0.15, 0.15, 0.40)  # 30 cm cube-ish column, too high to cross
PLANS = {
    "a1x4": lambda planner, executor: a1() * 4,
    "a1x8": lambda planner, executor: a1() * 8,
    "a2": lambda planner, executor: planner.a2(A2_BOX),
    "a3": lambda planner, executor: planner.a3(A3_BOX),
    "a4": lambda planner, executor: planner.a4(A4_BOX),
}


@dataclasses.dataclass(frozen=True)
class FixedActionsParams:
    plan: str = field("a1x4", doc="which fixed action list to execute", choices=tuple(PLANS))


class FixedActions(Controller):
    """Test-only controller: executes one fixed action list open loop and logs the crawl status."""

    Params = FixedActionsParams

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        self.executor = None

    def step(self, t, readings):
        decisions = []
        if self.executor is None:
            self.executor = CrawlExecutor(self.robot, start_t=t)
            cycles = PLANS[self.params.plan](ActionPlanner(self.executor), self.executor)
            self.executor.enqueue(cycles)
            decisions.append({"kind": "plan", "cycles": len(cycles),
                              "steps": [c.step for c in cycles]})
        joints = self.executor.joint_targets(t)
        return Command(joint_positions=joints, decisions=decisions, state=self.executor.status().as_dict(),
                       finished=self.executor.idle)


@pytest.fixture(scope="module")
def fixed_actions_controller():
    # registered after collection, so the conformance test does not pick it up, and removed
    # afterwards so later in-process users of the registry (schema docs) do not see it
    CONTROLLERS.register(TEST_CONTROLLER, FixedActions)
    yield TEST_CONTROLLER
    CONTROLLERS._entries.pop(TEST_CONTROLLER)


def _box(box):
    return {"type": "box", "position": [(box.x_near + box.x_far) / 2, (box.y_min + box.y_max) / 2],
            "size": [box.depth, box.width, box.height]}


def _run(controller, plan, boxes, tmp_path, duration_s=150.0):
    scenario = build_scenario({
        "name": f"titan8-{plan}", "duration_s": duration_s, "robot": {"name": "titan8"},
        "goal": {"position": [5.0, 0.0]}, "controller": {"name": controller, "params": {"plan": plan}},
        "sensors": [], "obstacles": [_box(b) for b in boxes],
        "termination": {"stuck": False}, "recording": {"transforms_rate_hz": 10, "pose_rate_hz": 20}})
    log_path = tmp_path / f"{plan}.mcap"
    result = run_scenario(scenario, log_path)
    assert result.status == "finished", result.reason
    log = open_log(log_path)
    poses = [(t, payload) for topic, t, payload in log.messages(["/robot/pose"])]
    states = [payload for _, _, payload in log.messages(["/controller/state"])]
    contacts = [payload for _, _, payload in log.messages(["/contacts"])]
    return poses, states, contacts


def _xyz(pose):
    position = pose.pose.position
    return np.array([position.x, position.y, position.z])


def _yaw(pose):
    q = pose.pose.orientation
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def test_a1_walks_dx_per_cycle_straight(fixed_actions_controller, tmp_path):
    poses, states, contacts = _run(fixed_actions_controller, "a1x4", [], tmp_path)
    start, end = _xyz(poses[0][1]), _xyz(poses[-1][1])
    print(f"A1 x4: dx {end[0] - start[0]:.3f} m, dy {end[1] - start[1]:.3f} m, yaw {_yaw(poses[-1][1]):.3f} rad")
    assert end[0] - start[0] == pytest.approx(4 * 0.2, abs=0.06)  # 200 mm per cycle (eq 19)
    assert abs(end[1] - start[1]) < 0.03 and abs(_yaw(poses[-1][1])) < 0.05
    assert max(s["cycle"] for s in states) == 4
    assert min(_xyz(p)[2] for _, p in poses) > 0.15  # never sagged onto its belly


def test_eight_a1_cycles_keep_the_heading(fixed_actions_controller, tmp_path):
    # the feet's static friction (<friction_anchor/> in the URDF) stops the stance feet creeping:
    # without it the asymmetric leg order yawed the body +0.33 deg per cycle (2.6 deg over 8)
    poses, states, contacts = _run(fixed_actions_controller, "a1x8", [], tmp_path)
    start, end = _xyz(poses[0][1]), _xyz(poses[-1][1])
    yaw_deg = math.degrees(_yaw(poses[-1][1]))
    print(f"A1 x8: dx {end[0] - start[0]:.3f} m, dy {end[1] - start[1]:.3f} m, yaw {yaw_deg:+.2f} deg")
    assert abs(yaw_deg) < 0.8
    assert end[0] - start[0] == pytest.approx(8 * 0.2, abs=0.06) and abs(end[1] - start[1]) < 0.04


def test_a4_crab_walks_around_a_tall_box_and_back_on_the_line(fixed_actions_controller, tmp_path):
    poses, states, contacts = _run(fixed_actions_controller, "a4", [A4_BOX], tmp_path, duration_s=200.0)
    ys = [_xyz(p)[1] for _, p in poses]
    end = _xyz(poses[-1][1])
    planned = max(s["body_plan_xyz"][1] for s in states)
    print(f"A4: {max(s['cycle'] for s in states)} cycles, planned side step {planned:.3f} m, reached "
          f"{max(ys):.3f} m, end ({end[0]:.3f}, {end[1]:.3f}) m, contacts {len(contacts)}")
    # the crab steps slip a little outwards (about 2 cm per cycle): it goes at least as far as planned
    assert planned - 0.03 <= max(ys) <= planned + 0.15
    assert abs(end[1]) < 0.1 and end[0] > A4_BOX.x_far
    assert contacts == []  # never touched the obstacle


def test_a2_strides_over_a_low_box_without_touching_it(fixed_actions_controller, tmp_path):
    poses, states, contacts = _run(fixed_actions_controller, "a2", [A2_BOX], tmp_path)
    end = _xyz(poses[-1][1])
    print(f"A2: {max(s['cycle'] for s in states)} cycles, end x {end[0]:.3f} m, contacts {contacts}")
    assert contacts == []
    assert end[0] - 0.3 > A2_BOX.x_far  # the body's rear is past the far face


def test_a3_climbs_onto_and_over_a_box(fixed_actions_controller, tmp_path):
    poses, states, contacts = _run(fixed_actions_controller, "a3", [A3_BOX], tmp_path)
    end = _xyz(poses[-1][1])
    feet_on_top = {c["link"] for c in contacts if c["event"] == "begin"}
    print(f"A3: {max(s['cycle'] for s in states)} cycles, end {end}, touched by {sorted(feet_on_top)}")
    assert feet_on_top == {f"{leg}_foot" for leg in CRAWL_ORDER}  # every foot stood on top, nothing else
    assert end[0] - 0.3 > A3_BOX.x_far and end[2] == pytest.approx(0.1823, abs=0.03)
