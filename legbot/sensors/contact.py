"""Contact sensors on robot links: binary tactile plates and per-foot normal force.

Both take the robot's contact points (one p.getContactPoints call per physics step, shared
through World.robot_contacts) and split them by link; contacts between two robot links
(self-collision) are ignored. Contact points are those of the last physics step.
"""

import dataclasses

from legbot.config import field
from legbot.errors import UserError
from legbot.readings import Reading
from legbot.sensors.base import Sensor, register
from legbot.sensors.frames import check_link


def resolve_links(robot_name, robot_links, links, suffix, where):
    """Robot link names to sense: ``links`` as given, or when empty every one of robot
    ``robot_name``'s ``robot_links`` whose name ends with ``suffix``; a UserError when a name is unknown or none
    is found or named twice."""
    if links:
        for i, link in enumerate(links):
            check_link(robot_links, link, f"{where}.links.{i}")
            if link in links[:i]:
                raise UserError(f"{where}.links.{i}: expected each link once, found {link!r} again")
        return tuple(links)
    found = tuple(name for name in robot_links if name.endswith(suffix))
    if not found:
        robot = f"robot {robot_name!r}" if robot_name else "the robot"
        raise UserError(f"{where}.links: {robot} has no link whose name ends with {suffix!r};"
                        f" list the links explicitly")
    return found


def normal_forces(world, links, index_to_link=None):
    """Per link name: normal forces (N) of its contact points with anything but the robot.

    ``index_to_link``: PyBullet link index -> name of ``links``, when the caller keeps one.
    """
    if index_to_link is None:
        index_to_link = {world.links[name]: name for name in links}
    forces = {name: [] for name in links}
    robot = world.robot_id
    for point in world.robot_contacts():
        name = index_to_link.get(point[3])
        if name is not None and point[2] != robot:
            forces[name].append(point[9])
    return forces


class _LinkContactSensor(Sensor):
    """A contact sensor on a set of robot links, chosen by ``params.links`` or ``params.suffix``."""

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        robot_name = world.card.name if world.card is not None else None
        self.links = resolve_links(robot_name, world.links, params.links, params.suffix,
                                   f"sensors.{name}")
        self._index_to_link = {world.links[link]: link for link in self.links}

    @classmethod
    def check(cls, name, params, robot_name, robot_links):
        """The contact links must exist (named) or be found by the suffix."""
        try:
            resolve_links(robot_name, robot_links, params.links, params.suffix, f"sensors.{name}")
        except UserError as exc:
            return list(exc.problems)
        return []

    def _forces(self):
        return normal_forces(self.world, self.links, self._index_to_link)


@register("tactile")
class Tactile(_LinkContactSensor):
    """Binary touch plates on robot links.

    A plate is touched when a contact point between its link and anything that is not the
    robot carries a normal force above min_force_n (contact points of the contact margin that
    carry no force do not count). values: {"touched": {link: bool}, "any": bool}.
    """

    device_rate_hz = 1000.0  # a touch switch polled at 1 kHz (read every physics step)

    @dataclasses.dataclass(frozen=True)
    class Params:
        links: tuple[str, ...] = field((), doc="plate link names; empty: every link whose name"
                                       " ends with `suffix`")
        suffix: str = field("_tactile", doc="name ending of plate links when links is empty")
        min_force_n: float = field(0.0, doc="normal force a contact must exceed to register",
                                   unit="N", min=0.0)

    def read(self, t):
        """Which plates are touched at time ``t`` (s)."""
        robot, index_to_link, threshold = self.world.robot_id, self._index_to_link, self.params.min_force_n
        pressed = {index_to_link.get(point[3]) for point in self.world.robot_contacts()
                   if point[9] > threshold and point[2] != robot}
        touched = {link: link in pressed for link in self.links}
        return Reading(self.name, self.kind, t, {"touched": touched, "any": any(touched.values())})


@register("foot_contact")
class FootContact(_LinkContactSensor):
    """Per-foot normal force sensors.

    force: the sum of the normal forces (N) of the foot link's contact points with anything
    but the robot, plus Gaussian noise, clipped at 0. in_contact: that force exceeds
    contact_threshold_n. values: {"force": {link: N}, "in_contact": {link: bool}}.
    """

    device_rate_hz = 1000.0  # foot force sensors on a 1 kHz bus (read every physics step)

    @dataclasses.dataclass(frozen=True)
    class Params:
        links: tuple[str, ...] = field((), doc="foot link names; empty: every link whose name"
                                       " ends with `suffix`")
        suffix: str = field("_foot", doc="name ending of foot links when links is empty")
        force_noise_std_n: float = field(0.5, doc="std of Gaussian noise on each foot force",
                                         unit="N", min=0.0)
        contact_threshold_n: float = field(1.0, doc="force above which a foot is in contact",
                                           unit="N", min=0.0)

    def read(self, t):
        """Foot normal forces (N) at time ``t`` (s)."""
        forces = self._forces()
        noise = self.rng.normal(0.0, self.params.force_noise_std_n, len(self.links)).tolist()  # floats: same sums
        force = {link: float(max(0.0, sum(forces[link]) + n)) for link, n in zip(self.links, noise)}
        in_contact = {link: f > self.params.contact_threshold_n for link, f in force.items()}
        return Reading(self.name, self.kind, t, {"force": force, "in_contact": in_contact})
