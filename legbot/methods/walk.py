"""The ``walk`` controller: walk straight to the goal with a fixed gait and stop inside it.

With feedback, the stroke direction points at the goal in the body frame, the body turns to
face the goal while it is far, and the stroke shortens over the last ``approach_m`` so the
robot stops within the goal tolerance. Without feedback it walks open loop along its start
heading for the time the nominal speed needs to cover the start-goal distance, as the
paper's baseline runs do, and stops wherever it is.
"""

import dataclasses
import itertools
import math

import numpy as np

from legbot.config import MAX_DURATION_S, PERIOD_LIMIT_DOC, field
from legbot.errors import UserError
from legbot.locomotion.gaits import GAITS
from legbot.locomotion.trajectory import foot_offset
from legbot.locomotion.walker import Walker, mean_speed
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.readings import first_of_kind
from legbot.robots import UnreachableError


@dataclasses.dataclass(frozen=True)
class WalkParams:
    """Parameters of the walk controller."""

    gait: str = field("tripod", doc="gait schedule", choices=tuple(GAITS.names()))
    step_length_m: float = field(0.04, doc="stroke l of a foot relative to the body per step (eqs 2-3)",
                                 unit="m", gt=0, max=0.1)
    step_height_m: float = field(0.03, doc="swing height h (eq 4)", unit="m", gt=0, max=0.12)
    # at least 0.1 s: a faster cycle swings the feet past their joint limits (1e-300 s asked for
    # a foot target 4e299 m away, a crash in the run's first step)
    period_s: float = field(2.0, doc=f"gait cycle period T, at least 0.1 s (ten cycles a second) and "
                                     f"{PERIOD_LIMIT_DOC}", unit="s", min=0.1, max=MAX_DURATION_S)
    feedback: bool = field(True, doc="steer to the goal from the body_pose sensor and stop inside it")
    turn_gain: float = field(1.0, doc="body turn per stroke per rad of heading error (feedback only)", min=0)
    max_turn_deg: float = field(10.0, doc="largest body turn per stroke (feedback only), at most 180 deg and within "
                                          "the legs' reach", unit="deg", min=0, max=180)
    approach_m: float = field(0.15, doc="distance to the goal over which the stroke shortens (feedback only)",
                              unit="m", gt=0)
    approach_floor: float = field(0.3, doc="shortest stroke while approaching, as a fraction of step_length_m "
                                        "(feedback only)", gt=0, max=1)
    stop_fraction: float = field(0.2, doc="stop once closer to the goal than this fraction of its tolerance",
                                 gt=0, max=1)
    ramp_cycles: float = field(1.0, doc="cycles over which the stroke grows from zero at the start, lasting "
                                        f"{PERIOD_LIMIT_DOC}", unit="cycles", min=0)

    def __post_init__(self):
        # 1e23 cycles: a stroke that never grew, exit 0 (a period_s beyond its own limit is reported alone)
        if self.period_s <= MAX_DURATION_S and self.ramp_cycles * self.period_s > MAX_DURATION_S:
            raise ValueError(f"ramp_cycles: expected at most {math.floor(MAX_DURATION_S / self.period_s)} cycles of period_s "
                             f"{self.period_s:g} s ({MAX_DURATION_S:,.0f} s, the longest run), found {self.ramp_cycles:g}")


def check_reach(robot, gait, params):
    """UserError unless every leg can follow the nominal trajectory in any stroke direction."""
    period = 1.0 / gait.swing_fraction  # T in swing durations (eqs 2-4)
    for leg in robot.legs:
        for direction in np.linspace(-math.pi, math.pi, 8, endpoint=False):
            for t in np.linspace(0.0, period, 25):
                offset = foot_offset(t, 0.0, period, params.step_length_m, params.step_height_m, direction)
                try:
                    leg.ik(np.array(leg.neutral_foot_xyz) + offset)
                except UnreachableError as exc:
                    raise UserError(f"controller.params: step_length_m {params.step_length_m} m with "
                                    f"step_height_m {params.step_height_m} m is beyond the reach of robot "
                                    f"{robot.name!r}: {exc}") from None
    if params.feedback:
        check_turn_reach(robot, params)


def check_turn_reach(robot, params):
    """UserError unless every leg reaches its neutral foothold turned by the largest turn either
    way and shifted half a stroke in any direction. A turning stroke sets a foot down and lifts it
    half a turn from neutral; the whole turn is the margin for the support motion and for a turn
    that changes mid-stroke (60 deg on the hexapod passed a check at half the turn and stopped the
    run with a foot target outside the joint limits; 1e23 deg with a large turn_gain did too)."""
    turn = math.radians(params.max_turn_deg)
    for leg in robot.legs:
        x, y, z = leg.neutral_foot_xyz
        for angle, direction in itertools.product((-turn, turn), np.linspace(-math.pi, math.pi, 8, endpoint=False)):
            shift = params.step_length_m / 2
            target = (x * math.cos(angle) - y * math.sin(angle) + shift * math.cos(direction),
                      x * math.sin(angle) + y * math.cos(angle) + shift * math.sin(direction), z)
            try:
                leg.ik(np.array(target))
            except UnreachableError as exc:
                raise UserError(f"controller.params.max_turn_deg: expected a turn per stroke the legs of robot "
                                f"{robot.name!r} reach with step_length_m {params.step_length_m:g} m, found "
                                f"{params.max_turn_deg:g} deg: {exc}") from None


def _clip(value, lower, upper):
    """float(np.clip(value, lower, upper)) for one float, without numpy's scalar overhead: a value
    equal to a bound (or NaN) is kept as np.clip keeps it, so -0.0 and NaN come out alike."""
    value = value if value >= lower or value != value else lower
    return value if value <= upper or value != value else upper


@CONTROLLERS.register("walk")
class Walk(Controller):
    """Walks to the goal with one gait; finished once standing still (at the goal with feedback)."""

    Params = WalkParams
    required_sensors = ("body_pose",)
    read_sensors = ("body_pose",)

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        self.gait = GAITS.get(params.gait, where="controller.params.gait").for_robot(robot)
        check_reach(robot, self.gait, params)
        self.walker = None
        self.stop_reason = None
        distance = math.dist(context.start_xy, context.goal_xy)
        # open loop: the time the nominal speed needs, plus half the ramp-up (mean speed halves there)
        speed = mean_speed(self.gait, params.period_s, params.step_length_m)
        self.open_loop_s = distance / speed + params.ramp_cycles * params.period_s / 2

    def _start(self, t):
        feet = {leg.name: leg.neutral_foot_xyz for leg in self.robot.legs}
        self.walker = Walker(self.gait, feet, self.params.period_s, 0.0, self.params.step_height_m, start_t=t)
        return {"kind": "gait_start", "gait": self.gait.name, "period_s": self.params.period_s,
                "step_length_m": self.params.step_length_m, "step_height_m": self.params.step_height_m,
                "feedback": self.params.feedback}

    def _ramp(self, t):
        if self.params.ramp_cycles == 0:
            return 1.0
        return min(1.0, self.walker.cycles(t) / self.params.ramp_cycles)

    def _steer(self, t, pose):
        """(step length m, direction rad, turn rad, distance m) for this control step."""
        x, y, _ = pose.values["position"]
        yaw = pose.values["yaw"]
        gx, gy = self.context.goal_xy
        distance = math.hypot(gx - x, gy - y)
        bearing = math.remainder(math.atan2(gy - y, gx - x) - yaw, math.tau)
        limit = math.radians(self.params.max_turn_deg)
        far = distance > self.params.approach_m
        turn = _clip(self.params.turn_gain * bearing, -limit, limit) if far else 0.0
        length = self.params.step_length_m * self._ramp(t) * _clip(distance / self.params.approach_m,
                                                                  self.params.approach_floor, 1.0)
        return length, bearing, turn, distance

    def _joint_targets(self, feet):
        targets = {}
        for leg in self.robot.legs:
            targets.update(zip(leg.joints, leg.ik(feet[leg.name])))
        return targets

    def step(self, t, readings):
        """Joint targets from the IK of the walker's foot targets; see the module docstring."""
        decisions = []
        if self.walker is None:
            decisions.append(self._start(t))
        state = {}
        if self.params.feedback:
            pose = first_of_kind(readings, "body_pose")
            if pose is None:
                raise RuntimeError("walk needs a body_pose reading at every control step")
            length, direction, turn, distance = self._steer(t, pose)
            state["distance_to_goal_m"] = distance
            if distance < self.params.stop_fraction * self.context.goal_tolerance_m and not self.stop_reason:
                self.stop_reason = "inside the goal tolerance"
        else:
            length, direction, turn = self.params.step_length_m * self._ramp(t), 0.0, 0.0
            if t - self.walker.start_t >= self.open_loop_s and not self.stop_reason:
                self.stop_reason = "walked the planned time"
        if self.stop_reason and not self.walker.stopping:
            self.walker.stop()
            decisions.append({"kind": "gait_stop", "reason": self.stop_reason, **state})
        if not self.walker.stopping:
            self.walker.steer(length, direction, turn)
        was_stopped = self.walker.stopped
        feet = self.walker.advance(t)
        if self.walker.stopped and not was_stopped:
            decisions.append({"kind": "standing", "reason": "every foot down on its neutral point"})
        state.update({"cycle": round(self.walker.cycles(t), 4), "step_length_m": self.walker.step_length_m,
                      "direction_rad": self.walker.direction_rad, "turn_rad": self.walker.turn_rad,
                      "legs": self.walker.status()})
        return Command(joint_positions=self._joint_targets(feet), decisions=decisions, state=state,
                       finished=self.walker.stopped)
