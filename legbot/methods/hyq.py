"""The ``hyq`` controller: the hyq paper's reactive trot (sec. VI), blind or with foothold corrections.

With ``vision`` (scenarios/hyq set it) the controller maps the terrain from its RGB-D camera and
corrects each leg's foothold from a heightmap classifier (legbot.methods.hyq_footholds);
``vision: false`` is the blind trot, the same gait with no corrections. A trot (duty factor 0.5, 1.7 Hz, step height 0.12 m, sec. VII-A) with elliptical foot
trajectories (legbot.locomotion.elliptic_trot) at a commanded forward velocity. The stroke is
the commanded velocity times the stance time, plus a slow integral correction from the trunk
velocity (moving average over 1 / (2 f_s), sec. VI-C2) so slipping feet do not leave the robot
short of its command. The run ends when the trunk passes the goal.
"""

import dataclasses
import math

import numpy as np

from legbot.config import MAX_DURATION_S, MIN_RATE_HZ, PERIOD_LIMIT_DOC, RATE_LIMIT_DOC, field
from legbot.errors import UserError
from legbot.locomotion.elliptic_trot import EllipticTrot
from legbot.locomotion.gaits import GAITS
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.readings import first_of_kind
from legbot.robots import UnreachableError


@dataclasses.dataclass(frozen=True)
class HyqParams:
    """Parameters of the hyq controller."""

    velocity_mps: float = field(0.25, doc="commanded forward velocity", unit="m/s", gt=0, max=0.8)
    frequency_hz: float = field(1.7, doc=f"step frequency f_s (sec. VII-A), {RATE_LIMIT_DOC}", unit="Hz",
                                min=MIN_RATE_HZ)
    step_height_m: float = field(0.12, doc="swing height of the ellipse (sec. VII-A)", unit="m", gt=0, max=0.2)
    max_step_height_m: float = field(0.2, doc="highest swing apex above the origin that vision may raise a step to "
                                              "when the map shows terrain under the foot's path", unit="m", gt=0,
                                     max=0.3)
    vision: bool = field(False, doc="map the terrain with a camera sensor and correct the footholds (false: the "
                                   "blind trot)")
    ramp_s: float = field(1.5, doc="time over which the commanded velocity and the step height ramp up from zero, "
                                   f"{PERIOD_LIMIT_DOC}", unit="s", min=0, max=MAX_DURATION_S)
    heading_gain: float = field(0.5, doc="body turn per stance per rad of heading error (keeps the robot on "
                                         "the start line when collisions and corrections turn or push it aside; "
                                         "0: none)", min=0)
    attitude_gain: float = field(0.5, doc="share of the trunk's roll and pitch that the legs take out by "
                                          "lengthening on the low side and shortening on the high side (0: none)",
                                 min=0, max=1)
    random_start_phase: bool = field(True, doc="start the gait clock at a phase drawn from the seed, so trials "
                                               "meet an obstacle at different phases of the step cycle")
    velocity_gain: float = field(0.5, doc="integral gain of the velocity correction (stroke velocity added "
                                          "per metre of lag behind the command)", unit="1/s", min=0)


def reachable_ik(leg, target):
    """Joint angles for ``target`` (m, base frame), or for the nearest point the leg reaches (a
    correction plus a raised swing may leave the workspace): first the target lowered towards
    the neutral foot height at the same xy (a foot that cannot rise yet is not pushed
    horizontally towards what it is rising to clear), then points towards the neutral foot point."""
    neutral, target = np.asarray(leg.neutral_foot_xyz), np.asarray(target, dtype=float)
    try:
        return leg.ik(target)
    except UnreachableError:
        pass
    lowered = [np.array([target[0], target[1], neutral[2] + f * (target[2] - neutral[2])])
               for f in np.linspace(1.0, 0.0, 11)[1:] if target[2] > neutral[2]]
    for point in lowered + [neutral + f * (target - neutral) for f in np.linspace(1.0, 0.0, 11)[1:]]:
        try:
            return leg.ik(point)
        except UnreachableError:
            continue
    return leg.ik(neutral)


MAX_TURN_RAD = 0.1  # largest body turn per stance
LINE_LOOKAHEAD_M = 1.0  # distance over which the heading hold steers back to the start line
MAX_STEER_RAD = 0.15  # ... at most this far off the start heading (the camera's view stays on the course)
MAX_BOOST = 0.3  # largest share of the command the velocity correction adds to the stroke


class MovingAverage:
    """Mean of the samples of the last ``window_s`` seconds (sec. VI-C2: t_w = 1 / (2 f_s))."""

    def __init__(self, window_s):
        self.window_s = window_s
        self.samples = []

    def add(self, t, value):
        """Add ``value`` at time ``t`` (s) and return the mean over the window."""
        self.samples.append((t, np.asarray(value, dtype=float)))
        while self.samples[0][0] < t - self.window_s:
            self.samples.pop(0)
        return np.mean([v for _, v in self.samples], axis=0)


@CONTROLLERS.register("hyq")
class Hyq(Controller):
    """The reactive trot of the hyq paper; see the module docstring."""

    Params = HyqParams
    required_sensors = ("body_pose",)
    read_sensors = ("body_pose", "camera", "joint_state")

    @classmethod
    def derived_channels(cls, params, robot):
        """With ``vision``: the terrain map and each leg's heightmap."""
        if not params.vision:
            return ()
        from legbot.methods.hyq_footholds import derived_channels

        return derived_channels(robot.leg_names)

    @classmethod
    def check(cls, scenario, robot):
        """Also: with ``vision`` the scenario carries a camera sensor (the RGB-D camera it maps from)."""
        problems = super().check(scenario, robot)
        if scenario.controller.params.vision and not any(s.type == "camera" for s in scenario.sensors):
            problems.append(f"{scenario.source}: sensors: controller 'hyq' with vision needs a camera sensor "
                            f"(its depth image); add one or set controller.params.vision: false")
        return problems

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        if params.frequency_hz > 0.5 / context.control_dt:  # 1e23 Hz: a gait clock sampled at random phases
            raise UserError(f"controller.params.frequency_hz: expected at most half the control rate "
                            f"({0.5 / context.control_dt:g} Hz, a stance and a swing of one control step each), "
                            f"found {params.frequency_hz:g} Hz")
        if params.step_height_m > params.max_step_height_m:  # vision capped every swing below the blind one
            raise UserError(f"controller.params.max_step_height_m: expected at least step_height_m "
                            f"({params.step_height_m:g} m), found {params.max_step_height_m:g} m")
        gait = GAITS.get("trot")
        gait.check_legs(robot.name, robot.leg_names)
        feet = {leg.name: leg.neutral_foot_xyz for leg in robot.legs}
        self.trot = EllipticTrot(gait, feet, params.frequency_hz, params.step_height_m)
        self.trunk_velocity = MovingAverage(1.0 / (2.0 * params.frequency_hz))
        self.vision = None
        if params.vision:
            from legbot.methods.hyq_footholds import FootholdVision
            self.vision = FootholdVision(robot)
        self.joint_angles = robot.neutral_joint_positions()
        self.started = None
        self.velocity_avg = np.zeros(2)
        self.lag_m = 0.0
        self.last_t = None

    def _heading_axes(self):
        yaw = self.context.start_yaw
        return np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])

    def _velocity(self, t, pose):
        """Stroke velocity (m/s) and the filtered trunk velocity along the heading (m/s)."""
        forward, _ = self._heading_axes()
        v_avg = self.velocity_avg = self.trunk_velocity.add(t, pose.values["linear_velocity"][:2])
        along = float(v_avg @ forward)
        ramp = 1.0 if self.params.ramp_s == 0 else min(1.0, (t - self.started) / self.params.ramp_s)
        self.trot.height_scale = ramp
        command = self.params.velocity_mps * ramp
        dt = t - self.last_t if self.last_t is not None else 0.0
        self.last_t = t
        # distance behind the command (m), at most what adds MAX_BOOST of the command to the stroke:
        # unbounded, a robot held by an obstacle for seconds came free at three times its command
        cap = MAX_BOOST * command / self.params.velocity_gain if self.params.velocity_gain > 0 else 0.0
        self.lag_m = min(cap, max(0.0, self.lag_m + (command - along) * dt))
        return command + self.params.velocity_gain * self.lag_m, along, command

    def step(self, t, readings):
        """Joint targets from the IK of the trot's foot targets."""
        pose = first_of_kind(readings, "body_pose")
        if pose is None:
            raise RuntimeError("hyq needs a body_pose reading at every control step")
        decisions = []
        if self.started is None:
            self.started = t
            phase = np.random.default_rng([self.context.seed, 8]).uniform() if self.params.random_start_phase else 0.0
            self.trot.start_t = t - phase * self.trot.period_s
            decisions.append({"kind": "gait_start", "gait": "trot", "frequency_hz": self.params.frequency_hz,
                              "step_height_m": self.params.step_height_m, "velocity_mps": self.params.velocity_mps,
                              "start_phase": round(phase, 4), "vision": self.params.vision})
        stroke_v, along, command = self._velocity(t, pose)
        # the paper's robot is teleoperated along the course; here the operator holds the line through
        # the start along the start heading, steering back to it over LINE_LOOKAHEAD_M (a robot pushed
        # aside walks its feet out of the strip its camera has mapped)
        _, left = self._heading_axes()
        offset = float((np.asarray(pose.values["position"][:2]) - self.context.start_xy) @ left)
        desired = self.context.start_yaw - float(np.clip(math.atan2(offset, LINE_LOOKAHEAD_M), -MAX_STEER_RAD,
                                                         MAX_STEER_RAD))
        heading_error = math.remainder(pose.values["yaw"] - desired, math.tau)
        turn = float(np.clip(-self.params.heading_gain * heading_error, -MAX_TURN_RAD, MAX_TURN_RAD))
        self.trot.command(stroke_v, turn)
        feet = self._levelled(self.trot.update(t), pose)
        perception = self._perceive(t, readings, pose, decisions) if self.vision else []
        targets = {}
        for leg in self.robot.legs:
            targets.update(zip(leg.joints, reachable_ik(leg, feet[leg.name])))
        self.joint_angles = targets
        x, y = pose.values["position"][:2]
        forward, _ = self._heading_axes()
        progress = float((np.array([x, y]) - self.context.start_xy) @ forward)
        goal = float((np.array(self.context.goal_xy) - self.context.start_xy) @ forward)
        state = {"cycle": round(self.trot.cycles(t), 4), "velocity_command_mps": command,
                 "trunk_velocity_mps": along, "stroke_velocity_mps": stroke_v, "progress_m": progress,
                 "heading_error_rad": heading_error, "legs": self.trot.status(t)}
        if self.vision:
            state["foothold_classes"] = dict(self.vision.current)
        return Command(joint_positions=targets, decisions=decisions, state=state, finished=progress >= goal,
                       perception=perception)

    def _levelled(self, feet, pose):
        """Foot targets with the trunk-levelling offsets: the paper's trot runs in the RCF of its
        ref. [2], whose attitude control this paper does not give; here a kinematic stand-in, each
        foot moved along the base z by the height error that roll and pitch give it (roll > 0
        lifts the left side, pitch > 0 lowers the nose)."""
        roll, pitch = pose.values["roll"], pose.values["pitch"]
        gain = self.params.attitude_gain
        result = {}
        for leg in self.robot.legs:
            x, y = leg.neutral_foot_xyz[:2]
            result[leg.name] = feet[leg.name] + np.array([0.0, 0.0, gain * (y * math.sin(roll) - x * math.sin(pitch))])
        return result

    def _perceive(self, t, readings, pose, decisions):
        """Update the map from a new camera frame and decide the footholds that are due."""
        camera = first_of_kind(readings, "camera")
        if camera is None:
            raise RuntimeError("hyq with vision needs a camera sensor (or set controller.params.vision: false)")
        recorded = []
        terrain = self.vision.update_map(camera, pose, self.joint_angles)
        if terrain is not None:
            recorded.append(terrain)
        yaw = pose.values["yaw"]
        vx, vy = self.velocity_avg
        velocity_hf = (math.cos(yaw) * vx + math.sin(yaw) * vy, -math.sin(yaw) * vx + math.cos(yaw) * vy)
        joints = first_of_kind(readings, "joint_state")
        for leg in self.robot.legs:
            decision, grid = self.vision.decide(t, leg, self.trot, pose, velocity_hf, self.params.max_step_height_m,
                                                joints)
            if decision is not None:
                decisions.append(decision)
                recorded.append(grid)
        self.vision.hold_landings(t, self.trot, pose)
        return recorded
