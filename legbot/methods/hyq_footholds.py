"""The hyq controller's vision: terrain map, foothold prediction, heightmaps and corrections.

Per camera frame: the depth image becomes a world cloud (legbot.perception.depth_cloud), the
robot's own legs and trunk are cut out (self_filter) and Alg. 1 merges it into the map. Per
leg, once per swing at its lift-off (the start of the paper's prediction and reaction phases,
sec. VI-A): the foothold is predicted from the nominal touch-down point and the trunk's
moving-average velocity over the swing (sec. VI-C2), a 15 x 15 heightmap is cut around it in
the horizontal frame, the leg's classifier scores the 9 corrections (sec. V-B), and the
decision maker (sec. VI-D, ``_choose``) checks every cell on the map: the foot's landing square
(legbot.perception.foothold_check) and the leg's shin, put over the map by the leg's own
kinematics from the swing's descent through the stance to the next lift (``_shin_margin``). It
keeps the nominal foothold while that is safe, else takes the classifier's class if safe, else
the smallest safe move, and turns the class into the origin shift (dx, dy) of its cell and dz,
the chosen landing spot's height above the expected ground (sec. VI-A); a foot never steps back
on two steps running (its workspace). The decision is kept for the whole swing: the paper lets
it change until the apex, but here a late change (up to 20 cm) reached a foot that was still low
and drove it into a bar face; instead the chosen spot is held in the world while the foot swings
(``hold_landings``), so a trunk that does not move as predicted does not carry it off. The map also gives the highest terrain under the foot's path
from lift-off to the corrected foothold; the swing's apex is raised to clear it (the paper's
earlier vision trot raised the step height, its ref. [3]) and such a swing, or one with a
correction, is shaped: lift first, shift after (legbot.locomotion.elliptic_trot). Lengths in m, times in s.
"""

import math

import numpy as np

from legbot.learning.foothold_labels import preference
from legbot.learning.foothold_train import leg_sides
from legbot.locomotion.elliptic_trot import SHIFT_START
from legbot.perception.cloud_mapper import CloudMapper
from legbot.perception.depth_cloud import world_points
from legbot.perception.foothold_check import CHECK_SIDE_PX, safe_classes, shin_margin
from legbot.perception.foothold import FootholdClassifier, landing_height, CLASSES, CELL_M
from legbot.perception.heightmap import PIXEL_M, SIDE_PX, MapIndex
from legbot.perception.self_filter import keep_mask
from legbot.readings import GridMap, Reading
from legbot.robots import UnreachableError
from legbot.sensors.frames import rotation_matrix

DZ_DEADBAND_M = 0.03
SELF_RADIUS_M = 0.08  # shin/thigh radius + position tracking error (sec. VI-C3: up to 4 cm)
FOOT_CLEARANCE_M = 0.06  # foot radius 2 cm + position tracking error up to 4 cm (sec. VI-C3)
PATH_HALF_WIDTH_M = 0.04  # the corridor of the foot's path: foot radius + tracking error
PATH_BEYOND_M = 0.05  # ... continued past the predicted landing (the touchdowns we measured missed it by ~4 cm)
FOOT_RADIUS_M = 0.02
HOLD_MAX_M = 0.10  # largest change of a decided correction that holding the landing spot may make
SHIN_RADIUS_M = 0.02  # the shin link's collision cylinder (robots/make_hyq.py)
SHIN_CLEAR_M = 0.02  # the shin's underside stays this far above the map: tracking error and map noise
SHIN_SAMPLES = 18  # points along the shin, ~2 cm apart
# the foot poses whose shin is checked: (height above the landing spot m, share of the stroke
# the stance has carried the foot back): coming down over the spot, touch-down, mid-stance,
# lift-off and rising from it (a raised foot bends the knee, which tilts the shin down)
SHIN_POSES = ((0.09, 0.0), (0.06, 0.0), (0.03, 0.0), (0.0, 0.0), (0.0, 0.5), (0.0, 1.0), (0.03, 1.0), (0.06, 1.0),
              (0.09, 1.0))
SAME_MARGIN_M = 0.01  # shin margins this close are the same at the map's resolution
FACE_AHEAD_M = 0.07  # a face this close ahead of the lift-off point (foot radius + 5 cm) ...
RETREAT_M = 0.04  # ... makes the foot back off this far while it lifts
# the ground the foot expects: the map's lower-quartile height around the trunk (the map is in the
# world frame, the pose from motion capture), not the trunk's height minus its standing height,
# which read the ground 4-7 cm low while the trunk bounced after a collision and made the feet
# reach down for a step that was not there, pushing the trunk up further
GROUND_HALF_M = 0.6
OBSTACLE_M = 0.06  # terrain this far above the expected ground under the path shapes the swing (3 x the 2 cm noise)


def horizontal_frame(pose):
    """(base position (3,) m, yaw rad, rotation base -> horizontal frame (3, 3)) of a body_pose reading."""
    yaw = pose.values["yaw"]
    level = np.array([[math.cos(yaw), math.sin(yaw), 0.0], [-math.sin(yaw), math.cos(yaw), 0.0], [0, 0, 1.0]])
    return np.asarray(pose.values["position"], dtype=float), yaw, level @ rotation_matrix(pose.values["orientation"])


def yaw_quaternion(yaw):
    """(x, y, z, w) of a rotation by ``yaw`` (rad) about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


TERRAIN_MAP_CHANNEL = "terrain_map"  # the sensor name of the merged map it records now and then


def heightmap_channel(leg):
    """The sensor name of the heightmap recorded at each foothold decision of ``leg``."""
    return f"heightmap_{leg}"


def derived_channels(leg_names):
    """The sensor names of every Reading FootholdVision returns on a robot of ``leg_names``."""
    return (TERRAIN_MAP_CHANNEL, *(heightmap_channel(leg) for leg in leg_names))


class FootholdVision:
    """Map and per-leg foothold decisions for ``robot`` (a RobotCard)."""

    def __init__(self, robot, map_log_every=10):
        self.robot = robot
        self.mapper = CloudMapper()
        self.classifier = FootholdClassifier.load()
        missing = [leg for leg in robot.leg_names if leg not in self.classifier.weights]
        if missing:
            raise ValueError(f"the foothold weights have no classifier for leg(s) {', '.join(missing)}")
        self.last_frame_t = None
        self.map_version = 0
        self.index = None
        self.decided = {leg: None for leg in robot.leg_names}  # leg -> the step last decided
        self.current = {leg: 0 for leg in robot.leg_names}
        self.final = {}  # leg -> (step, class) of its latest decision
        self.last_back = {}  # leg -> whether its previous step ended with a backward correction
        self.held = {}  # leg -> (step, landing xy in world m, decided correction dx dy m)
        self.map_log_every = map_log_every
        self.left_side = {name: left for name, (_, left) in leg_sides(robot).items()}
        self.trunk_half = np.asarray(robot.base_box_m) / 2.0 if robot.base_box_m else np.zeros(3)

    def _segments(self, joint_angles):
        segments = []
        for leg in self.robot.legs:
            q = [joint_angles[j] for j in leg.joints]
            foot = leg.fk(q)
            knee = leg.knee_xyz(q) if hasattr(leg, "knee_xyz") else np.asarray(leg.hip_xyz)
            segments += [(np.asarray(leg.hip_xyz), knee), (knee, foot)]
        return segments

    def update_map(self, camera, pose, joint_angles):
        """Merge a new camera frame; returns a map Reading to record now and then, else None."""
        if camera is None or camera.t == self.last_frame_t:
            return None
        self.last_frame_t = camera.t
        base = np.asarray(pose.values["position"], dtype=float)
        rotation = rotation_matrix(pose.values["orientation"])
        cloud = world_points(camera)
        cloud_b = (cloud - base) @ rotation
        keep = keep_mask(cloud_b, self._segments(joint_angles), self.trunk_half, SELF_RADIUS_M)
        self.index = MapIndex(self.mapper.update(cloud[keep], base, rotation))
        self.map_version += 1
        if self.map_version % self.map_log_every == 1:
            return Reading(TERRAIN_MAP_CHANNEL, "terrain_map", camera.t, {"n_points": len(self.mapper.points)},
                           points=self.mapper.points.astype(np.float32), frame_id="world")
        return None

    def decide(self, t, leg, trot, pose, velocity_hf, max_apex_m, joints=None):
        """A foothold decision for ``leg`` if one is due now: (decision dict, heightmap Reading),
        after setting the trot's origin target and this swing's shape; else (None, None).
        ``max_apex_m``: the highest swing apex the leg may be given (its workspace); ``joints``:
        a joint_state reading (the encoders, sec. III-A), else the foot is taken where commanded."""
        swinging, progress = trot.phase(leg.name, t)
        state = trot.legs[leg.name]
        if not swinging or progress >= SHIFT_START or self.map_version == 0 or self.decided[leg.name] == state.step:
            return None, None
        self.decided[leg.name] = state.step
        base, yaw, to_hf = horizontal_frame(pose)
        neutral = np.asarray(leg.neutral_foot_xyz)
        remaining = (1.0 - progress) * trot.swing_s
        foothold = to_hf @ (neutral + trot.touchdown_offset(leg.name)) + np.array([*velocity_hf, 0.0]) * remaining  # sec. VI-C2
        ground = self.index.ground_z(base, GROUND_HALF_M, base[2] - self.robot.standing_height_m) - base[2]
        hm = self.index.heightmap(base, yaw, foothold[:2], default_z=ground) - ground  # relative to the expected ground
        proposed, probabilities = self.classifier.classify(leg.name, hm)
        wide = self.index.heightmap(base, yaw, foothold[:2], default_z=ground, side_px=CHECK_SIDE_PX) - ground
        edges = self.index.heightmap(base, yaw, foothold[:2], default_z=ground, side_px=CHECK_SIDE_PX,
                                     edges=True) - ground
        # sec. VI-A takes the chosen cell's mean height; over a cell that straddles an edge that is
        # a height where there is no ground (the foot then stands in the air), so the landing spot's
        # median instead; the map's noise is no step (2 cm depth noise)
        heights = [landing_height(hm, dx, dy) for _, (dx, dy) in CLASSES]
        heights = [z if abs(z) > DZ_DEADBAND_M else 0.0 for z in heights]
        shin = np.array([self._shin_margin(leg, trot, to_hf, CLASSES[c][1], heights[c], edges)
                         for c in range(len(CLASSES))])
        foot_safe = safe_classes(wide, PIXEL_M, self.index.seen(base, yaw, foothold[:2], side_px=CHECK_SIDE_PX))
        safe = foot_safe & (shin >= SHIN_CLEAR_M)
        label = self._choose(leg.name, state.step, proposed, safe, foot_safe, shin)
        dx, dy = CLASSES[label][1]
        dz = heights[label]
        if joints is not None:  # where the foot really is: a foot held by a face lags its command
            foot_b = leg.fk([joints.values["position"][j] for j in leg.joints])
        else:
            foot_b = neutral + trot.lift_off_offset(leg.name)
        lift_off = to_hf @ np.asarray(foot_b)
        landing = foothold + np.array([dx * CELL_M, dy * CELL_M, 0.0])
        along = (landing[:2] - lift_off[:2]) / max(1e-6, float(np.linalg.norm(landing[:2] - lift_off[:2])))
        beyond = np.array([*(landing[:2] + PATH_BEYOND_M * along), landing[2]])  # the foot may land further
        top, seen = self.index.path_top(base, yaw, lift_off, beyond, PATH_HALF_WIDTH_M, default_z=ground)
        top -= ground  # where the camera has not mapped the path (seen < 1) this is the default ground
        # a face just ahead of the lift-off point: the foot backs off while it lifts (the paper's
        # footholds keep away from faces; ours land within a few cm of one when a prediction misses)
        ahead = lift_off[:2] + FACE_AHEAD_M * along
        near_top, _ = self.index.path_top(base, yaw, lift_off, ahead, PATH_HALF_WIDTH_M, default_z=ground)
        support = lift_off[2] - FOOT_RADIUS_M - ground  # what the foot stands on, above the expected ground
        retreat = RETREAT_M if near_top - ground > support + OBSTACLE_M and landing[0] > lift_off[0] else 0.0
        start_z = float(state.start_origin[2]) if state.start_origin is not None else 0.0
        # the apex (above the higher end of the swing) clears the highest terrain under the path
        apex = min(max_apex_m, max(trot.step_height_m, top + FOOT_CLEARANCE_M - max(start_z, dz)))
        shaped = top > OBSTACLE_M or label != 0 or abs(dz - start_z) > DZ_DEADBAND_M
        trot.correct(leg.name, (dx * CELL_M, dy * CELL_M, dz), apex_m=apex, shaped=shaped, retreat_m=retreat)
        c, s = math.cos(yaw), math.sin(yaw)
        landing_w = base[:2] + [c * landing[0] - s * landing[1], s * landing[0] + c * landing[1]]
        self.held[leg.name] = (state.step, landing_w, np.array([dx * CELL_M, dy * CELL_M]))
        self.current[leg.name] = label
        decision = {"kind": "foothold", "leg": leg.name, "class": CLASSES[label][0],
                    "offset_xy_m": [dx * CELL_M, dy * CELL_M], "offset_z_m": round(dz, 4),
                    "probabilities": [round(float(v), 4) for v in probabilities],
                    "foothold_hf_m": [round(float(v), 4) for v in foothold], "step": state.step,
                    "swing_progress": round(progress, 3), "path_top_m": round(top, 4), "path_seen": round(seen, 3),
                    "apex_m": round(apex, 4), "shaped": shaped, "retreat_m": retreat, "proposed": CLASSES[proposed][0],
                    "safe": [CLASSES[c][0] for c in np.flatnonzero(safe)],
                    "shin_margin_m": [round(float(v), 4) if np.isfinite(v) else None for v in shin]}
        return decision, self._grid_reading(t, leg.name, hm, foothold, base, yaw)

    def hold_landings(self, t, trot, pose):
        """Keep each swinging leg's landing on the spot its decision chose: the origin target's x
        and y recomputed from the trunk's pose now, so a trunk that moves, pitches or turns
        otherwise than the prediction assumed (sec. VI-C2; after a collision it misses by up to
        18 cm) does not carry the foot off that spot; at most HOLD_MAX_M from the decided
        correction (the leg's workspace)."""
        base, yaw = np.asarray(pose.values["position"], dtype=float), pose.values["yaw"]
        c, s = math.cos(yaw), math.sin(yaw)
        for leg in self.robot.legs:
            held = self.held.get(leg.name)
            if held is None or held[0] != trot.legs[leg.name].step or not trot.phase(leg.name, t)[0]:
                continue
            _, landing_w, decided = held
            d = landing_w - base[:2]
            spot = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])  # horizontal frame
            offset = spot - np.asarray(leg.neutral_foot_xyz)[:2] - trot.touchdown_offset(leg.name)[:2]
            trot.retarget_xy(leg.name, decided + np.clip(offset - decided, -HOLD_MAX_M, HOLD_MAX_M))

    def _shin_margin(self, leg, trot, to_hf, cell, dz, edges):
        """Smallest height (m) of ``leg``'s shin above the map ``edges`` (legbot.perception.
        foothold_check.shin_margin) if its foot lands in ``cell`` (dx, dy) at ``dz`` above the
        expected ground: the shin from the leg's IK as the foot comes down over its landing spot
        and rises from its lift-off (a raised foot bends the knee, which tilts the shin towards
        the ground), at touch-down, mid-stance and lift-off (the stance carries the foot back
        by the stroke under the hip);
        -inf where the leg cannot reach, +inf for a leg without a knee model."""
        if not hasattr(leg, "knee_xyz"):
            return float("inf")
        offset = np.array([cell[0] * CELL_M, cell[1] * CELL_M, dz])
        touchdown = np.asarray(leg.neutral_foot_xyz) + trot.touchdown_offset(leg.name) + offset
        stroke = np.array([trot.legs[leg.name].length, trot.legs[leg.name].lateral, 0.0])
        margin = float("inf")
        for lift, share in SHIN_POSES:
            foot = touchdown + [0.0, 0.0, lift] - share * stroke
            try:
                knee = leg.knee_xyz(leg.ik(foot))
            except UnreachableError:
                return float("-inf")
            axis = to_hf @ (knee - foot)  # foot centre to knee, horizontal frame
            length = float(np.linalg.norm(axis))
            along = np.linspace(FOOT_RADIUS_M / length, 1.0, SHIN_SAMPLES)[:, None] * axis
            drop = SHIN_RADIUS_M / max(0.5, math.hypot(axis[0], axis[1]) / length)  # axis to underside
            underside = along + [offset[0], offset[1], dz + lift + FOOT_RADIUS_M - drop]
            margin = min(margin, shin_margin(edges, PIXEL_M, underside, dz))
        return margin

    def _choose(self, leg, step, proposed, safe, foot_safe, shin):
        """The class to act on (sec. VI-D's conservative decision maker): the nominal foothold
        while the map shows it safe, else the classifier's class if the map shows it safe, else
        the first safe class in the labels' order (the smallest move; forward, backward, then
        sideways: legbot.learning.foothold_labels), else the first of the cells safe for the
        foot whose shin clears the terrain about as well as the best one's, else the
        classifier's class; then the workspace rule (which keeps that order)."""
        order = [0] + preference(self.left_side[leg])
        if safe[0] or safe[proposed]:
            candidates = [0] if safe[0] else [proposed]
        elif safe.any():
            candidates = [c for c in order if safe[c]]
        elif foot_safe.any():
            best = np.max(np.where(foot_safe, shin, -np.inf))
            candidates = [c for c in order if foot_safe[c] and shin[c] >= best - SAME_MARGIN_M]
        else:
            candidates = [proposed]
        scores = np.zeros(len(CLASSES))
        scores[order] = np.linspace(0.5, 0.0, len(order), endpoint=False)  # the labels' order for the rest
        scores[candidates[0]] = 1.0
        return self._within_workspace(leg, step, candidates[0], scores)

    def _within_workspace(self, leg, step, label, probabilities):
        """The class to act on: a foot that stepped back on its previous step may not step back
        again (each backward correction leaves it further behind its hip, sec. VI-B: the leg's
        workspace), so it takes the best-scored class that does not move it back."""
        previous = self.final.get(leg)
        if previous is not None and previous[0] != step:
            self.last_back[leg] = CLASSES[previous[1]][1][0] < 0
        self.final[leg] = (step, label)
        if CLASSES[label][1][0] < 0 and self.last_back.get(leg):
            allowed = [c for c in range(len(CLASSES)) if CLASSES[c][1][0] >= 0]
            label = max(allowed, key=lambda c: probabilities[c])
            self.final[leg] = (step, label)
        return label

    def _grid_reading(self, t, leg, hm, foothold_hf, base, yaw):
        half = SIDE_PX * PIXEL_M / 2.0
        corner_hf = np.array([foothold_hf[0] - half, foothold_hf[1] - half])
        c, s = math.cos(yaw), math.sin(yaw)
        corner_w = base[:2] + [c * corner_hf[0] - s * corner_hf[1], s * corner_hf[0] + c * corner_hf[1]]
        grid = GridMap(hm.astype(np.float32), PIXEL_M, (float(corner_w[0]), float(corner_w[1]),
                                                         float(base[2] + foothold_hf[2])), yaw_quaternion(yaw))
        return Reading(heightmap_channel(leg), "heightmap", t, {"leg": leg}, grid=grid, frame_id="world")
