"""Inertial measurement unit: orientation, gyro and accelerometer in the sensor frame."""

import dataclasses

import numpy as np
import pybullet as p

from legbot.config import field
from legbot.readings import Reading
from legbot.sensors.base import Sensor, register
from legbot.sensors.frames import MountFrame


@register("imu")
class Imu(Sensor):
    """An IMU at the mount.

    values: "orientation" [x, y, z, w], the sensor frame in the world (noise-free, as from an
    attitude filter); "angular_velocity" [3] rad/s in the sensor frame; "linear_acceleration"
    [3] m/s^2 in the sensor frame, specific force as a real accelerometer measures it (the
    mount point's acceleration minus gravity: +9.81 on z at rest, upright). The acceleration
    is the finite difference of the mount point's world velocity since the previous read; the
    first read has no previous one and reports gravity alone.
    """

    device_rate_hz = 400.0  # HyQ's IMU (ROBOT-FACTS.md)

    @dataclasses.dataclass(frozen=True)
    class Params:
        gyro_noise_std: float = field(0.002, doc="std of Gaussian noise on each gyro axis",
                                      unit="rad/s", min=0.0)
        accel_noise_std: float = field(0.02, doc="std of Gaussian noise on each accelerometer"
                                       " axis", unit="m/s^2", min=0.0)

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.frame = MountFrame(world, mount, f"sensors.{name}")
        engine = p.getPhysicsEngineParameters(physicsClientId=world.client)
        self.gravity = (engine["gravityAccelerationX"], engine["gravityAccelerationY"],
                        engine["gravityAccelerationZ"])
        self.previous = None
        self._noise_std = [float(params.gyro_noise_std)] * 3 + [float(params.accel_noise_std)] * 3

    def read(self, t):
        """Sample the IMU at time ``t`` (s)."""
        _, quaternion, matrix, velocity, angular = self.frame.state()  # plain floats: fewer arrays
        ax = ay = az = 0.0
        if self.previous is not None and t > self.previous[0]:
            dt = t - self.previous[0]
            (vx, vy, vz), (ux, uy, uz) = velocity, self.previous[1]
            ax, ay, az = (vx - ux) / dt, (vy - uy) / dt, (vz - uz) / dt
        self.previous = (t, velocity)
        gx, gy, gz = self.gravity
        # one draw for both: the same numbers as rng.normal(0, std, 3) twice (loc + scale * z)
        z0, z1, z2, z3, z4, z5 = self.rng.standard_normal(6).tolist()
        s0, s1, s2, s3, s4, s5 = self._noise_std
        rotation = np.array(matrix).reshape(3, 3)  # numpy's product, as before: same bits everywhere
        wx, wy, wz = (np.array(angular) @ rotation).tolist()
        fx, fy, fz = (np.array((ax - gx, ay - gy, az - gz)) @ rotation).tolist()
        values = {"orientation": [float(v) for v in quaternion],
                  "angular_velocity": [wx + (0.0 + s0 * z0), wy + (0.0 + s1 * z1), wz + (0.0 + s2 * z2)],
                  "linear_acceleration": [fx + (0.0 + s3 * z3), fy + (0.0 + s4 * z4), fz + (0.0 + s5 * z5)]}
        return Reading(self.name, self.kind, t, values)
