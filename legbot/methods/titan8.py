"""The ``titan8`` controller: TITAN-VIII behaviour selection from a camera and ultrasonic
sensors (the TITAN-VIII paper, sec. 3-6).

At the end of every unit cycle of the intermittent crawl the controller looks at its
sensors: the ultrasonic rangers decide *when* to act (an echo nearer than the action
distance; sec. 2: accurate range, poor azimuth), the camera decides *how* (obstacle width W,
height H, depth Zo from one image, eqs 1-14), and the rule of sec. 5 picks A1 (one default
cycle), A2 (stride), A3 (climb over) or A4 (detour). The action is planned for the measured
obstacle and executed to its end before the next look. It walks open loop along its start
heading and stops once its plan has covered the distance to the goal.
"""

import dataclasses
import math

import numpy as np

from legbot.config import field
from legbot.errors import UserError
from legbot.locomotion.action_fit import fitted_params
from legbot.locomotion.actions import ActionParams, ActionPlanner, ObstacleBox, PlanError
from legbot.locomotion.crawl_executor import CrawlExecutor
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.methods.titan8_selection import DEFAULT, SelectionThresholds, select_action
from legbot.perception.obstacle_image import measure_obstacle
from legbot.perception.pinhole import CameraModel
from legbot.readings import Reading


@dataclasses.dataclass(frozen=True)
class Titan8Params:
    """Parameters of the titan8 controller."""

    thresholds: SelectionThresholds = field(doc="the selection rule's thresholds (sec. 5)",
                                            factory=SelectionThresholds)
    camera: str = field("camera", doc="name of the camera sensor that sizes obstacles")
    camera_link: str = field("camera_link", doc="robot link the camera sits on, at the link origin (its "
                                                "offset on the body places measured obstacles in the plan)")
    spanning_width_m: float = field(2.0, doc="width given to an obstacle wider than the camera's view "
                                             "(it runs out of both image sides): it spans the path",
                                     unit="m", gt=0)
    assumed_depth_m: float = field(0.4, doc="obstacle depth used when the image cannot show it (only the "
                                            "front face visible): how far a detour walks past the front face",
                                   unit="m", gt=0)


@dataclasses.dataclass(frozen=True)
class Sighting:
    """An obstacle the camera sized: its box in the plan frame and the measured sizes (m)."""

    box: ObstacleBox
    width_m: float
    height_m: float
    depth_m: float | None
    n_surfaces: int
    spans_view: bool
    camera_distance_m: float

    def to_values(self):
        """The sizes for the decision log (W, H, Zo, L from the camera)."""
        return {"width_m": self.width_m, "height_m": self.height_m, "depth_m": self.depth_m,
                "n_surfaces": self.n_surfaces, "spans_view": self.spans_view,
                "camera_distance_m": self.camera_distance_m,
                "box_plan_m": [self.box.x_near, self.box.x_far, self.box.y_min, self.box.y_max]}


def obstacle_sizes(seen, camera, spanning_width_m):
    """(W, H, Zo) in m that the rule and the planners use from one ObstacleMeasurement, or
    None when the frame cannot size an obstacle.

    H: measured, or for an obstacle that runs out of the top of the image the camera's own
    height (a lower bound). W: measured, or ``spanning_width_m`` when the obstacle fills the
    view. Zo: measured, its lower bound, or None (only the front face visible).
    """
    if not seen.found or seen.distance_m is None:
        return None
    height = camera.height_m if seen.height_m is None and "top" in seen.cut else seen.height_m
    width = spanning_width_m if seen.spans_view else seen.width_m
    if height is None or width is None:
        return None
    return width, height, seen.depth_m if seen.depth_m is not None else seen.depth_min_m


def _nearest_echo(readings):
    """The shortest ultrasonic range (m) with an echo, or None."""
    ranges = [r.values["distance"] for r in readings.values() if r.kind == "ultrasonic" and r.values["hit"]]
    return min(ranges) if ranges else None


def _lateral_offset(measurement, camera):
    """Obstacle centre to the left of the optical axis (m), from its outline's columns."""
    columns = [x for x, _ in measurement.corners]
    centre_px = (min(columns) + max(columns)) / 2.0
    return -(centre_px - camera.cx) / camera.fx * measurement.distance_m


def camera_estimate(measurement, camera, frame):
    """The /perception/obstacle_estimates entry of a camera measurement: W, H, Zo and L
    (eqs 1-14, null where unmeasured) seen from the camera's world position along its heading."""
    x, y, z, w = frame.values["orientation"]
    heading = math.atan2(2 * (x * y + z * w), 1 - 2 * (y * y + z * z))  # world yaw of the optical axis
    lateral = None
    if measurement.corners and measurement.distance_m is not None and not measurement.spans_view:
        lateral = _lateral_offset(measurement, camera)
    return {"t": frame.t, "source": frame.sensor, "origin": list(frame.values["position"]), "heading": heading,
            "lateral_m": lateral, "width_m": measurement.width_m, "height_m": measurement.height_m,
            "depth_m": measurement.depth_m, "distance_m": measurement.distance_m}


def obstacle_channel(camera):
    """The sensor name of the obstacle measurement derived from camera sensor ``camera``."""
    return f"{camera}_obstacle"


@CONTROLLERS.register("titan8")
class Titan8(Controller):
    """Behaviour selection from camera + ultrasonic: A1 default, A2 stride, A3 climb, A4 detour."""

    Params = Titan8Params
    required_sensors = ("camera", "ultrasonic")
    read_sensors = ("camera", "ultrasonic")

    @classmethod
    def derived_channels(cls, params, robot):
        """The camera's obstacle measurement."""
        return (obstacle_channel(params.camera),)

    @classmethod
    def check(cls, scenario, robot):
        """Also: ``params.camera`` names a camera sensor of the scenario."""
        problems = super().check(scenario, robot)
        name = scenario.controller.params.camera
        if not any(s.name == name and s.type == "camera" for s in scenario.sensors):
            cameras = [s.name for s in scenario.sensors if s.type == "camera"]
            problems.append(f"{scenario.source}: controller.params.camera: expected the name of a camera sensor "
                            f"({', '.join(cameras) or 'there is none'}), found {name!r}")
        return problems

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        if [leg.name for leg in robot.legs] != ["LF", "RF", "LH", "RH"]:
            raise UserError(f"controller titan8: robot {robot.name!r} must have the legs LF, RF, LH, RH "
                            f"(TITAN-VIII legs 1-4) for the intermittent crawl")
        try:
            self.camera_offset = robot.mount_offset(params.camera_link)
        except KeyError as exc:
            raise UserError(f"controller.params.camera_link: {exc.args[0]}") from None
        self.executor = None
        self.planner = None
        self.sighting = None
        self.last_frame_t = None
        self.goal_along = math.dist(context.start_xy, context.goal_xy)
        self.done = False

    def step(self, t, readings):
        """Perceive every new camera frame; at each cycle's end choose and queue the next action."""
        if self.executor is None:
            self.executor = CrawlExecutor(self.robot, start_t=t)
            self.planner = ActionPlanner(self.executor, fitted_params(self.executor, ActionParams()))
        perception, estimates = self._perceive(readings)
        decisions = []
        if self.executor.idle and not self.done:
            decisions.append(self._decide(readings))
        joints = self.executor.joint_targets(t)
        return Command(joint_positions=joints, decisions=decisions, state=self.executor.status().as_dict(),
                       finished=self.done and self.executor.idle, perception=perception, estimates=estimates)

    def _perceive(self, readings):
        """Measure the obstacle in a camera frame not seen before (sec. 3: grey, binary,
        surfaces, eqs 1-14) and remember it, placed in the plan frame, when it could be sized;
        the measurement and its binary image are returned as a derived reading for the log,
        with the measured W, H, Zo and L as an obstacle estimate when an obstacle was found."""
        frame = readings.get(self.params.camera)
        if frame is None or frame.kind != "camera":
            raise UserError(f"controller.params.camera: no camera sensor named {self.params.camera!r}")
        if frame.t == self.last_frame_t:
            return [], []
        self.last_frame_t = frame.t
        camera = CameraModel.from_reading_values(frame.values)
        measurement = measure_obstacle(frame.image, camera, distance_m=None)
        sighting = self._sighting(measurement, camera)
        if sighting is not None:
            self.sighting = sighting
        binary = np.repeat(measurement.binary[:, :, None], 3, axis=2)
        estimates = [camera_estimate(measurement, camera, frame)] if measurement.found else []
        reading = Reading(sensor=obstacle_channel(self.params.camera), kind="obstacle_measurement", t=frame.t,
                          values=measurement.to_values(), image=binary, frame_id=frame.sensor)
        return [reading], estimates

    def _sighting(self, seen, camera):
        """The sized obstacle of a measurement placed in the plan frame, or None."""
        sizes = obstacle_sizes(seen, camera, self.params.spanning_width_m)
        if sizes is None:
            return None
        width, height, depth = sizes
        body = np.asarray(self.executor.status().body_plan_xyz)
        camera_xy = body[:2] + np.asarray(self.camera_offset[:2])
        lateral = 0.0 if seen.spans_view else _lateral_offset(seen, camera)
        box = ObstacleBox.from_measurement(seen.distance_m, width, height,
                                           depth if depth is not None else self.params.assumed_depth_m,
                                           tuple(camera_xy), lateral)
        return Sighting(box=box, width_m=width, height_m=height, depth_m=depth, n_surfaces=seen.n_surfaces,
                        spans_view=seen.spans_view, camera_distance_m=seen.distance_m)

    def _decide(self, readings):
        """Choose the next action by the rule of sec. 5 and queue its cycles; returns the decision.

        The rangers decide when: an echo nearer than the action distance. The camera decides
        how: the last obstacle it sized that still lies ahead of the robot's plan.
        """
        body = np.asarray(self.executor.planning_state.body_xyz())
        if body[0] >= self.goal_along - 0.5 * self.planner.params.default.dx_m:
            self.done = True
            return {"kind": "finished", "plan_x_m": float(body[0]), "goal_along_m": self.goal_along}
        echo = _nearest_echo(readings)
        ahead = self.sighting if self.sighting is not None and self.sighting.box.x_far > body[0] else None
        action = DEFAULT
        if ahead is not None:
            action = select_action(echo, ahead.height_m, ahead.depth_m, self.params.thresholds)
        decision = {"kind": "action", "action": action, "distance_m": echo,
                    **(ahead.to_values() if ahead else {})}
        if action == DEFAULT:
            cycles = self.planner.a1()
            decision["reason"] = ("no echo within the action distance" if echo is None or
                                  echo >= self.params.thresholds.act_distance_m else
                                  "echo, but no obstacle ahead sized by the camera: keep walking")
        else:
            cycles, decision["reason"] = self._plan(action, ahead.box)
            decision["action"] = cycles[0].action
            self.sighting = None  # acted on; the next action needs a new sighting
        self.executor.enqueue(cycles)
        decision["cycles"] = len(cycles)
        return decision

    def _plan(self, action, box):
        """The action's cycles for ``box``; an action the robot cannot do falls back to a detour."""
        planners = {"A2": self.planner.a2, "A3": self.planner.a3, "A4": self.planner.a4}
        try:
            return planners[action](box), f"rule of sec. 5 selected {action}"
        except PlanError as exc:
            if action == "A4":
                raise UserError(f"controller titan8: cannot detour around the measured obstacle: {exc}") from None
            return self.planner.a4(box), f"rule selected {action} but it cannot be done ({exc}): detour"
