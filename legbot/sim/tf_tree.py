"""The robot's frame tree for /tf and /tf_static, as robot_state_publisher would publish it.

``world -> <base link>`` (the body pose), then ``parent link -> child link`` for every URDF
joint: moving joints on /tf at the recording rate, fixed joints once on /tf_static. Every
sensor gets a frame named after it, ``<mount link> -> <sensor name>`` with its mount offset,
also on /tf_static: that is the frame_id of its images, depth images and point clouds.
"""

import math

import pybullet as p

from legbot.recording.messages import WORLD_FRAME


def _relative(parent_pose, child_pose):
    """The child's pose (xyz, quaternion xyzw) in the parent's frame, from two world poses."""
    inverse = p.invertTransform(*parent_pose)
    return p.multiplyTransforms(inverse[0], inverse[1], child_pose[0], child_pose[1])


class RobotFrames:
    """Which transforms a run publishes: ``static()`` once, ``moving()`` at every /tf sample.

    ``world``: a legbot.sim.world.World; ``sensors``: the scenario's SensorSpecs (their
    ``link`` may be the alias "base" of the root link).
    """

    def __init__(self, world, sensors=()):
        self.world = world
        self.base = world.card.base_link
        name_of = {index: name for name, index in world.links.items() if name != "base"}
        name_of[-1] = self.base
        self.moving_joints, self.fixed_joints = [], []
        for index in sorted(i for i in name_of if i >= 0):
            info = p.getJointInfo(world.robot_id, index, physicsClientId=world.client)
            edge = (name_of[info[16]], name_of[index])  # (parent link, child link)
            (self.fixed_joints if info[2] == p.JOINT_FIXED else self.moving_joints).append(edge)
        self.sensors = [(self.base if s.link == "base" else s.link, s.name, tuple(s.xyz),
                         p.getQuaternionFromEuler([math.radians(a) for a in s.rpy_deg]))
                        for s in sensors]

    def _edges(self, edges):
        poses = {}
        result = []
        for parent, child in edges:
            for link in (parent, child):
                if link not in poses:
                    poses[link] = self.world.link_pose(link)
            xyz, quat = _relative(poses[parent], poses[child])
            result.append((parent, child, tuple(xyz), tuple(quat)))
        return result

    def static(self):
        """(parent, child, xyz m, quaternion xyzw) of fixed joints and sensor mounts."""
        mounts = [(link, name, xyz, quat) for link, name, xyz, quat in self.sensors]
        return self._edges(self.fixed_joints) + mounts

    def moving(self):
        """(parent, child, xyz m, quaternion xyzw) of the body in the world and every moving joint."""
        position, orientation = self.world.link_pose(self.base)
        return [(WORLD_FRAME, self.base, tuple(position), tuple(orientation))] + self._edges(self.moving_joints)
