"""Velocity control of a robot's wheel joints (the card's ``wheel_joints``), apart from the
position-controlled leg joints: a wheel rolls on the ground under its URDF torque limit."""

import pybullet as p


class WheelDrive:
    """Holds a target speed (rad/s) per wheel joint; a wheel never commanded brakes at 0 rad/s."""

    def __init__(self, world):
        self.world = world
        self.names = list(world.card.wheel_joints)
        self.indices = [world.joints[n] for n in self.names]
        self.forces = [p.getJointInfo(world.robot_id, i, physicsClientId=world.client)[10] for i in self.indices]
        self.targets = [0.0] * len(self.names)

    def apply(self, wheel_velocities):
        """Set new target speeds (joint name -> rad/s); the others keep their previous target."""
        if not self.names:
            return
        for k, name in enumerate(self.names):
            if name in wheel_velocities:
                self.targets[k] = float(wheel_velocities[name])
        p.setJointMotorControlArray(self.world.robot_id, self.indices, p.VELOCITY_CONTROL,
                                    targetVelocities=self.targets, forces=self.forces,
                                    physicsClientId=self.world.client)
