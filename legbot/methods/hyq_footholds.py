"""The hyq controller's vision: terrain map, foothold prediction, heightmaps and corrections.

Per camera frame: the depth image becomes a world cloud (legbot.perception.depth_cloud), the
robot's own legs and trunk are cut out (self_filter) and Alg. 1 merges it into the map. Per
leg, from lift-off until the swing's highest point (sec. VI-A: the prediction and reaction
phases), and again whenever the map has changed: the foothold is predicted from the nominal
touch-down point and the trunk's moving-average velocity over the rest of the swing (sec.
VI-C2), a 15 x 15 heightmap is cut around it in the horizontal frame, the leg's classifier
picks one of 9 corrections (sec. V-B), and the decision maker turns the class into the origin
shift (dx, dy) of its cell and dz, the chosen cell's surface height above the expected ground
(sec. VI-A); a foot never steps back on two steps running (its workspace). Lengths in m, times in s.
"""

import math

import numpy as np

from legbot.perception.cloud_mapper import CloudMapper
from legbot.perception.depth_cloud import world_points
from legbot.perception.foothold import FootholdClassifier, cell_heights, CLASSES, CELL_M
from legbot.perception.heightmap import PIXEL_M, SIDE_PX, MapIndex
from legbot.perception.self_filter import keep_mask
from legbot.readings import GridMap, Reading
from legbot.sensors.frames import rotation_matrix

DZ_DEADBAND_M = 0.03
SELF_RADIUS_M = 0.08  # shin/thigh radius + position tracking error (sec. VI-C3: up to 4 cm)


def yaw_quaternion(yaw):
    """(x, y, z, w) of a rotation by ``yaw`` (rad) about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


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
        self.decided = {leg: (None, -1) for leg in robot.leg_names}  # leg -> (step, map version)
        self.current = {leg: 0 for leg in robot.leg_names}
        self.final = {}  # leg -> (step, class) of its latest decision
        self.last_back = {}  # leg -> whether its previous step ended with a backward correction
        self.map_log_every = map_log_every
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
            return Reading("terrain_map", "terrain_map", camera.t, {"n_points": len(self.mapper.points)},
                           points=self.mapper.points.astype(np.float32), frame_id="world")
        return None

    def decide(self, t, leg, trot, pose, velocity_hf):
        """A foothold decision for ``leg`` if one is due now: (decision dict, heightmap Reading),
        after setting the trot's origin target; else (None, None)."""
        swinging, progress = trot.phase(leg.name, t)
        state = trot.legs[leg.name]
        if not swinging or progress >= 0.5 or self.map_version == 0:
            return None, None
        if self.decided[leg.name] == (state.step, self.map_version):
            return None, None
        self.decided[leg.name] = (state.step, self.map_version)
        yaw = pose.values["yaw"]
        base = np.asarray(pose.values["position"], dtype=float)
        rotation = rotation_matrix(pose.values["orientation"])
        level = np.array([[math.cos(yaw), math.sin(yaw), 0.0], [-math.sin(yaw), math.cos(yaw), 0.0], [0, 0, 1.0]])
        nominal_b = np.asarray(leg.neutral_foot_xyz) + trot.touchdown_offset(leg.name)
        remaining = (1.0 - progress) * trot.swing_s
        foothold = level @ rotation @ nominal_b + np.array([*velocity_hf, 0.0]) * remaining  # sec. VI-C2
        # the ground the foot expects, in the horizontal frame: the trunk stands standing_height_m
        # above its support (the stance legs' tracking errors make the commanded feet a poor guide)
        ground = -self.robot.standing_height_m
        hm = self.index.heightmap(base, yaw, foothold[:2], default_z=ground) - ground  # relative to the expected ground
        label, probabilities = self.classifier.classify(leg.name, hm)
        label = self._within_workspace(leg.name, state.step, label, probabilities)
        dx, dy = CLASSES[label][1]
        dz = float(cell_heights(hm)[1 + dx, 1 + dy])
        dz = dz if abs(dz) > DZ_DEADBAND_M else 0.0  # the map's noise is no step (2 cm depth noise)
        trot.correct(leg.name, (dx * CELL_M, dy * CELL_M, dz))
        self.current[leg.name] = label
        decision = {"kind": "foothold", "leg": leg.name, "class": CLASSES[label][0],
                    "offset_xy_m": [dx * CELL_M, dy * CELL_M], "offset_z_m": round(dz, 4),
                    "probabilities": [round(float(v), 4) for v in probabilities],
                    "foothold_hf_m": [round(float(v), 4) for v in foothold], "step": state.step,
                    "swing_progress": round(progress, 3)}
        return decision, self._grid_reading(t, leg.name, hm, foothold, base, yaw)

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
        return Reading(f"heightmap_{leg}", "heightmap", t, {"leg": leg}, grid=grid, frame_id="world")
