"""The controller interface: a method sees readings and returns commands and decisions.

A controller never calls PyBullet. The step loop calls ``step`` at the controller's rate with
the latest reading of every sensor; the returned Command's joint targets are applied with
position control until the next call; wheel speeds (if the robot has wheels) with velocity control.
"""

import abc
import dataclasses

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
    ``wheel_velocities``: wheel joint name -> target speed (rad/s) for the robot's velocity-
    controlled wheels (legbot.sim.wheels); a wheel never named keeps its last target (0 at start).
    """

    joint_positions: dict
    decisions: list = dataclasses.field(default_factory=list)
    state: dict = dataclasses.field(default_factory=dict)
    finished: bool = False
    perception: list = dataclasses.field(default_factory=list)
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


class Controller(abc.ABC):
    """Base class of registered controllers.

    Subclasses set ``Params`` (a frozen config dataclass, see legbot.config) and
    ``required_sensors`` (sensor kinds the controller reads), and implement ``step``.
    """

    Params = None
    required_sensors = ()

    def __init__(self, params, robot, context):
        self.params = params
        self.robot = robot
        self.context = context

    @abc.abstractmethod
    def step(self, t, readings):
        """Return the Command for simulation time ``t`` given name -> Reading ``readings``."""
