"""`legbot run --live`: a WebSocket client on localhost gets the advertised channels and the
run's messages (the latched t = 0 ones too, though it connects later), and the log is the
same as without --live."""

import json
import re
import struct
import subprocess
import sys
import time

import pytest

from legbot.recording.reader import open_log

from conftest import SCENARIOS

pytest.importorskip("foxglove", reason="the optional extra `live` (foxglove-sdk) is not installed")
client = pytest.importorskip("websockets.sync.client", reason="the websockets client is not installed")

RUN = ["run", str(SCENARIOS / "demo.yaml"), "--set", "duration_s=30"]  # still running when the client connects


def _listen(port, proc, seconds=30.0):
    """Advertised channels (id -> channel) and received message payloads by topic, until the
    run ``proc`` has ended."""
    channels, received, subscribed = {}, {}, {}
    with client.connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"]) as ws:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            try:
                message = ws.recv(timeout=1.0)
            except TimeoutError:
                if proc.poll() is not None:
                    break
                continue
            except Exception:  # the server stops when the run ends
                break
            if isinstance(message, str):
                op = json.loads(message)
                if op["op"] == "advertise":
                    new = []
                    for channel in op["channels"]:
                        channels[channel["id"]] = channel
                        subscribed[len(subscribed) + 1] = channel["id"]
                        new.append({"id": len(subscribed), "channelId": channel["id"]})
                    ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))
                continue
            opcode, subscription, _ = struct.unpack_from("<BIQ", message)
            assert opcode == 1  # message data
            topic = channels[subscribed[subscription]]["topic"]
            received.setdefault(topic, []).append(message[13:])
    return channels, received


def _messages(path):
    return [(topic, t, str(payload)) for topic, t, payload in open_log(path).messages()]


def test_a_websocket_client_receives_the_live_run(tmp_path):
    live_log, plain_log = tmp_path / "live.mcap", tmp_path / "plain.mcap"
    proc = subprocess.Popen([sys.executable, "-m", "legbot.cli", *RUN, "--out", str(live_log), "--live",
                             "--live-port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stderr.readline()
        port = int(re.match(r"live: ws://127\.0\.0\.1:(\d+) ", line).group(1))
        # connect once the run is going, as a user opening Foxglove would (the SDK can refuse a
        # subscription to a channel created in the very moment of the handshake)
        time.sleep(1.5)
        channels, received = _listen(port, proc)
    finally:
        out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    topics = {c["topic"] for c in channels.values()}
    assert {"/tf", "/tf_static", "/robot/model", "/robot/pose", "/scene", "/sensors/lidar/points"} <= topics
    pose_channel = next(c for c in channels.values() if c["topic"] == "/robot/pose")
    assert (pose_channel["encoding"], pose_channel["schemaName"]) == ("protobuf", "foxglove.PoseInFrame")
    assert len(received.get("/robot/pose", [])) > 20 and len(received.get("/tf", [])) > 10
    # latched: the client connected after t = 0 and still got the fixed frames and the scene
    assert received["/tf_static"] and received["/scene"] and received["/robot/model"]
    from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
    pose = PoseInFrame.FromString(received["/robot/pose"][-1])
    assert pose.frame_id == "world" and pose.pose.position.z > 0
    subprocess.run([sys.executable, "-m", "legbot.cli", *RUN, "--out", str(plain_log), "--quiet"], check=True,
                   capture_output=True, timeout=120)
    assert _messages(live_log) == _messages(plain_log)  # the log is unchanged by --live
