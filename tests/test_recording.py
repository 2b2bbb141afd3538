"""Recorder -> MCAP -> reader round trips, truncated and killed logs, and the channel table."""

import json
import math
import os
import pathlib
import re
import signal
import subprocess
import sys
import textwrap
import time

import cv2
import numpy as np
import pytest

from legbot.errors import UserError
from legbot.readings import GridMap, Reading
from legbot.recording import channels
from legbot.recording.provenance import git_commit, library_versions
from legbot.recording.reader import open_log
from legbot.recording.robot_model import robot_model
from legbot.recording.writer import Recorder

ROOT = pathlib.Path(__file__).resolve().parents[1]
URDF = b'<?xml version="1.0"?><robot name="test"><link name="base"/></robot>'


def metadata(**extra):
    return {"scenario_name": "test", "seed": "7", "scenario_yaml": "name: test\nseed: 7\n",
            "legbot_version": "0.1.0", "git_commit": "abc123", **extra}


def camera_reading(t):
    rng = np.random.default_rng(0)
    image = np.zeros((48, 64, 3), np.uint8)
    image[:, :32] = (255, 0, 0)
    depth = rng.uniform(0.2, 4.0, (48, 64)).astype(np.float32)
    points = rng.normal(size=(100, 3)).astype(np.float32)
    markers = {"nodes": points[:3].astype(float), "edges": np.array([[0, 1], [1, 2]]),
               "colors": np.array([[0.1, 0.8, 0.2, 1.0]] * 3)}
    return Reading("front", "camera", t, {"fov_deg": 60.0, "ok": True}, image=image,
                   depth=depth, points=points, markers=markers)


def write_every_channel(path):
    """A log with at least one message on every channel; returns the camera reading."""
    reading = camera_reading(0.5)
    with Recorder(path, metadata(), [("robot.urdf", URDF, "application/xml")]) as rec:
        rec.scene(0.0, [{"type": "box", "position": [1, 0, 0.05], "yaw": 0.3, "size": [0.2, 0.3, 0.1]},
                        {"type": "ellipsoid", "position": [2, 1, 0.1], "yaw": 0.0, "size": [0.4, 0.2, 0.2]},
                        {"type": "cylinder", "position": [0, 2, 0.1], "yaw": 0.0, "size": [0.3, 0.3, 0.2]}],
                  {"position": [3.0, 0.0], "tolerance_m": 0.05})
        rec.json(channels.RUN_STATUS.topic, 0.0, {"status": "running", "reason": ""})
        rec.log(0.0, "info", "started")
        rec.pose(0.25, (0.1, 0.2, 0.3), (0.0, 0.0, 0.0, 1.0))
        rec.transforms(0.25, [("world", "base", (0.1, 0.2, 0.3), (0, 0, 0, 1)),
                              ("base", "leg", (0.1, 0, 0), (0, 0, math.sin(0.5), math.cos(0.5)))])
        rec.static_transforms(0.0, [("base", "front", (0.2, 0, 0.1), (0, 0, 0, 1))])
        rec.robot_model(0.0, robot_model(ROOT / "robots" / "titan8.urdf")[0])
        rec.reading(reading)
        rec.reading(Reading("front", "heightmap", 0.5, {}, frame_id="world",
                            grid=GridMap(np.arange(6, dtype=float).reshape(2, 3), 0.02, (1.0, 2.0, 0.0))))
        rec.json(channels.COMMANDS.topic, 0.5, {"joints": {"hip": np.float32(0.25)}})
        rec.json(channels.DECISIONS.topic, 0.5, {"t": 0.5, "kind": "climb"})
        rec.json(channels.STATE.topic, 0.5, {"phase": 0.5})
        rec.json(channels.TIMING.topic, 0.5, {"t": 0.5, "step_s": 0.002})
        rec.json(channels.ESTIMATES.topic, 0.5, {"t": 0.5, "source": "front", "origin": [0, 0, 0.2],
                                                 "heading": 0.0, "width_m": 0.3, "height_m": None})
        rec.json(channels.CONTACTS.topic, 0.5, {"t": 0.5, "event": "begin", "link": "leg", "obstacle": 0})
        rec.json(channels.RUN_STATUS.topic, 1.0, {"status": "goal", "reason": "reached", "t": 1.0,
                                                  "final_position": [1.0, 2.0, 0.3], "final_yaw": 0.1})
    return reading


def test_round_trip_every_channel(tmp_path):
    path = tmp_path / "run.mcap"
    reading = write_every_channel(path)
    log = open_log(path)
    assert log.complete and log.warnings == []
    assert log.metadata["legbot"] == metadata()
    assert [(a.name, a.media_type, a.data) for a in log.attachments] == [
        ("robot.urdf", "application/xml", URDF)]
    got = {}
    for topic, t, payload in log.messages():
        got.setdefault(topic, []).append((t, payload))
    templates = {ch.topic_for("front") for ch in channels.ALL}
    assert set(got) == templates

    (t, pose), = got["/robot/pose"]
    assert t == 0.25 and pose.frame_id == "world"
    assert (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z) == (0.1, 0.2, 0.3)
    assert pose.timestamp.ToNanoseconds() == 250_000_000
    (_, tf), = got["/tf"]
    assert [(x.parent_frame_id, x.child_frame_id) for x in tf.transforms] == [("world", "base"),
                                                                             ("base", "leg")]
    (_, static), = got["/tf_static"]
    assert [(x.parent_frame_id, x.child_frame_id) for x in static.transforms] == [("base", "front")]
    (_, model), = got["/robot/model"]
    assert "link/base" in {e.id for e in model.entities}
    assert all(e.frame_locked and e.id == f"link/{e.frame_id}" for e in model.entities)
    (_, scene), = got["/scene"]
    assert [e.id for e in scene.entities] == ["obstacle/0", "obstacle/1", "obstacle/2", "goal"]
    assert len(scene.entities[0].cubes) == len(scene.entities[1].spheres) == 1
    assert scene.entities[3].cylinders[0].size.x == pytest.approx(0.1)
    (_, entry), = got["/log"]
    assert entry.message == "started"

    (t, values), = got["/sensors/front"]
    assert t == 0.5 and values == reading.values
    (_, image), = got["/sensors/front/image"]
    decoded = cv2.imdecode(np.frombuffer(image.data, np.uint8), cv2.IMREAD_COLOR)[..., ::-1]
    assert image.format == "jpeg" and decoded.shape == reading.image.shape
    assert np.abs(decoded.astype(int) - reading.image).mean() < 5
    (_, depth), = got["/sensors/front/depth"]
    assert (depth.encoding, depth.width, depth.height, depth.step) == ("32FC1", 64, 48, 256)
    np.testing.assert_array_equal(np.frombuffer(depth.data, "<f4").reshape(48, 64), reading.depth)
    (_, cloud), = got["/sensors/front/points"]
    assert cloud.frame_id == "front" and cloud.point_stride == 12
    assert [f.name for f in cloud.fields] == ["x", "y", "z"]
    np.testing.assert_array_equal(np.frombuffer(cloud.data, "<f4").reshape(-1, 3), reading.points)
    (_, grid), = got["/sensors/front/grid"]
    assert grid.frame_id == "world" and grid.column_count == 2 and grid.cell_size.x == pytest.approx(0.02)
    assert (grid.pose.position.x, grid.pose.position.y) == (1.0, 2.0)
    # foxglove.Grid columns run along x: cell (i along x, j along y) is at row j, column i
    np.testing.assert_array_equal(np.frombuffer(grid.data, "<f4").reshape(3, 2), [[0, 3], [1, 4], [2, 5]])

    assert got["/controller/commands"][0][1] == {"joints": {"hip": 0.25}}
    assert [p["status"] for _, p in got["/run/status"]] == ["running", "goal"]
    assert list(log.messages(["/controller/decisions"])) == [
        ("/controller/decisions", 0.5, {"t": 0.5, "kind": "climb"})]


def test_json_channels_carry_json_schemas(tmp_path):
    from mcap.reader import make_reader

    path = tmp_path / "run.mcap"
    write_every_channel(path)
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        if channel.message_encoding == "json":
            body = json.loads(schema.data)
            assert schema.encoding == "jsonschema" and body["type"] == "object"
            assert body["$schema"] == channels.JSON_SCHEMA_DIALECT
        else:
            assert channel.message_encoding == "protobuf" and schema.name.startswith("foxglove.")


def test_nan_is_written_as_null_and_unknown_json_topic_is_refused(tmp_path):
    with Recorder(tmp_path / "run.mcap", metadata()) as rec:
        rec.reading(Reading("sonar", "ultrasonic", 0.0, {"range_m": float("nan"), "hits": [1.0, math.inf]}))
        with pytest.raises(ValueError, match="not a fixed JSON channel"):
            rec.json("/controller/typo", 0.0, {})
    [(_, _, values)] = open_log(tmp_path / "run.mcap").messages()
    assert values == {"range_m": None, "hits": [1.0, None]}


def test_metadata_must_be_strings_with_the_required_keys(tmp_path):
    with pytest.raises(ValueError, match="scenario_yaml"):
        Recorder(tmp_path / "a.mcap", {k: v for k, v in metadata().items() if k != "scenario_yaml"})
    with pytest.raises(TypeError, match="seed"):
        Recorder(tmp_path / "b.mcap", metadata(seed=7))


def test_close_is_idempotent(tmp_path):
    rec = Recorder(tmp_path / "run.mcap", metadata())
    rec.pose(0.0, (0, 0, 0), (0, 0, 0, 1))
    rec.close()
    rec.close()
    assert open_log(tmp_path / "run.mcap").complete


def write_long_log(path, n=3000):
    with Recorder(path, metadata(), [("robot.urdf", URDF, "application/xml")], chunk_size=4096) as rec:
        for i in range(n):
            rec.pose(i / 100, (i / 1000, 0.0, 0.3), (0, 0, 0, 1))
            rec.json(channels.STATE.topic, i / 100, {"step": i})
    return 2 * n


def test_truncated_log_reads_up_to_the_last_complete_chunk(tmp_path):
    full = tmp_path / "full.mcap"
    total = write_long_log(full)
    cut = tmp_path / "cut.mcap"
    data = full.read_bytes()
    cut.write_bytes(data[: int(0.6 * len(data))])
    log = open_log(cut)
    assert not log.complete
    assert any("incomplete" in w for w in log.warnings)
    assert log.metadata["legbot"]["seed"] == "7" and log.attachments[0].name == "robot.urdf"
    times = [t for topic, t, _ in log.messages([channels.POSE.topic])]
    assert 0.4 * total / 2 < len(times) < 0.7 * total / 2
    assert times == sorted(times) and times[0] == 0.0


def test_sigkilled_writer_leaves_a_readable_incomplete_log(tmp_path):
    path = tmp_path / "killed.mcap"
    script = textwrap.dedent(f"""
        import itertools
        from legbot.recording.writer import Recorder
        rec = Recorder({str(path)!r}, {metadata()!r}, chunk_size=4096)
        for i in itertools.count():
            rec.pose(i / 100, (i / 1000, 0.0, 0.3), (0, 0, 0, 1))
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT)
    try:
        deadline = time.monotonic() + 30
        while (not path.exists() or path.stat().st_size < 200_000) and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    log = open_log(path)
    assert not log.complete and log.warnings
    assert log.metadata["legbot"]["scenario_name"] == "test"
    assert sum(1 for _ in log.messages()) > 1000


def test_missing_or_foreign_file_is_a_user_error(tmp_path):
    with pytest.raises(UserError, match="no such log file"):
        open_log(tmp_path / "absent.mcap")
    foreign = tmp_path / "notes.mcap"
    foreign.write_text("hello, not an mcap file\n")
    with pytest.raises(UserError, match=re.escape(f"{foreign}: not an MCAP file")):
        open_log(foreign)


def test_provenance_strings():
    versions = library_versions()
    assert versions["python"].count(".") == 2 and versions["mcap"] != "not installed"
    assert all(isinstance(v, str) for v in versions.values())
    assert isinstance(git_commit(), str)


def test_git_commit_without_git_is_unknown(monkeypatch):
    monkeypatch.setenv("PATH", "")
    assert git_commit() == "unknown"


def test_docs_table_lists_exactly_the_channel_constants():
    text = (ROOT / "docs" / "channels.md").read_text()
    rows = re.findall(r"^\| `([^`]+)` \| `([^`]+)` \| (\w+) \|", text, flags=re.MULTILINE)
    documented = {(topic.replace("<name>", "{name}"), schema, encoding) for topic, schema, encoding in rows}
    assert documented == {(ch.topic, ch.schema, ch.encoding) for ch in channels.ALL}


def test_independent_reader_sees_foxglove_schemas(tmp_path, mcap_core_report):
    path = tmp_path / "run.mcap"
    write_every_channel(path)
    report = mcap_core_report(path)
    assert report["footer"] and report["metadata"] == ["legbot"] and report["attachments"] == ["robot.urdf"]
    by_topic = {c["topic"]: c for c in report["channels"]}
    assert all(c["schema_name"] and c["schema_bytes"] > 0 for c in report["channels"])
    assert by_topic["/tf"]["schema_name"] == "foxglove.FrameTransforms"
    assert by_topic["/scene"]["schema_name"] == "foxglove.SceneUpdate"
    assert by_topic["/robot/pose"]["schema_name"] == "foxglove.PoseInFrame"
    for channel in report["channels"]:
        expected = "jsonschema" if channel["message_encoding"] == "json" else "protobuf"
        assert channel["schema_encoding"] == expected
    assert report["indexed_messages"] == sum(c["messages"] for c in report["channels"])


def test_a_topological_map_is_a_scene_update_of_nodes_and_edges(tmp_path):
    path = tmp_path / "run.mcap"
    write_every_channel(path)
    (_, scene), = [(t, m) for topic, t, m in open_log(path).messages() if topic == "/sensors/front/scene"]
    entity, = scene.entities
    assert entity.frame_id == "world" and len(entity.spheres) == 3
    assert entity.spheres[0].color.g == pytest.approx(0.8)
    assert len(entity.lines[0].points) == 4  # two edges, two points each


def test_boxes_of_a_reading_are_cubes_of_one_scene_entity(tmp_path):
    path = tmp_path / "run.mcap"
    boxes = [{"position": [1.0, 2.0, 0.1], "yaw": math.pi / 2, "size": [0.4, 0.2, 0.2], "color": [1, 0, 0, 0.5]},
             {"position": [0.0, 0.0, 0.0], "yaw": 0.0, "size": [2.0, 1.0, 0.004], "color": [0, 0, 1, 1]}]
    with Recorder(path, metadata()) as rec:
        rec.reading(Reading("seg", "segmented_cloud", 0.5, {}, frame_id="world", boxes=boxes))
    (topic, t, scene), = [m for m in open_log(path).messages() if m[0].startswith("/sensors/")]
    entity, = scene.entities
    assert topic == "/sensors/seg/scene" and entity.frame_id == "world" and entity.id == "seg"
    first, second = entity.cubes
    assert (first.size.x, first.size.y, first.size.z) == pytest.approx((0.4, 0.2, 0.2))
    assert (first.pose.orientation.z, first.pose.orientation.w) == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))
    assert (first.pose.position.x, first.color.r, first.color.a) == pytest.approx((1.0, 1.0, 0.5))
    assert second.size.z == pytest.approx(0.004)


def test_refilled_tf_message_has_the_bytes_of_a_new_one():
    from legbot.recording.messages import FrameTransformsBuffer, frame_transforms

    rng = np.random.default_rng(3)
    buffer = FrameTransformsBuffer()
    frames = [("world", "base"), ("base", "LF_coxa"), ("LF_coxa", "LF_femur")]
    special = [0.0, -0.0, 1.0, 1e-300, -2.5]  # proto3 leaves zeros out: a refilled zero must vanish too
    for i in range(60):
        if i == 40:
            frames = frames[:2] + [("base", "RF_coxa")]  # other frames: the message is rebuilt
        values = rng.choice(special, (len(frames), 7)) if i % 3 else rng.normal(size=(len(frames), 7))
        transforms = [(parent, child, tuple(v[:3]), tuple(v[3:])) for (parent, child), v in zip(frames, values)]
        ns = int(rng.integers(0, 10**11)) if i % 5 else 0
        assert buffer.fill(ns, transforms).SerializeToString() == frame_transforms(ns, transforms).SerializeToString()
