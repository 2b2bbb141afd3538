"""Ground-truth pose of the robot body, for controllers and for scoring."""

import dataclasses

import pybullet as p

from legbot.readings import Reading
from legbot.sensors.base import Sensor, register
from legbot.sensors.frames import MountFrame


@register("body_pose")
class BodyPose(Sensor):
    """The exact world pose and velocity of the mount frame (the base with the default mount).

    values (world frame): "position" [x, y, z] m, "orientation" [qx, qy, qz, qw], "roll",
    "pitch", "yaw" rad (R = Rz(yaw) Ry(pitch) Rx(roll)), "linear_velocity" [3] m/s of the
    mount point, "angular_velocity" [3] rad/s.
    """

    device_rate_hz = 100.0  # a motion-capture system's 100 Hz

    @dataclasses.dataclass(frozen=True)
    class Params:
        """No parameters: the pose is exact."""

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.frame = MountFrame(world, mount, f"sensors.{name}")

    def read(self, t):
        """The body pose at time ``t`` (s)."""
        position, quaternion, _, linear, angular = self.frame.state()
        roll, pitch, yaw = p.getEulerFromQuaternion(quaternion)
        values = {"position": list(position), "orientation": list(quaternion), "roll": roll,
                  "pitch": pitch, "yaw": yaw, "linear_velocity": list(linear),
                  "angular_velocity": list(angular)}
        return Reading(self.name, self.kind, t, values)
