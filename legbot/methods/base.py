"""The controller interface: a method sees readings and returns commands and decisions.

A controller never calls PyBullet. The step loop calls ``step`` at the controller's rate with
the latest reading of every sensor; the returned Command's joint targets are applied with
position control until the next call; wheel speeds (if the robot has wheels) with velocity control.
"""

import abc
import dataclasses
import math

from legbot.errors import UserError
from legbot.registry import Registry

CONTROLLERS = Registry("controller")


@dataclasses.dataclass
class Command:
    """What a controller asks for at one control step.

    ``joint_positions``: joint name -> target angle (rad). ``decisions``: events worth logging,
    each a dict with at least ``kind`` (e.g. a gait switch or an action selection).
    ``state``: a small dict logged every control step (phase, step index, ...).
    ``finished``: the controller has completed its plan (an open-loop walk of N steps); the run
    then ends with status ``finished`` (or ``goal`` if the goal is reached).
    ``perception``: Readings the controller derived from its sensors (an obstacle measurement
    with its binarised image, say); they are recorded like sensor readings, on
    /sensors/<reading.sensor>.
    ``estimates``: obstacles the method estimated, dicts of the /perception/obstacle_estimates
    shape (docs/channels.md, "Obstacle estimates"); `legbot analyze` scores them against
    /scene as ``estimation``.
    ``wheel_velocities``: wheel joint name -> target speed (rad/s) for the robot's velocity-
    controlled wheels (legbot.sim.wheels); a wheel never named keeps its last target (0 at start).
    """

    joint_positions: dict
    decisions: list = dataclasses.field(default_factory=list)
    state: dict = dataclasses.field(default_factory=dict)
    finished: bool = False
    perception: list = dataclasses.field(default_factory=list)
    estimates: list = dataclasses.field(default_factory=list)
    wheel_velocities: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class ControlContext:
    """What a controller knows about the task before the run starts.

    Poses are in the world frame: x forward along the start heading, y left, z up; yaw in rad.
    """

    start_xy: tuple
    start_yaw: float
    goal_xy: tuple
    goal_tolerance_m: float
    control_dt: float
    seed: int

    @classmethod
    def of(cls, scenario):
        """The context of a legbot.scenario.Scenario."""
        start = scenario.robot.start
        return cls(start_xy=(start.x, start.y), start_yaw=math.radians(start.yaw_deg),
                   goal_xy=tuple(scenario.goal.position), goal_tolerance_m=scenario.goal.tolerance_m,
                   control_dt=1.0 / scenario.controller.rate_hz, seed=scenario.seed)


class Controller(abc.ABC):
    """Base class of registered controllers.

    Subclasses set ``Params`` (a frozen config dataclass, see legbot.config),
    ``required_sensors`` (sensor kinds the controller cannot run without) and ``read_sensors``
    (every kind ``step`` may read, the required ones included; None: any), and implement ``step``. The
    constructor raises UserError for a robot or parameters the method cannot work with; it
    must not call PyBullet, so that ``check`` (what `legbot validate` and `legbot run` test
    before building the world) can construct it. Override ``check`` for what only the
    scenario shows (e.g. a parameter naming a sensor), and ``derived_channels`` when ``step``
    returns Command.perception readings.
    """

    Params = None
    required_sensors = ()
    read_sensors = None

    @classmethod
    def derived_channels(cls, params, robot):
        """The sensor names of the Command.perception readings ``step`` may return with
        ``params`` on ``robot``: each is recorded on /sensors/<name>, so no sensor may have it."""
        return ()

    @classmethod
    def check(cls, scenario, robot):
        """Problems (one line each) that would stop this controller from running ``scenario``
        on ``robot`` (a RobotCard): a sensor named like a derived channel, missing sensor kinds,
        then whatever the constructor refuses."""
        channels = set(cls.derived_channels(scenario.controller.params, robot))
        problems = [f"{scenario.source}: sensors.{s.position}.name: expected a name other than {s.name!r}, the "
                    f"channel /sensors/{s.name} where controller {scenario.controller.name!r} records what it "
                    f"derives" for s in scenario.sensors if s.name in channels]
        kinds = {s.type for s in scenario.sensors}
        missing = [k for k in cls.required_sensors if k not in kinds]
        if missing:
            return problems + [f"{scenario.source}: sensors: controller {scenario.controller.name!r} needs sensors "
                               f"of type {', '.join(missing)}; add them to the sensors list"]
        try:
            cls(scenario.controller.params, robot, ControlContext.of(scenario))
        except UserError as exc:
            return problems + [f"{scenario.source}: {line}" for line in exc.problems]
        return problems

    def __init__(self, params, robot, context):
        self.params = params
        self.robot = robot
        self.context = context

    @abc.abstractmethod
    def step(self, t, readings):
        """Return the Command for simulation time ``t`` given name -> Reading ``readings``."""
