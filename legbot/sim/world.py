"""The simulated world of one run: a PyBullet DIRECT session with ground, obstacles and robot."""

import dataclasses

import pybullet as p


@dataclasses.dataclass
class World:
    """Handles into one PyBullet session.

    ``links`` maps every robot link name to its PyBullet link index (the base link is -1);
    ``joints`` maps every movable joint name to its joint index. ``obstacle_ids`` are the body
    ids of the scenario's obstacles, in scenario order. ``card`` is the legbot.robots.RobotCard.

    ``step`` is the physics step the loop is at; while it is set, robot_contacts(),
    base_com_pose() and base_velocity() query PyBullet once per step and share the answer
    (None: every call queries). Each such query costs a few microseconds whatever it asks, as
    PyBullet copies the body's whole state for it, and the IMU, the body pose, the loop's base
    pose and /tf all ask for the base at the same steps.
    """

    client: int
    robot_id: int
    card: object
    links: dict
    joints: dict
    ground_id: int
    obstacle_ids: list
    step: int | None = None
    _shared: tuple = dataclasses.field(default=(None, {}), init=False, repr=False, compare=False)
    _com_to_base: tuple | None = dataclasses.field(default=None, init=False, repr=False, compare=False)

    def link_pose(self, link):
        """World position (m) and orientation quaternion (x, y, z, w) of a robot link frame."""
        index = self.links[link]
        if index == -1:  # PyBullet reports the base's centre of mass; undo the inertial offset
            com_position, com_orientation = self.base_com_pose()
            if self._com_to_base is None:  # constant once the world is built
                inertial = p.getDynamicsInfo(self.robot_id, -1, physicsClientId=self.client)[3:5]
                self._com_to_base = p.invertTransform(*inertial)
            return p.multiplyTransforms(com_position, com_orientation, *self._com_to_base)
        state = p.getLinkState(self.robot_id, index, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return state[4], state[5]

    def _once_per_step(self, name, query):
        """``query()``, asked of PyBullet once per ``step`` while the loop sets it."""
        if self.step is None:
            return query()
        step, answers = self._shared
        if step != self.step:
            answers = {}
            self._shared = (self.step, answers)
        if name not in answers:
            answers[name] = query()
        return answers[name]

    def robot_contacts(self):
        """The robot's contact points of the last physics step (p.getContactPoints with bodyA the
        robot)."""
        return self._once_per_step("contacts", lambda: p.getContactPoints(bodyA=self.robot_id,
                                                                          physicsClientId=self.client))

    def base_com_pose(self):
        """World position (m) and orientation (x, y, z, w) of the base's centre of mass, as
        p.getBasePositionAndOrientation reports them."""
        return self._once_per_step("base_pose", lambda: p.getBasePositionAndOrientation(
            self.robot_id, physicsClientId=self.client))

    def base_velocity(self):
        """World linear (m/s) and angular (rad/s) velocity of the base's centre of mass, as
        p.getBaseVelocity reports them."""
        return self._once_per_step("base_velocity", lambda: p.getBaseVelocity(
            self.robot_id, physicsClientId=self.client))
