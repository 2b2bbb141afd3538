"""Sensor frames: where a mounted sensor is in the world, and how to move vectors into it.

A sensor frame has x forward, y left, z up. Its pose is the mount link's frame composed with
the mount offset (xyz in m, rpy in rad, PyBullet's convention R = Rz(yaw) Ry(pitch) Rx(roll)).
"""

import dataclasses
import difflib
import math

import numpy as np
import pybullet as p

from legbot.errors import UserError


@dataclasses.dataclass(frozen=True)
class Pose:
    """A frame in the world: ``position`` (3,) m, ``quaternion`` (x, y, z, w), ``rotation``
    (3, 3) whose columns are the frame's axes in world coordinates."""

    position: np.ndarray
    quaternion: tuple
    rotation: np.ndarray

    def to_world(self, vectors):
        """Direction vectors (..., 3) of this frame expressed in the world frame."""
        return np.asarray(vectors) @ self.rotation.T

    def as_values(self):
        """The pose as JSON-friendly lists: {"position": [m]*3, "orientation": [x, y, z, w]}."""
        return {"position": [float(v) for v in self.position],
                "orientation": [float(v) for v in self.quaternion]}


def rotation_matrix(quaternion):
    """The (3, 3) rotation matrix of a quaternion (x, y, z, w)."""
    return np.array(p.getMatrixFromQuaternion(quaternion)).reshape(3, 3)


def roll_quaternion(angle):
    """Quaternion (x, y, z, w) of a rotation by ``angle`` (rad) about x."""
    return (math.sin(angle / 2.0), 0.0, 0.0, math.cos(angle / 2.0))


def rolled(pose, angle):
    """``pose`` turned by ``angle`` (rad) about its own x axis."""
    quaternion = p.multiplyTransforms((0, 0, 0), pose.quaternion, (0, 0, 0), roll_quaternion(angle))[1]
    return Pose(pose.position, tuple(quaternion), rotation_matrix(quaternion))


def check_link(links, link, where):
    """Raise a UserError naming ``where`` when ``link`` is not one of the robot's ``links``."""
    if link not in links:
        close = difflib.get_close_matches(link, list(links), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise UserError(f"{where}: unknown robot link {link!r}{hint};"
                        f" expected one of {', '.join(links)}")


class MountFrame:
    """The world pose and velocity of a sensor mount (a link plus a fixed offset)."""

    def __init__(self, world, mount, where):
        check_link(world.links, mount.link, f"{where}.link")
        self.world = world
        self.link = mount.link
        self.offset_xyz = tuple(float(v) for v in mount.xyz)
        self.offset_quaternion = p.getQuaternionFromEuler([float(v) for v in mount.rpy])
        self._on_base = world.links[mount.link] == -1
        if self._on_base:  # centre of mass -> base link frame, constant: as World.link_pose
            inertial = p.getDynamicsInfo(world.robot_id, -1, physicsClientId=world.client)[3:5]
            self._com_to_base = p.invertTransform(*inertial)

    def _pose_from_link(self, link_pos, link_quat):
        pos, quat = p.multiplyTransforms(link_pos, link_quat, self.offset_xyz,
                                         self.offset_quaternion)
        return Pose(np.array(pos), tuple(quat), rotation_matrix(quat))

    def pose(self):
        """The sensor frame's current world Pose."""
        return self._pose_from_link(*self.world.link_pose(self.link))

    def pose_and_velocity(self):
        """(pose(), *velocity(pose().position)) with the base queried once when the mount is
        on the base link (same numbers, a third fewer PyBullet calls)."""
        position, quaternion, matrix, linear, angular = self.state()
        return (Pose(np.array(position), quaternion, np.array(matrix).reshape(3, 3)),
                np.array(linear), np.array(angular))

    def state(self):
        """The numbers of pose_and_velocity() as plain tuples, for per-step sensors that need
        no arrays: (position (3) m, quaternion (x, y, z, w), rotation matrix (9) row-major as
        p.getMatrixFromQuaternion gives it, mount-point linear velocity (3) m/s, angular
        velocity (3) rad/s), all in the world frame."""
        world = self.world
        if self._on_base:
            com, com_quat = world.base_com_pose()
            position, quaternion = p.multiplyTransforms(*p.multiplyTransforms(com, com_quat, *self._com_to_base),
                                                        self.offset_xyz, self.offset_quaternion)
            linear, angular = world.base_velocity()
        else:
            state = p.getLinkState(world.robot_id, world.links[self.link], computeLinkVelocity=1,
                                   computeForwardKinematics=True, physicsClientId=world.client)
            com, linear, angular = state[0], state[6], state[7]
            position, quaternion = p.multiplyTransforms(state[4], state[5], self.offset_xyz,
                                                        self.offset_quaternion)
        return (position, quaternion, p.getMatrixFromQuaternion(quaternion),
                point_velocity(linear, angular, com, position), tuple(angular))

    def velocity(self, position):
        """World linear velocity (m/s) of the mount point at world ``position`` (m), and the
        link's world angular velocity (rad/s), both (3,) arrays.

        PyBullet reports the velocity of the link's centre of mass; the point's velocity is
        v_com + w x (position - com) (rigid body).
        """
        world = self.world
        index = world.links[self.link]
        if index == -1:
            com, _ = world.base_com_pose()
            linear, angular = world.base_velocity()
        else:
            state = p.getLinkState(world.robot_id, index, computeLinkVelocity=1,
                                   computeForwardKinematics=True, physicsClientId=world.client)
            com, linear, angular = state[0], state[6], state[7]
        return np.array(point_velocity(linear, angular, com, position)), np.array(angular)


def point_velocity(linear, angular, com, position):
    """v_com + w x (position - com) (3-tuple), in scalar maths (np.cross of two 3-vectors costs
    ~10x more and gives the same bits)."""
    wx, wy, wz = angular
    px, py, pz = map(float, position)
    rx, ry, rz = px - com[0], py - com[1], pz - com[2]
    return (linear[0] + (wy * rz - wz * ry), linear[1] + (wz * rx - wx * rz),
            linear[2] + (wx * ry - wy * rx))
