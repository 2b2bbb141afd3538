"""The simulated world of one run: a PyBullet DIRECT session with ground, obstacles and robot."""

import dataclasses

import pybullet as p


@dataclasses.dataclass
class World:
    """Handles into one PyBullet session.

    ``links`` maps every robot link name to its PyBullet link index (the base link is -1);
    ``joints`` maps every movable joint name to its joint index. ``obstacle_ids`` are the body
    ids of the scenario's obstacles, in scenario order. ``card`` is the legbot.robots.RobotCard.

    ``step`` is the physics step the loop is at; while it is set, robot_contacts() queries
    PyBullet once per step and shares the answer (None: every call queries).
    """

    client: int
    robot_id: int
    card: object
    links: dict
    joints: dict
    ground_id: int
    obstacle_ids: list
    step: int | None = None
    _contacts: tuple = dataclasses.field(default=(None, ()), init=False, repr=False, compare=False)
    _com_to_base: tuple | None = dataclasses.field(default=None, init=False, repr=False, compare=False)

    def link_pose(self, link):
        """World position (m) and orientation quaternion (x, y, z, w) of a robot link frame."""
        index = self.links[link]
        if index == -1:  # PyBullet reports the base's centre of mass; undo the inertial offset
            com_position, com_orientation = p.getBasePositionAndOrientation(self.robot_id,
                                                                            physicsClientId=self.client)
            if self._com_to_base is None:  # constant once the world is built
                inertial = p.getDynamicsInfo(self.robot_id, -1, physicsClientId=self.client)[3:5]
                self._com_to_base = p.invertTransform(*inertial)
            return p.multiplyTransforms(com_position, com_orientation, *self._com_to_base)
        state = p.getLinkState(self.robot_id, index, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return state[4], state[5]

    def is_robot(self, body_id):
        """True when ``body_id`` is the robot itself."""
        return body_id == self.robot_id

    def robot_contacts(self):
        """The robot's contact points of the last physics step (p.getContactPoints with bodyA the
        robot), queried once per ``step`` when the loop sets it."""
        step, points = self._contacts
        if step is None or step != self.step:
            points = p.getContactPoints(bodyA=self.robot_id, physicsClientId=self.client)
            if self.step is not None:
                self._contacts = (self.step, points)
        return points
