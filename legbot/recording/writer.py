"""The Recorder: writes one run's messages to a chunked, zstd-compressed MCAP file.

Every method takes simulation time ``t`` in seconds; it becomes the log and publish time in
integer nanoseconds. Metadata and attachments go first and are flushed to disk at once, so even
a log whose writer is killed describes its run. JSON payloads are encoded with orjson; chunks
are compressed and written by legbot.recording.chunks on a background thread (a killed writer
loses the open chunk and the few waiting for that thread).
"""

import contextlib
import json

import numpy as np
import orjson
from mcap_protobuf.schema import build_file_descriptor_set

import legbot
from legbot.recording import channels, messages
from legbot.errors import UserError
from legbot.recording.chunks import ChunkWriter

REQUIRED_METADATA = ("scenario_name", "seed", "scenario_yaml", "legbot_version", "git_commit")


def _ns(t):
    return round(t * 1e9)


def _plain(value):
    """orjson fallback for numpy scalars and arrays: the Python float/int/bool/list they hold
    (so a float32 keeps its exact double value, as json.dumps of .item() wrote it before)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serializable")


def _dumps(payload):
    """Compact UTF-8 JSON of ``payload``; NaN and infinities become null (JSON has no such
    numbers), non-string keys become strings as with json.dumps."""
    return orjson.dumps(payload, default=_plain, option=orjson.OPT_NON_STR_KEYS)


class Recorder:
    """Writes a run to ``path``.

    ``metadata``: string -> string, written as the MCAP metadata record "legbot"; it must hold
    at least scenario_name, seed, scenario_yaml (the resolved scenario), legbot_version and
    git_commit, plus any library versions (see ``library_versions``). ``attachments``:
    (name, bytes, media type) tuples, e.g. the robot's URDF. ``chunk_size``: uncompressed bytes
    per chunk; smaller chunks lose less when the writer is killed. ``jpeg_quality``: 1-100, of
    camera images. ``mirror``: an object with ``channel(topic, message_encoding, schema_name,
    schema_encoding, schema_data)`` and ``message(topic, ns, data)`` that gets every channel
    and message as well (legbot.recording.live.LiveMirror for `legbot run --live`).
    """

    def __init__(self, path, metadata, attachments=(), chunk_size=64 * 1024, jpeg_quality=90, mirror=None):
        missing = [key for key in REQUIRED_METADATA if key not in metadata]
        if missing:
            raise ValueError(f"recording metadata lacks {', '.join(missing)}")
        for key, value in metadata.items():
            if not isinstance(value, str):
                raise TypeError(f"recording metadata {key!r} must be a string, "
                                f"got {type(value).__name__}")
        self._path = path
        with self._writing():
            self._file = open(path, "wb")
        self._writer = ChunkWriter(self._file, chunk_size=chunk_size)
        with self._writing():
            self._writer.start(library=f"legbot {legbot.__version__}")
            self._writer.add_metadata(channels.METADATA_NAME, dict(metadata))
            for name, data, media_type in attachments:
                self._writer.add_attachment(create_time=0, log_time=0, name=name,
                                            media_type=media_type, data=data)
            self._file.flush()
        self._schemas = {}
        self._channels = {}
        self._sensor_topics = {}
        self._jpeg_quality = jpeg_quality
        self._mirror = mirror
        self._tf = messages.FrameTransformsBuffer()
        self._closed = False

    @contextlib.contextmanager
    def _writing(self):
        """Turn a failed open or write of the log (no space, a read-only or virtual file system)
        into a UserError naming the file: the run cannot be recorded, which is the user's to fix."""
        try:
            yield
        except OSError as exc:
            raise self._write_error(exc) from None

    def _write_error(self, exc):
        """The UserError naming the log file for a failed open or write ``exc``."""
        return UserError(f"{self._path}: cannot write the log: {exc.strerror or exc}")

    def _channel(self, topic, encoding, schema_name, schema_encoding, schema_data):
        key = (schema_name, schema_data)
        schema_id = self._schemas.get(key)
        if schema_id is None:
            schema_id = self._writer.register_schema(schema_name, schema_encoding, schema_data)
            self._schemas[key] = schema_id
        channel_id = self._writer.register_channel(topic, encoding, schema_id)
        self._channels[topic] = channel_id
        if self._mirror is not None:
            self._mirror.channel(topic, encoding, schema_name, schema_encoding, schema_data)
        return channel_id

    def _add(self, topic, channel_id, ns, data):
        try:  # a chunk is written when the open one is full (a plain try: this is the hot path)
            self._writer.add_message(channel_id, ns, data, ns)
        except OSError as exc:
            raise self._write_error(exc) from None
        if self._mirror is not None:
            self._mirror.message(topic, ns, data)

    def _write_proto(self, topic, ns, message):
        channel_id = self._channels.get(topic)
        if channel_id is None:
            descriptor = type(message).DESCRIPTOR
            channel_id = self._channel(
                topic, channels.PROTOBUF, descriptor.full_name, "protobuf",
                build_file_descriptor_set(type(message)).SerializeToString())
        self._add(topic, channel_id, ns, message.SerializeToString())

    def _write_json(self, topic, ns, payload, schema):
        channel_id = self._channels.get(topic)
        if channel_id is None:
            channel_id = self._channel(topic, channels.JSON, schema["title"], "jsonschema",
                                       json.dumps(schema, sort_keys=True).encode())
        self._add(topic, channel_id, ns, _dumps(payload))

    def reading(self, reading):
        """Record a legbot.readings.Reading: values on /sensors/<name> (when not empty),
        image on /sensors/<name>/image, depth on .../depth, points on .../points, markers or
        boxes on .../scene, a grid on .../grid; the frame id
        of image, depth and points is ``reading.frame_id``, by default the sensor name."""
        ns = _ns(reading.t)
        name = reading.sensor
        frame = reading.frame_id or name
        topics = self._sensor_topics.get(name)
        if topics is None:
            topics = self._sensor_topics[name] = tuple(
                channel.topic_for(name) for channel in (channels.SENSOR_VALUES, channels.SENSOR_IMAGE,
                                                        channels.SENSOR_DEPTH, channels.SENSOR_POINTS))
        values_topic, image_topic, depth_topic, points_topic = topics
        if reading.values:
            schema = None if values_topic in self._channels else channels.sensor_schema(reading.kind,
                                                                                        reading.values)
            self._write_json(values_topic, ns, reading.values, schema)
        if reading.image is not None:
            self._write_proto(image_topic, ns,
                              messages.compressed_image(ns, frame, reading.image, self._jpeg_quality))
        if reading.depth is not None:
            self._write_proto(depth_topic, ns, messages.depth_image(ns, frame, reading.depth))
        if reading.points is not None:
            self._write_proto(points_topic, ns, messages.point_cloud(ns, frame, reading.points))
        if reading.markers is not None:
            self._write_proto(channels.SENSOR_SCENE.topic_for(name), ns,
                              messages.topology_scene(ns, frame, reading.markers))
        if reading.boxes is not None:
            self._write_proto(channels.SENSOR_SCENE.topic_for(name), ns,
                              messages.box_scene(ns, frame, name, reading.boxes))
        if reading.grid is not None:
            self._write_proto(channels.SENSOR_GRID.topic_for(name), ns, messages.grid(ns, frame, reading.grid))

    def pose(self, t, position, quaternion_xyzw):
        """Record the body pose in the world frame (m; quaternion x, y, z, w) on /robot/pose."""
        ns = _ns(t)
        self._write_proto(channels.POSE.topic, ns,
                          messages.pose_in_world(ns, position, quaternion_xyzw))

    def transforms(self, t, transforms):
        """Record (parent_frame, child_frame, xyz m, quaternion xyzw) tuples on /tf."""
        ns = _ns(t)
        self._write_proto(channels.TF.topic, ns, self._tf.fill(ns, transforms))

    def static_transforms(self, t, transforms):
        """Record the fixed (parent, child, xyz m, quaternion xyzw) transforms on /tf_static."""
        ns = _ns(t)
        self._write_proto(channels.TF_STATIC.topic, ns, messages.frame_transforms(ns, transforms))

    def robot_model(self, t, update):
        """Record the robot's link geometry (a SceneUpdate, see legbot.recording.robot_model)
        on /robot/model."""
        self._write_proto(channels.ROBOT_MODEL.topic, _ns(t), update)

    def scene(self, t, obstacles, goal):
        """Record obstacles and goal on /scene (see legbot.recording.messages.scene_update)."""
        ns = _ns(t)
        self._write_proto(channels.SCENE.topic, ns, messages.scene_update(ns, obstacles, goal))

    def log(self, t, level, message):
        """Record a text event on /log; ``level`` is debug, info, warning, error or fatal."""
        ns = _ns(t)
        self._write_proto(channels.LOG.topic, ns, messages.log_entry(ns, level, message))

    def json(self, topic, t, payload):
        """Record a JSON-able dict on one of the fixed JSON channels (/controller/commands,
        /controller/decisions, /controller/state, /contacts, /run/status)."""
        schema = channels.JSON_SCHEMAS.get(topic)
        if schema is None:
            raise ValueError(f"{topic!r} is not a fixed JSON channel; expected one of "
                             f"{', '.join(channels.JSON_SCHEMAS)}")
        self._write_json(topic, _ns(t), payload, schema)

    def close(self):
        """Write the last chunk, the summary and the footer, and close the file; idempotent."""
        if self._closed:
            return
        self._closed = True
        with self._writing():
            try:
                self._writer.finish()
            finally:
                self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()
