"""A LiDAR that turns on its mount (``roll_rate_deg_s``, as CENTAURO's head turns its Puck):
its scans cover the ground next to the robot that a fixed one never sees, and its frame on /tf
turns with it, so a viewer puts each scan where the simulator cast it."""

import math

import numpy as np
import pybullet as p
import pytest

from legbot.analysis.frames import FrameTree
from legbot.perception.cloud_map import CloudMap
from legbot.recording import channels
from legbot.recording.reader import open_log
from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sensors.frames import Pose, rolled, rotation_matrix
from legbot.sim.build import build_world
from legbot.sim.loop import _make_sensors, run_scenario

from conftest import SCENARIOS

POST_XY = (0.75, 0.2)  # 0.75 m ahead of the pelvis: below the fixed head LiDAR's lowest beam


def _merged_points(roll_rate_deg_s, n_scans):
    """World points of ``n_scans`` scans (10 Hz) of the centauro head LiDAR, the robot standing
    at the origin before a 0.1 x 0.1 x 0.3 m post at POST_XY."""
    scenario = load_scenario(SCENARIOS / "centauro" / "base.yaml", [
        f"sensors.0.roll_rate_deg_s={roll_rate_deg_s}",
        f"obstacles=[{{type: box, position: [{POST_XY[0]}, {POST_XY[1]}], size: [0.1, 0.1, 0.3]}}]"])
    card = load_robot("centauro")
    world = build_world(scenario, card)
    try:
        p.resetBasePositionAndOrientation(world.robot_id, [0, 0, card.standing_height_m], [0, 0, 0, 1],
                                          physicsClientId=world.client)
        lidar = next(sensor for sensor, _ in _make_sensors(scenario, world) if sensor.kind == "lidar")
        cloud = CloudMap(30, 5)
        for k in range(n_scans):
            cloud.add(lidar.read(0.1 * k))
        return cloud.points()
    finally:
        p.disconnect(world.client)


def _on_post(points):
    near = (np.abs(points[:, 0] - POST_XY[0]) < 0.07) & (np.abs(points[:, 1] - POST_XY[1]) < 0.07)
    return points[near & (points[:, 2] > 0.02)]


def test_a_turning_lidar_sees_a_post_in_the_fixed_ones_blind_zone():
    fixed = _merged_points(0.0, 20)
    assert len(_on_post(fixed)) == 0  # the fixed fan meets the ground ~1.1 m ahead at the nearest
    assert fixed[fixed[:, 2] < 0.02][:, 0].min() > 0.8
    turning = _merged_points(90.0, 20)  # 2 s: 180 deg, every direction of the fan's cone once
    post = _on_post(turning)
    assert len(post) > 100
    top = post[post[:, 2] > 0.2, 2]  # its top, and its faces' upper parts
    assert np.median(top) == pytest.approx(0.3, abs=0.03)
    ground = turning[turning[:, 2] < 0.02]
    assert ((ground[:, 0] > 0.3) & (ground[:, 0] < 0.7) & (np.abs(ground[:, 1]) < 0.5)).sum() > 1000


def test_rolled_turns_a_pose_about_its_own_x_axis():
    quaternion = p.getQuaternionFromEuler([0, math.radians(40), 0])
    pose = Pose(np.zeros(3), quaternion, rotation_matrix(quaternion))
    turned = rolled(pose, math.pi / 2)
    np.testing.assert_allclose(turned.rotation[:, 0], pose.rotation[:, 0], atol=1e-6)  # the axis stays
    np.testing.assert_allclose(turned.rotation[:, 1], pose.rotation[:, 2], atol=1e-6)  # y turns into z
    np.testing.assert_allclose(rolled(pose, 2 * math.pi).rotation, pose.rotation, atol=1e-6)


def test_a_turning_lidar_frame_is_on_tf_where_each_scan_was_cast(tmp_path):
    log_path = tmp_path / "demo-roll.mcap"
    run_scenario(load_scenario(SCENARIOS / "demo.yaml", ["duration_s=1.0", "sensors.7.roll_rate_deg_s=90"]),
                 log_path)
    log = open_log(log_path)
    (_, _, static), = log.messages([channels.TF_STATIC.topic])
    assert "lidar" not in {tf.child_frame_id for tf in static.transforms}
    assert "camera" in {tf.child_frame_id for tf in static.transforms}  # the fixed sensors stay static
    tree, scans, turned = FrameTree(), [], []
    tree.add(static)
    for topic, t, payload in log.messages([channels.TF.topic, "/sensors/lidar"]):
        if topic == "/sensors/lidar":
            scans.append((t, payload))
            continue
        tree.add(payload)
        if scans and scans[-1][0] == t:  # the /tf sample of the scan's physics step
            turned.append((tree.matrix_in_root("lidar")[:3, :3], rotation_matrix(scans[-1][1]["orientation"])))
    assert len(scans) == 3 and len(turned) == 3  # at 0, 0.5 and 1 s (2 Hz)
    for from_tf, from_scan in turned:
        np.testing.assert_allclose(from_tf, from_scan, atol=1e-6)
    # each scan turned 45 deg (0.5 s at 90 deg/s) about the mount's x axis from the one before
    for (_, a), (_, b) in zip(turned, turned[1:]):
        angle = math.degrees(math.acos(np.clip((np.trace(a.T @ b) - 1) / 2, -1, 1)))
        assert angle == pytest.approx(45.0, abs=0.5)
