"""The sensor interface: a sensor samples the world at its own rate and returns a Reading."""

import abc
import dataclasses

from legbot.registry import Registry

SENSORS = Registry("sensor")


@dataclasses.dataclass(frozen=True)
class Mount:
    """Where a sensor sits: a robot link and a pose offset in that link's frame (m, rad)."""

    link: str
    xyz: tuple
    rpy: tuple


class Sensor(abc.ABC):
    """Base class of registered sensors.

    Subclasses set ``Params`` (a frozen config dataclass with the type-specific fields) and
    implement ``read``; the ``register`` decorator sets ``kind``, the registered type name.
    ``world`` is a legbot.sim.world.World; ``rng`` a numpy Generator seeded from the scenario
    seed, to be used for every noise draw.
    """

    Params = None
    kind = None
    #: The real device's sampling rate (Hz), the default of a scenario's ``rate_hz``.
    device_rate_hz = 60.0

    @classmethod
    def load(cls, params):
        """Work per sample for the cost estimate: {"rays": rays cast, "pixels": pixels rendered}."""
        return {}

    def __init__(self, name, params, mount, world, rng):
        self.name = name
        self.params = params
        self.mount = mount
        self.world = world
        self.rng = rng

    @classmethod
    def check(cls, name, params, robot_name, robot_links):
        """Problems (one line each) that would stop sensor ``name`` with ``params`` from being
        built on robot ``robot_name`` with link names ``robot_links``; checked before any world
        exists."""
        return []

    @abc.abstractmethod
    def read(self, t):
        """Sample the sensor at simulation time ``t`` (s) and return a legbot.readings.Reading."""


def register(kind):
    """Class decorator: register a Sensor subclass in SENSORS under ``kind`` and set its ``kind``."""
    def decorator(cls):
        cls.kind = kind
        return SENSORS.register(kind, cls)
    return decorator
