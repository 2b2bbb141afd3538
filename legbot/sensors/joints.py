"""Joint encoders and torque sensing for every movable joint of the robot."""

import dataclasses

import pybullet as p

from legbot.config import field
from legbot.readings import Reading
from legbot.sensors.base import Sensor, register


@register("joint_state")
class JointState(Sensor):
    """Positions, velocities and applied motor torques of every movable joint, by joint name.

    values: {"position": {joint: rad}, "velocity": {joint: rad/s}, "torque": {joint: N m}}
    (m, m/s and N for prismatic joints), each with optional Gaussian noise.
    """

    device_rate_hz = 1000.0  # joint encoders on a 1 kHz servo loop

    @dataclasses.dataclass(frozen=True)
    class Params:
        position_noise_std: float = field(0.0, doc="std of Gaussian noise on each position",
                                          unit="rad", min=0.0)
        velocity_noise_std: float = field(0.0, doc="std of Gaussian noise on each velocity",
                                          unit="rad/s", min=0.0)
        torque_noise_std: float = field(0.0, doc="std of Gaussian noise on each torque",
                                        unit="N m", min=0.0)

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.names = list(world.joints)
        self.indices = [world.joints[n] for n in self.names]

    def read(self, t):
        """Joint states at time ``t`` (s)."""
        states = p.getJointStates(self.world.robot_id, self.indices,
                                  physicsClientId=self.world.client)
        prm, n = self.params, len(self.names)
        noisy = {
            "position": [s[0] for s in states] + self.rng.normal(0.0, prm.position_noise_std, n),
            "velocity": [s[1] for s in states] + self.rng.normal(0.0, prm.velocity_noise_std, n),
            "torque": [s[3] for s in states] + self.rng.normal(0.0, prm.torque_noise_std, n),
        }
        values = {key: dict(zip(self.names, column.tolist())) for key, column in noisy.items()}
        return Reading(self.name, self.kind, t, values)
