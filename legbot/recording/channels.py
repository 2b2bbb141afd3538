"""Every MCAP channel legbot writes: topic, schema, encoding and what it carries.

Channel names are a public interface (Foxglove layouts and scripts are written against them);
docs/channels.md is the same table for readers, and a test keeps the two in step. Topics with
``{name}`` are per-sensor templates: ``SENSOR_VALUES.topic_for("front_camera")``.

All log and publish times are simulation time in nanoseconds since the start of the run.
"""

import dataclasses

PROTOBUF = "protobuf"
JSON = "json"

JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

#: Name of the MCAP metadata record with scenario, seed and versions.
METADATA_NAME = "legbot"


@dataclasses.dataclass(frozen=True)
class Channel:
    """One logged stream: ``encoding`` is "protobuf" (a foxglove.* schema) or "json"."""

    topic: str
    schema: str
    encoding: str
    description: str

    def topic_for(self, name):
        """The concrete topic of a per-sensor channel for sensor ``name``."""
        return self.topic.format(name=name)


TF = Channel("/tf", "foxglove.FrameTransforms", PROTOBUF,
             "Moving frames: world -> base link (the body pose) and parent link -> child link of "
             "every moving joint (m, quaternion x y z w), and mount link -> sensor name of a LiDAR that "
             "turns on its mount (roll_rate_deg_s).")
TF_STATIC = Channel("/tf_static", "foxglove.FrameTransforms", PROTOBUF,
                    "Fixed frames, once at t = 0: parent -> child link of every fixed joint and "
                    "mount link -> sensor name of every sensor that does not turn on its mount.")
ROBOT_MODEL = Channel("/robot/model", "foxglove.SceneUpdate", PROTOBUF,
                      "The robot's URDF visuals at t = 0, one frame-locked entity per link "
                      "(id link/<link>, frame_id = link), drawn where /tf puts the link.")
POSE = Channel("/robot/pose", "foxglove.PoseInFrame", PROTOBUF,
               "Body (base link) pose in frame \"world\"; the trajectory `legbot analyze` uses.")
SCENE = Channel("/scene", "foxglove.SceneUpdate", PROTOBUF,
                "Obstacles (cubes, scaled spheres for ellipsoids, cylinders; entity ids "
                "obstacle/<i>) and the goal disc (id goal, diameter = 2 x tolerance), at t = 0.")
LOG = Channel("/log", "foxglove.Log", PROTOBUF, "Human-readable run events with a level.")
SENSOR_VALUES = Channel("/sensors/{name}", "legbot.sensors.<kind>", JSON,
                        "A sensor reading's scalar values (SI units), one message per sample; also "
                        "the controller's derived readings (Command.perception), e.g. an obstacle "
                        "measurement.")
SENSOR_IMAGE = Channel("/sensors/{name}/image", "foxglove.CompressedImage", PROTOBUF,
                       "Camera RGB frame as JPEG; frame_id = sensor name.")
SENSOR_DEPTH = Channel("/sensors/{name}/depth", "foxglove.RawImage", PROTOBUF,
                       "Depth image, 32FC1, metres along the optical axis; frame_id = sensor name.")
SENSOR_POINTS = Channel("/sensors/{name}/points", "foxglove.PointCloud", PROTOBUF,
                        "Point cloud, float32 x y z in the sensor frame (frame_id = sensor name).")
SENSOR_SCENE = Channel("/sensors/{name}/scene", "foxglove.SceneUpdate", PROTOBUF,
                       "A topological map (DD-GNG: nodes as spheres, edges as lines) or oriented boxes "
                       "(cubes, e.g. centauro's planes and obstacles); frame_id = the reading's frame.")
SENSOR_GRID = Channel("/sensors/{name}/grid", "foxglove.Grid", PROTOBUF,
                      "A 2-D map (e.g. a foothold heightmap), one float32 field; frame_id = the "
                      "reading's frame.")
COMMANDS = Channel("/controller/commands", "legbot.JointTargets", JSON,
                   "Joint position targets of each control step (rad).")
DECISIONS = Channel("/controller/decisions", "legbot.Decision", JSON,
                    "Decision events of the method (kind plus method-specific fields).")
STATE = Channel("/controller/state", "legbot.ControllerState", JSON,
                "Small controller state of each control step (phase, step index, ...).")
ESTIMATES = Channel("/perception/obstacle_estimates", "legbot.ObstacleEstimate", JSON,
                    "Obstacles as the method estimated them (Command.estimates): seen from a sensor "
                    "(origin, heading, width/height/depth/distance) or a world box (center, size, yaw).")
TIMING = Channel("/controller/timing", "legbot.StepTiming", JSON,
                 "Wall-clock time of each control step's controller call (perception + planning + "
                 "gait), only when the scenario sets recording.timing.")
CONTACTS = Channel("/contacts", "legbot.ContactEvent", JSON,
                   "Robot-obstacle contact begin/end events: t, robot link, obstacle index.")
#: Every status a run writes on /run/status ("running" at the start; legbot.sim.loop).
RUN_STATUSES = ("running", "goal", "finished", "timeout", "fall", "stuck", "interrupted", "error")
RUN_STATUS = Channel("/run/status", "legbot.RunStatus", JSON,
                     "\"running\" at the start; the final status, reason and pose at the end.")

ALL = (TF, TF_STATIC, ROBOT_MODEL, POSE, SCENE, LOG, SENSOR_VALUES, SENSOR_IMAGE, SENSOR_DEPTH, SENSOR_POINTS,
       SENSOR_SCENE, SENSOR_GRID, COMMANDS, DECISIONS, STATE, TIMING, ESTIMATES, CONTACTS, RUN_STATUS)


def _object_schema(title, properties, required=()):
    return {
        "$schema": JSON_SCHEMA_DIALECT,
        "title": title,
        "type": "object",
        "properties": properties,
        "required": list(required),
        "additionalProperties": True,
    }


_NUMBER = {"type": ["number", "null"]}
_VECTOR3 = {"type": "array", "items": _NUMBER, "minItems": 3, "maxItems": 3}

#: The JSON schema of each fixed JSON channel, by topic.
JSON_SCHEMAS = {
    COMMANDS.topic: _object_schema(COMMANDS.schema, {
        "joints": {"type": "object", "additionalProperties": _NUMBER,
                   "description": "joint name -> target angle (rad)"},
    }, required=("joints",)),
    DECISIONS.topic: _object_schema(DECISIONS.schema, {
        "t": {"type": "number", "description": "simulation time (s)"},
        "kind": {"type": "string", "description": "what was decided (gait switch, action, ...)"},
    }, required=("kind",)),
    STATE.topic: _object_schema(STATE.schema, {}),
    ESTIMATES.topic: _object_schema(ESTIMATES.schema, {
        "t": {"type": "number", "description": "simulation time of the data estimated from (s)"},
        "source": {"type": "string", "description": "sensor the estimate comes from"},
        "origin": {**_VECTOR3, "description": "sensor position in world (m), sensor form"},
        "heading": {**_NUMBER, "description": "world yaw of the viewing direction (rad), sensor form"},
        "lateral_m": {**_NUMBER, "description": "obstacle offset left of the heading (m)"},
        "width_m": {**_NUMBER, "description": "extent across the heading (m)"},
        "height_m": {**_NUMBER, "description": "top above the ground (m)"},
        "depth_m": {**_NUMBER, "description": "extent along the heading (m)"},
        "distance_m": {**_NUMBER, "description": "origin to the near face along the heading (m)"},
        "center": {**_VECTOR3, "description": "box centre in world (m), box form"},
        "size": {**_VECTOR3, "description": "box full extents in its own axes (m), box form"},
        "yaw": {**_NUMBER, "description": "box yaw in world (rad), box form"},
    }, required=("t", "source")),
    TIMING.topic: _object_schema(TIMING.schema, {
        "t": {"type": "number", "description": "simulation time of the control step (s)"},
        "step_s": {"type": "number", "description": "wall-clock seconds the controller's step call took"},
    }, required=("t", "step_s")),
    CONTACTS.topic: _object_schema(CONTACTS.schema, {
        "t": {"type": "number", "description": "simulation time (s)"},
        "event": {"enum": ["begin", "end"]},
        "link": {"type": "string", "description": "robot link name"},
        "obstacle": {"type": "integer", "description": "obstacle index in scenario order"},
    }, required=("t", "event", "link", "obstacle")),
    RUN_STATUS.topic: _object_schema(RUN_STATUS.schema, {
        "status": {"type": "string",
                   "description": "running, or the final status (goal, finished, timeout, fall, "
                                  "stuck, interrupted, error)"},
        "reason": {"type": "string"},
        "t": {"type": "number", "description": "simulation time of the end (s)"},
        "final_position": {**_VECTOR3, "description": "final body position in world (m)"},
        "final_yaw": {**_NUMBER, "description": "final body yaw in world (rad)"},
    }, required=("status",)),
}


def _json_type(value):
    if isinstance(value, bool):
        return {"type": "boolean"}
    if isinstance(value, (int, float)):
        return _NUMBER
    if isinstance(value, str):
        return {"type": "string"}
    if isinstance(value, (list, tuple)):
        return {"type": "array"}
    if isinstance(value, dict):
        return {"type": "object"}
    return {}


def sensor_schema(kind, example):
    """A permissive JSON schema for a sensor kind's values, with the properties of ``example``."""
    properties = {key: _json_type(value) for key, value in example.items()}
    return _object_schema(SENSOR_VALUES.schema.replace("<kind>", kind), properties)
