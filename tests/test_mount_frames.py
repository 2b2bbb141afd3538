"""MountFrame.pose_and_velocity, the one-query path the IMU and body-pose sensors use, gives
exactly the numbers of pose() and velocity() on the base and on other links."""

import numpy as np
import pybullet as p
import pytest

from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sensors.base import Mount
from legbot.sensors.frames import MountFrame
from legbot.sim.build import build_world

from conftest import SCENARIOS


@pytest.mark.parametrize("link", ["base", "LF_tibia"])
def test_pose_and_velocity_equal_pose_then_velocity(link):
    scenario = load_scenario(SCENARIOS / "demo.yaml")
    world = build_world(scenario, load_robot("hexapod"))
    try:
        frame = MountFrame(world, Mount(link, (0.03, -0.01, 0.02), (0.1, 0.2, -0.3)), "sensors.x")
        for _ in range(60):  # the robot settles: non-zero velocities
            p.stepSimulation(physicsClientId=world.client)
        pose, linear, angular = frame.pose_and_velocity()
        expected = frame.pose()
        expected_linear, expected_angular = frame.velocity(expected.position)
        assert pose.quaternion == expected.quaternion
        np.testing.assert_array_equal(pose.position, expected.position)
        np.testing.assert_array_equal(pose.rotation, expected.rotation)
        np.testing.assert_array_equal(linear, expected_linear)
        np.testing.assert_array_equal(angular, expected_angular)
        assert np.abs(linear).max() > 0.0
    finally:
        p.disconnect(world.client)
