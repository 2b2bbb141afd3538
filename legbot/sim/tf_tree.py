"""The robot's frame tree for /tf and /tf_static, as robot_state_publisher would publish it.

``world -> <base link>`` (the body pose), then ``parent link -> child link`` for every URDF
joint: moving joints on /tf at the recording rate, fixed joints once on /tf_static. Every
sensor gets a frame named after it, ``<mount link> -> <sensor name>`` with its mount offset,
also on /tf_static: that is the frame_id of its images, depth images and point clouds. A sensor
that turns on its mount (a LiDAR's ``roll_rate_deg_s``) has that frame on /tf instead, turned as
the sensor turns it.
"""

import math

import pybullet as p

from legbot.recording.messages import WORLD_FRAME
from legbot.sensors.frames import roll_quaternion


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
        self.sensors, self.turning = [], []  # (link, sensor, xyz, quaternion); turning: also the rate rad/s
        for s in sensors:
            mount = (self.base if s.link == "base" else s.link, s.name, tuple(s.xyz),
                     p.getQuaternionFromEuler([math.radians(a) for a in s.rpy_deg]))
            rate = math.radians(getattr(s.params, "roll_rate_deg_s", 0.0))  # only a LiDAR turns
            if rate:
                self.turning.append((*mount, rate))
            else:
                self.sensors.append(mount)

    def _poses(self, links):
        """Link name -> world (xyz, quaternion) of ``links``, from one p.getLinkStates call (the
        base, which PyBullet reports by its centre of mass, through World.link_pose)."""
        world = self.world
        indices = sorted({world.links[name] for name in links} - {-1})
        states = p.getLinkStates(world.robot_id, indices, computeForwardKinematics=True,
                                 physicsClientId=world.client) if indices else []
        by_index = {index: (state[4], state[5]) for index, state in zip(indices, states)}
        by_index[-1] = world.link_pose(self.base)
        return {name: by_index[world.links[name]] for name in links}

    def _edges(self, edges, poses):
        return [(parent, child, *_relative(poses[parent], poses[child])) for parent, child in edges]

    def static(self):
        """(parent, child, xyz m, quaternion xyzw) of fixed joints and sensor mounts."""
        poses = self._poses({link for edge in self.fixed_joints for link in edge})
        return self._edges(self.fixed_joints, poses) + list(self.sensors)

    def moving(self, t):
        """(parent, child, xyz m, quaternion xyzw) of the body in the world, every moving joint
        and every sensor turning on its mount, at time ``t`` (s)."""
        poses = self._poses({self.base} | {link for edge in self.moving_joints for link in edge})
        body = (WORLD_FRAME, self.base, tuple(poses[self.base][0]), tuple(poses[self.base][1]))
        turning = [(link, name, xyz, p.multiplyTransforms((0, 0, 0), quat, (0, 0, 0), roll_quaternion(rate * t))[1])
                   for link, name, xyz, quat, rate in self.turning]
        return [body] + self._edges(self.moving_joints, poses) + turning
