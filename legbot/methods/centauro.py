"""The ``centauro`` controller: LiDAR segmentation and primitive planning on a wheeled-legged
robot (the centauro paper, sec. 2).

The mission: stand and scan (the paper's scanning phase), segment the merged cloud (Open3D,
legbot.perception.segmentation), take the nearest obstacle on the way to the goal, plan its
crossing with the finite-state planner (legbot.methods.centauro_plan), execute the primitives
quasi-statically (legbot.locomotion.wheeled_motion) and scan again; with no obstacle ahead,
drive to the goal (stopping to plan when an obstacle comes within ``plan_distance_m``). The
map is a window of the last scans (legbot.perception.cloud_map: the paper resets it after each
crossing; a window forgets by itself and keeps the views taken on the way, crossings included);
the drive-around's grid and target are legbot.planning.detour's.
An obstacle is planned only once the LiDAR saw where it ends, near and far
(legbot.perception.edge_evidence; a partial view makes a box thin): until then the robot
looks again, moving back along its own path (near edge unseen, e.g. below the beams when it
stands close) or on towards the obstacle (far edge or top unseen); an obstacle taller than the
robot can step on is driven around without waiting (its far edge may never be seen); each check
is a decision {"kind": "view", "obstacle", "near_edge_seen", "far_edge_seen", "top_seen"}.
Heights are measured from the ground the wheels stand on (the segmentation's support height,
from the stance and the body pose). Every plan is a decision {"kind":
"plan", "primitives", "obstacle", "planning_ms"}; the box estimate it used goes to
/perception/obstacle_estimates (box form, scored by `legbot analyze` as ``estimation``); sensor
``centauro_segmented`` (frame ``world``) carries the segmented cloud (.../points), the planes
and obstacle boxes (.../scene) and the inflated occupancy grid (.../grid) of every plan.
The support margin of the centre of mass is in the state of every control step.
"""

import collections
import dataclasses
import math
import time

import numpy as np

from legbot.config import MAX_DURATION_S, PERIOD_LIMIT_DOC, field
from legbot.errors import UserError
from legbot.locomotion import wheeled_motion as motion
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.methods.centauro_plan import Geometry, PlannerParams, check_disabled, plan_crossing
from legbot.perception.cloud_map import CloudMap
from legbot.perception.edge_evidence import edge_coverage, refine_box
from legbot.perception.segmentation_params import SegmentationParams
from legbot.planning import detour as around
from legbot.planning.occupancy import astar, thin_path
from legbot.readings import GridMap, Reading, first_of_kind
from legbot.sensors.frames import rotation_matrix


@dataclasses.dataclass(frozen=True)
class CentauroParams:
    """Parameters of the centauro controller."""

    lidar: str = field("lidar", doc="name of the LiDAR sensor (default: the first LiDAR)")
    pose: str = field("pose", doc="name of the body_pose sensor, standing in for the paper's SLAM (default: "
                      "the first body_pose sensor)")
    disabled_primitives: tuple[str, ...] = field((), doc="primitives the planner may not use, e.g. [StepOver]")
    scan_s: float = field(1.0, doc=f"standing scan before each plan, {PERIOD_LIMIT_DOC}", unit="s", gt=0,
                          max=MAX_DURATION_S)
    map_scans: int = field(30, doc="the latest scans kept in the merged map", min=1)
    map_keyframes: int = field(40, doc="older scans kept in the map, one per map_keyframe_m of the LiDAR's path "
                               "(the views on the way: a box near the robot was seen from farther back)", min=0)
    map_keyframe_m: float = field(0.1, doc="spacing of the map's keyframes along the LiDAR's path", unit="m", gt=0)
    scans_per_view: int = field(5, doc="scans kept from one sensor pose (a robot standing still sees the same "
                                "lines again; the map keeps the views taken on the way)", min=1)
    plan_distance_m: float = field(1.3, doc="stop and plan when an obstacle's nearest point is this close "
                                   "ahead of the body", unit="m", gt=0)
    watch_every_scans: int = field(3, doc="while driving, segment every n-th new scan to watch for obstacles", min=1)
    edge_bracket_m: float = field(0.06, doc="an obstacle is planned only when rays passed its top's height "
                                  "within this of its near and its far edge (legbot.perception.edge_evidence)",
                                  unit="m", gt=0)
    edge_coverage: float = field(0.5, doc="... along at least this fraction of each edge's length", gt=0, max=1)
    look_speed_mps: float = field(0.1, doc="speed of the moves that look again at an obstacle not fully "
                                  "observed (back when its near edge was not seen, on when its far edge was not)",
                                  unit="m/s", gt=0)
    look_back_m: float = field(1.5, doc="farthest a look moves back", unit="m", gt=0)
    look_min_distance_m: float = field(0.8, doc="a look moving on stops when the obstacle's nearest point is this "
                                       "close ahead of the body", unit="m", gt=0)
    max_looks: int = field(4, doc="looks at one obstacle before the run ends for want of a full view", min=0)
    corridor_half_width_m: float = field(0.7, doc="obstacles within this of the line to the goal are on "
                                         "the way", unit="m", gt=0)
    drive_speed_mps: float = field(0.25, doc="driving speed", unit="m/s", gt=0)
    roll_speed_mps: float = field(0.12, doc="speed of a wheel rolling under a standing body (Reshape)",
                                  unit="m/s", gt=0)
    # a 1e-300 m cell or a 1e23 m margin: "Maximum allowed dimension exceeded" at the first detour
    grid_cell_m: float = field(0.08, doc="occupancy grid cell, 1 cm to 1 m", unit="m", min=0.01, max=1.0)
    inflation_margin_m: float = field(0.12, doc="occupancy inflation beyond the wheel footprint, at most 1 m",
                                      unit="m", min=0, max=1.0)
    planner: PlannerParams = field(doc="thresholds of the primitive planner", factory=PlannerParams)
    segmentation: SegmentationParams = field(doc="the Open3D segmentation pipeline", factory=SegmentationParams)


TRAIL_SPACING_M, TRAIL_POINTS = 0.05, 60  # the body's path, kept for looks that move back along it
SEGMENTED_CHANNEL = "centauro_segmented"  # the sensor name of the segmented cloud it records
LOOK_WAYPOINT_M = 0.2  # a look moving back follows that path through points this far apart


@CONTROLLERS.register("centauro")
class Centauro(Controller):
    """Perception-driven primitive planning: Drive, StepOver, StepOn, StepDown, Reshape, DriveAround."""

    Params = CentauroParams
    required_sensors = ("lidar", "body_pose")
    read_sensors = ("lidar", "body_pose")

    @classmethod
    def derived_channels(cls, params, robot):
        """The segmented cloud."""
        return (SEGMENTED_CHANNEL,)

    @classmethod
    def check(cls, scenario, robot):
        """Also: ``params.pose`` and ``params.lidar`` do not name a sensor of another type (a
        name no sensor has reads the first sensor of the type)."""
        problems = super().check(scenario, robot)
        for key, kind in (("pose", "body_pose"), ("lidar", "lidar")):
            name = getattr(scenario.controller.params, key)
            other = next((s.type for s in scenario.sensors if s.name == name and s.type != kind), None)
            if other is not None:
                problems.append(f"{scenario.source}: controller.params.{key}: expected the name of a {kind} sensor, "
                                f"found {name!r}, a {other} sensor")
        return problems

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        if len(robot.wheel_joints) != 4:
            raise UserError(f"controller centauro: robot {robot.name!r} needs four wheeled legs (kind: wheeled)")
        from legbot.perception import segmentation  # Open3D loads only for this controller
        self.segment = segmentation.segment
        self.disabled = check_disabled(params.disabled_primitives, "controller.params.disabled_primitives")
        self.stance = motion.Stance(robot)
        self.geometry = Geometry(robot)
        self.geometry.precompute(params.planner)
        _check_heights(self.geometry, params.planner)
        self.map = CloudMap(params.map_scans, params.scans_per_view, params.map_keyframes, params.map_keyframe_m)
        self.dt = context.control_dt
        self.heading = math.atan2(context.goal_xy[1] - context.start_xy[1], context.goal_xy[0] - context.start_xy[0])
        self.pose_xyyaw = (*context.start_xy, context.start_yaw)
        self.body_position, self.body_rotation = None, None  # world position and rotation of the pose's frame
        self.trail = collections.deque([tuple(context.start_xy)], maxlen=TRAIL_POINTS)  # body x-y, newest last
        self.new_scan = False
        self.scans_seen = 0
        self.mission = None
        self.finished = False
        self.phase = "scan"
        self.outbox, self.perception, self.estimates = [], [], []
        self.segmentation = None
        self.detour = None
        self.grid = None
        self.crossing = None

    def step(self, t, readings):
        """Advance the mission by one control step."""
        pose = readings.get(self.params.pose) or first_of_kind(readings, "body_pose")
        if pose is None or pose.kind != "body_pose":
            raise UserError(f"controller.params.pose: no body_pose sensor named {self.params.pose!r}")
        self.pose_xyyaw = (pose.values["position"][0], pose.values["position"][1], pose.values["yaw"])
        self.body_position = np.asarray(pose.values["position"], float)
        self.body_rotation = rotation_matrix(pose.values["orientation"])
        if math.dist(self.trail[-1], self.pose_xyyaw[:2]) >= TRAIL_SPACING_M:
            self.trail.append(self.pose_xyyaw[:2])
        lidar = readings.get(self.params.lidar) or first_of_kind(readings, "lidar")
        if lidar is None or lidar.kind != "lidar":
            raise UserError(f"controller.params.lidar: no lidar sensor named {self.params.lidar!r}")
        if self.map.add(lidar):
            self.scans_seen += 1
            self.new_scan = self.new_scan or self.scans_seen % self.params.watch_every_scans == 0
        self.t = t
        if self.mission is None:
            self.mission = self._mission()
        if not self.finished:
            try:
                next(self.mission)
            except StopIteration:
                self.finished = True
            except motion.PlanError as exc:
                raise UserError(f"controller centauro: the plan cannot be executed: {exc}") from None
        try:
            joints = self.stance.joint_targets()
        except motion.PlanError as exc:
            raise UserError(f"controller centauro: the plan cannot be executed: {exc}") from None
        decisions, perception, estimates = self.outbox, self.perception, self.estimates
        self.outbox, self.perception, self.estimates = [], [], []
        state = {"phase": self.phase, "support_margin_m": round(self.stance.margin(), 4),
                 "grounded": sorted(self.stance.grounded),
                 "feet_body": {n: [round(float(v), 4) for v in f] for n, f in self.stance.feet.items()}}
        return Command(joint_positions=joints, decisions=decisions, state=state, finished=self.finished,
                       perception=perception, estimates=estimates,
                       wheel_velocities=self.stance.wheel_velocities())

    # --- the mission -------------------------------------------------------------------

    def _pose(self):
        return self.pose_xyyaw

    def _mission(self):
        """Scan, plan and cross obstacle after obstacle, then drive to the goal."""
        goal = self.context.goal_xy
        looks = 0
        while True:
            yield from self._scan()
            box = self._obstacle_ahead()
            if box is None or self._distance_ahead(box) > self.params.plan_distance_m:
                self.phase = "drive"
                looks = 0
                arrived = yield from self._drive_watching(goal)
                if arrived:
                    return
                continue
            unseen = self._unseen_edge(box, log=True)
            if unseen is not None:
                if looks >= self.params.max_looks:
                    raise UserError(f"controller centauro: the {unseen} of the obstacle at "
                                    f"({box.center_xy[0]:.2f}, {box.center_xy[1]:.2f}) was not seen after {looks} looks (controller.params."
                                    f"max_looks); no plan is made for a box of unknown depth or height")
                looks += 1
                yield from self._look(-1.0 if unseen == "near edge" else 1.0)
                continue
            looks = 0
            yield from self._cross(box)

    def _scan(self):
        self.phase = "scan"
        for name in self.stance.legs:
            self.stance.speeds[name] = 0.0
        for _ in range(int(round(self.params.scan_s / self.dt))):
            yield

    def _segment(self):
        x, y, yaw = self.pose_xyyaw
        self.segmentation = self.segment(self.map.points(), (x, y), yaw, self._support_z(), self.params.segmentation)
        self.new_scan = False
        return self.segmentation

    def _support_z(self):
        """World height (m) of the ground the robot stands on: the mean z of its grounded wheels'
        contact points (the stance's, in the body frame) placed with the body pose."""
        feet = np.array([self.stance.feet[name] for name in sorted(self.stance.grounded)])
        return float(np.mean(self.body_position[2] + feet @ self.body_rotation[2]))

    def _obstacle_ahead(self):
        """The nearest segmented box on the way to the goal (within the corridor, before the goal),
        its depth re-measured from the rays (legbot.perception.edge_evidence.refine_box)."""
        x, y, _ = self.pose_xyyaw
        goal = np.asarray(self.context.goal_xy)
        here = np.array([x, y])
        to_goal = goal - here
        length = float(np.linalg.norm(to_goal))
        if length < 1e-6:
            return None
        direction = to_goal / length
        for box in self._segment().boxes:
            if box.height_m < self.params.planner.drive_max_height_m:
                continue  # drivable: the Drive primitive goes on over it
            corners = box.corners()
            along = (corners - here) @ direction
            across = (corners - here) @ [-direction[1], direction[0]]
            if along.max() > 0 and along.min() < length and across.min() < self.params.corridor_half_width_m \
                    and across.max() > -self.params.corridor_half_width_m:
                return refine_box(box, self.map.points(), self.map.ray_origins())
        return None

    def _unseen_edge(self, box, log=False):
        """"near edge" or "far edge" when rays have not bracketed that edge of ``box`` (its depth
        is then unknown: a partial view makes a box thin), "top" when its top was not seen (its
        height is a lower bound), else None; ``log``: a "view" decision.
        A box taller than the robot can step on is driven around whatever its depth (the paper's
        FSM; the detour comes from the occupancy grid): its edges are not waited for (a tall
        obstacle's far edge and top may never be seen)."""
        near, far = edge_coverage(box, self.map.points(), self.map.ray_origins(), self.params.edge_bracket_m)
        if log:
            self.outbox.append({"kind": "view", "obstacle": box.to_values(), "near_edge_seen": round(near, 3),
                                "far_edge_seen": round(far, 3), "top_seen": box.top_seen})
        if box.height_m > self.params.planner.max_step_height_m:
            return None
        if near < self.params.edge_coverage:
            return "near edge"
        if far < self.params.edge_coverage:
            return "far edge"
        return None if box.top_seen else "top"

    def _look(self, sign):
        """Look again at the obstacle ahead, merging scans on the way at look speed: back
        (``sign`` -1, its near edge unseen: along the body's own path, which the LiDAR ahead
        does not see but the robot has just driven through) until the obstacle is
        plan_distance_m ahead or look_back_m is covered; on (+1, its far edge or its top unseen:
        along the heading) until they are seen or it is look_min_distance_m ahead."""
        self.phase = "look"
        x, y, _ = self.pose_xyyaw
        if sign < 0:
            waypoints = around.path_back(self.trail, (x, y), self.params.look_back_m, LOOK_WAYPOINT_M)
        else:
            waypoints = [(x + self.params.plan_distance_m * math.cos(self.heading),
                          y + self.params.plan_distance_m * math.sin(self.heading))]
        for waypoint in waypoints:
            for _ in motion.drive_to(self.stance, self._pose, waypoint, self.heading, self.dt,
                                     self.params.look_speed_mps, tolerance_m=0.04):
                if self.new_scan:
                    box = self._obstacle_ahead()
                    if box is None:
                        return
                    distance = self._distance_ahead(box)
                    if sign < 0 and distance >= self.params.plan_distance_m:
                        return
                    if sign > 0 and (distance <= self.params.look_min_distance_m or self._unseen_edge(box) is None):
                        return
                yield

    def _distance_ahead(self, box):
        x, y, yaw = self.pose_xyyaw
        along = (box.corners() - [x, y]) @ [math.cos(yaw), math.sin(yaw)]
        return float(along.min())

    def _drive_watching(self, goal):
        """Drive to the goal; returns True on arrival, False when an obstacle comes within
        plan_distance_m (the body stops first)."""
        drive = motion.drive_to(self.stance, self._pose, goal, self.heading, self.dt, self.params.drive_speed_mps,
                                tolerance_m=min(0.05, self.context.goal_tolerance_m / 2))
        for _ in drive:
            if self.new_scan:
                box = self._obstacle_ahead()
                if box is not None and self._distance_ahead(box) <= self.params.plan_distance_m:
                    return False
            yield
        return True

    def _cross(self, box):
        """Plan the crossing of ``box``, log it, and execute its actions."""
        started = time.perf_counter()
        self.detour = self.grid = None
        self.crossing = box
        plan = plan_crossing(box, self.geometry, self.params.planner, self.disabled, self._around_possible,
                             dict(self.stance.last_q))
        planning_ms = (time.perf_counter() - started) * 1e3
        grid = self._occupancy_grid() if self.grid is None else self.grid  # logged at every plan, also when no detour was asked
        self.outbox.append({"kind": "plan", "primitives": plan.primitives, "obstacle": box.to_values(),
                            "planning_ms": planning_ms})
        self.outbox.append({"kind": "plan_reason", "reason": plan.reason})
        self.estimates.append(box.to_estimate(self.t, self.params.lidar))
        seg = self.segmentation
        if seg.boxes:  # draw the box as planned: the segmented one re-measured from the rays
            k = min(range(len(seg.boxes)), key=lambda i: math.dist(seg.boxes[i].center_xy, box.center_xy))
            seg = dataclasses.replace(seg, boxes=seg.boxes[:k] + (box,) + seg.boxes[k + 1:])
        self.perception.append(Reading(SEGMENTED_CHANNEL, "segmented_cloud", self.t,
                                       {"ground_z": seg.ground_z, "n_points": int(len(seg.points)),
                                        "labels": np.bincount(seg.labels + 2).tolist(), "gaps_m": list(seg.gaps_m),
                                        "planes_z": [p.z for p in seg.planes], "n_boxes": len(seg.boxes)},
                                       points=seg.points.astype(np.float32), frame_id="world",
                                       boxes=seg.scene_boxes(), grid=_inflated_map(grid, seg.ground_z)))
        self.phase = "cross"
        for action in plan.actions:
            if action.primitive:
                self.outbox.append({"kind": "primitive", "primitive": action.primitive, "leg": action.leg or None})
            yield from self._execute(action, box)
        if plan.primitives == ["Drive"]:
            yield from self._drive_over(box)
        if any(action.kind == "step" for action in plan.actions):  # a look never backs over a stepped obstacle
            self.trail = collections.deque([self.pose_xyyaw[:2]], maxlen=TRAIL_POINTS)

    def _frame(self, box):
        yaw = math.radians(box.yaw_deg)
        return np.asarray(box.center_xy), np.array([math.cos(yaw), math.sin(yaw)]), yaw

    def _execute(self, action, box):
        """Run one planned action."""
        stance, dt = self.stance, self.dt
        if action.kind == "stance":
            yield from motion.roll_feet(stance, action.feet, dt, self.params.roll_speed_mps)
        elif action.kind == "height":
            yield from motion.body_height(stance, action.u, dt)
        elif action.kind == "reshape":
            yield from motion.roll_feet(stance, {action.leg: action.target}, dt, self.params.roll_speed_mps)
        elif action.kind == "drive":
            centre, axis, yaw = self._frame(box)
            body_u = action.u - float(np.mean([stance.feet[n][0] for n in action.legs]))
            across = np.array([-axis[1], axis[0]])
            target = centre + body_u * axis + 0.0 * across
            yield from motion.drive_to(stance, self._pose, tuple(target), yaw, dt, self.params.drive_speed_mps * 0.6)
        elif action.kind == "step":
            yield from motion.swing_foot(stance, action.leg, action.path, dt, self.params.planner.min_support_margin_m,
                                         self.params.planner.min_swing_margin_m)
        elif action.kind == "around":
            yield from self._drive_around(box)

    def _drive_around(self, box):
        """Follow the A* detour, planned again at every watched scan on the grid of all the
        obstacle cells seen since it started (a cell once seen stays occupied when the crop
        ahead has moved past it), to the point beyond the box and every later view of it (a
        segmented box overlapping it): the side of an obstacle whose far part the first view
        missed (a tall column seen face-on) shows on the way."""
        seen, views, path = [self.segmentation.obstacle_cells], [box], self.detour[1:]
        while path:
            for _ in motion.drive_to(self.stance, self._pose, path[0], self.heading, self.dt,
                                     self.params.drive_speed_mps, tolerance_m=0.03 if len(path) == 1 else 0.08):
                if self.new_scan:
                    seg = self._segment()
                    seen.append(seg.obstacle_cells)
                    views += [b for b in seg.boxes if b.contains(box.center_xy) or box.contains(b.center_xy)]
                    grid = self._occupancy_grid(np.concatenate(seen))
                    new = astar(grid, self.pose_xyyaw[:2], self._beyond(grid, *views))
                    if new is not None and len(new) > 1:
                        path = thin_path(new, around.WAYPOINT_M)[1:]
                        break
                yield
            else:
                path = path[1:]

    def _drive_over(self, box):
        """Drive straight on past a drivable obstacle."""
        x, y, _ = self.pose_xyyaw
        beyond = self._distance_ahead(box) + box.depth_m + 0.8
        target = (x + beyond * math.cos(self.heading), y + beyond * math.sin(self.heading))
        yield from motion.drive_to(self.stance, self._pose, target, self.heading, self.dt, self.params.drive_speed_mps,
                                   tolerance_m=0.05)

    def _around_possible(self):
        """Whether A* finds a detour past the obstacle being crossed on the inflated grid, to the
        point on the way to the goal just beyond it (or the goal, if nearer); caches the path.
        The mission then scans again: obstacles farther on are planned when they are seen."""
        x, y, _ = self.pose_xyyaw
        self.grid = self._occupancy_grid()
        path = astar(self.grid, (x, y), self._beyond(self.grid, self.crossing))
        if path is None:
            return False
        self.detour = thin_path(path, around.WAYPOINT_M)
        return True

    def _beyond(self, grid, *boxes):
        """The detour's target past ``boxes`` (views of one obstacle): legbot.planning.detour.target_beyond."""
        return around.target_beyond(grid, self.pose_xyyaw[:2], self.context.goal_xy, boxes, self._half_sizes()[0],
                                    self.params.inflation_margin_m)

    def _occupancy_grid(self, cells=None):
        """The occupancy grid of obstacle ``cells`` (N, 3; default the segmented ones) around
        robot and goal, inflated by the wheel footprint plus the margin."""
        cells = self.segmentation.obstacle_cells if cells is None else cells
        return around.detour_grid(cells, self.pose_xyyaw[:2], self.context.goal_xy, self.params.grid_cell_m,
                                  self._half_sizes(), self.params.inflation_margin_m)

    def _half_sizes(self):
        """Half length and width (m) of the home stance's wheel footprint."""
        return around.half_sizes(self.geometry.home, self.geometry.radius, self.params.planner.wheel_width_m / 2)


def _check_heights(geometry, planner):
    """UserError for a pelvis height of ``planner.body_heights_m`` at which a leg pair reaches no
    ground point at the stepping wheel y (its plans' swings were NaN paths that never stepped)."""
    for i, height in enumerate(planner.body_heights_m):
        if any(math.isnan(geometry.reach_x(name, planner.step_half_track_m, -height)[0])
               for name in (geometry.front[0], geometry.rear[0])):
            raise UserError(f"controller.params.planner.body_heights_m.{i}: expected a pelvis height at which the "
                            f"legs reach the ground at step_half_track_m {planner.step_half_track_m:g} m, "
                            f"found {height:g} m")


def _inflated_map(grid, z):
    """The occupancy grid as a GridMap at height ``z``: 1 occupied, 0.5 inflated only, 0 free."""
    cells = np.where(grid.occupied, 1.0, np.where(grid.inflated, 0.5, 0.0)).astype(np.float32)
    return GridMap(cells, grid.cell_m, (grid.origin[0], grid.origin[1], z))
