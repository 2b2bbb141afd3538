"""Scenario files: the typed schema, YAML loading with ``extends`` and ``--set`` overrides.

Units are SI (m, s, kg, rad inside); fields that a person writes in degrees end in ``_deg``.
World frame: x forward along the start heading of a zero-yaw start, y left, z up.
"""

import dataclasses
import math
import pathlib
import re

import yaml

from legbot import config
from legbot.config import MAX_DURATION_S, MIN_RATE_HZ, PERIOD_LIMIT_DOC, RATE_LIMIT_DOC, field
from legbot.errors import UserError
from legbot.terrain.obstacle_field import ObstacleField, generate as generate_obstacle_field
from legbot.yamlio import Sourced, deep_merge, file_problem, load_yaml, parse_value, set_path

OBSTACLE_TYPES = ("box", "ellipsoid", "cylinder")
# The name goes into the default log file name: no '/' (a path out of logs/), no '..', short.
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]{0,99}")
# A sensor's channels are /sensors/<name> and /sensors/<name>/<sub> and it is a /tf frame: without
# '/' no name can be another's sub-topic, and without '.' Foxglove message paths
# (/sensors/pose.linear_velocity) stay unambiguous.
SENSOR_NAME_PATTERN = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_-]{0,63}")
MAX_EXTENDS = 32  # files in one extends chain
MAX_OVERRIDE_PATH = 200  # characters of a --set dotted.path; the schema's longest is under 60
TERRAIN_TYPES = ("flat",)
# physics.timestep_s: 100 kHz to 20 Hz. Below 1e-5 s a run simulates next to nothing per second of
# wall time (1e-300 s never ends); the upper bound keeps contacts stable.
TIMESTEP_RANGE_S = (1e-5, 0.05)
WORLD_HALF_M = 1000.0  # positions and sizes within 1 km of the origin (1e300 m overflowed analyze)


@dataclasses.dataclass(frozen=True)
class Physics:
    timestep_s: float = field(1 / 240, doc="fixed physics time step, 1e-05 to 0.05 s (a smaller step makes a run "
                                           "take minutes per simulated second)", unit="s", gt=0,
                              min=TIMESTEP_RANGE_S[0], max=TIMESTEP_RANGE_S[1])
    solver_iterations: int = field(50, doc="PyBullet constraint-solver iterations per step", min=1, max=1000)
    gravity_mps2: float = field(9.81, doc="gravity magnitude, acting along -z, at most 100 (10 g)", unit="m/s^2",
                                min=0, max=100)


@dataclasses.dataclass(frozen=True)
class Start:
    x: float = field(0.0, doc="start position x (forward), within 1 km of the origin", unit="m",
                     min=-WORLD_HALF_M, max=WORLD_HALF_M)
    y: float = field(0.0, doc="start position y (left), within 1 km of the origin", unit="m",
                     min=-WORLD_HALF_M, max=WORLD_HALF_M)
    yaw_deg: float = field(0.0, doc="start heading, counter-clockwise from +x", unit="deg", min=-360, max=360)


@dataclasses.dataclass(frozen=True)
class Robot:
    name: str = field(doc="a robot card name from robots/ (see `legbot list robots`) or a path to a card .yaml")
    start: Start = field(doc="start pose on the ground", factory=Start)


@dataclasses.dataclass(frozen=True)
class Terrain:
    type: str = field("flat", doc="ground model", choices=TERRAIN_TYPES)
    friction: float = field(1.0, doc="lateral friction coefficient of the ground", min=0)
    restitution: float = field(0.0, doc="ground restitution (bounciness)", min=0, max=1)


@dataclasses.dataclass(frozen=True)
class Obstacle:
    type: str = field(doc="shape", choices=OBSTACLE_TYPES)
    position: tuple[float, float] = field(doc="centre of the footprint [x, y] in the world frame, within 1 km of "
                                              "the origin", unit="m", min=-WORLD_HALF_M, max=WORLD_HALF_M)
    size: tuple[float, float, float] = field(
        doc="full extents [length x, width y, height z], each at most 1 km; a cylinder needs length == width (its "
            "diameter)", unit="m", gt=0, max=WORLD_HALF_M)
    yaw_deg: float = field(0.0, doc="rotation about z", unit="deg", min=-360, max=360)
    z: float | None = field(None, doc="centre height, within 1 km of the ground; default: resting on the ground "
                                      "(height / 2)", unit="m", min=-WORLD_HALF_M, max=WORLD_HALF_M)
    mass_kg: float = field(0.0, doc="mass; 0 makes the obstacle fixed", unit="kg", min=0)
    friction: float = field(0.8, doc="lateral friction coefficient", min=0)
    color: tuple[float, float, float, float] = field((0.8, 0.3, 0.2, 1.0), doc="RGBA, each 0..1", min=0, max=1)
    appear_at_s: float | None = field(None, doc="a sudden obstacle: absent until this simulated time, then in "
                                             f"place (and in /scene from then on), {PERIOD_LIMIT_DOC}; null: there "
                                             "from the start", unit="s", min=0, max=MAX_DURATION_S)

    def __post_init__(self):
        if self.type == "cylinder" and self.size and self.size[0] != self.size[1]:
            raise ValueError(f"expected a cylinder with size[0] == size[1] (its diameter), found {list(self.size)}")

    @property
    def center_z(self):
        """Centre height (m): ``z`` if given, else resting on the ground."""
        return self.size[2] / 2 if self.z is None else self.z


@dataclasses.dataclass(frozen=True)
class SensorSpec:
    """A sensor entry; ``params`` holds the validated type-specific fields."""

    name: str = field(doc="unique sensor name: letters, digits, _ or -, at most 64; its channels are "
                          "/sensors/<name> and /sensors/<name>/<image, depth, ...>")
    type: str = field(doc="sensor type (see `legbot list sensors`)")
    link: str = field("base", doc="robot link the sensor is mounted on")
    xyz: tuple[float, float, float] = field((0.0, 0.0, 0.0), doc="mount offset in the link frame, each at most "
                                                                 "100 m", unit="m", min=-100, max=100)
    rpy_deg: tuple[float, float, float] = field((0.0, 0.0, 0.0), doc="mount rotation roll, pitch, yaw",
                                                unit="deg")
    rate_hz: float | None = field(None, doc=f"sampling rate, {RATE_LIMIT_DOC}; the physics rate must be a whole "
                                            "multiple of it. Default: the real device's rate (see each type below), "
                                            "lowered to the nearest rate that divides the physics rate", unit="Hz",
                                  min=MIN_RATE_HZ, shown_default="the device's")
    enabled: bool = field(True, doc="false: the sensor is neither simulated nor logged, but keeps its place in the "
                                    "list, so every other sensor's noise stays the same (each sensor's noise is "
                                    "seeded by the scenario seed and its position in the list)")
    params: object = dataclasses.field(default=None, metadata={"doc": "the type's fields (set by the loader)"})
    position: int = dataclasses.field(default=0, metadata={"doc": "its index in the sensors list (set by the loader)"})


SENSOR_COMMON_KEYS = tuple(f.name for f in dataclasses.fields(SensorSpec) if f.name not in ("params", "position"))


@dataclasses.dataclass(frozen=True)
class ControllerSpec:
    name: str = field(doc="registered controller (see `legbot list controllers`)")
    rate_hz: float = field(120.0, doc=f"control rate, {RATE_LIMIT_DOC}; the physics rate must be a whole "
                                      "multiple of it", unit="Hz", min=MIN_RATE_HZ)
    params: dict = field(doc="controller parameters (see the controller's table in docs/scenario.md)",
                         factory=dict)


@dataclasses.dataclass(frozen=True)
class Goal:
    position: tuple[float, float] = field(doc="goal [x, y] in the world frame, within 1 km of the origin", unit="m",
                                          min=-WORLD_HALF_M, max=WORLD_HALF_M)
    tolerance_m: float = field(0.05, doc="radius within which the goal counts as reached, at most 1 km", unit="m",
                               gt=0, max=WORLD_HALF_M)


@dataclasses.dataclass(frozen=True)
class Termination:
    goal_reached: bool = field(True, doc="end the run (status goal) once the controller stops inside the goal "
                                         "tolerance")
    fall: bool = field(True, doc="end the run (status fall) on a fall")
    max_tilt_deg: float = field(60.0, doc="a fall: body roll or pitch beyond this", unit="deg", gt=0, max=180)
    min_height_fraction: float = field(0.35, doc="a fall: body height below this fraction of the robot's "
                                                 "standing height", min=0, max=1)
    stuck: bool = field(True, doc="end the run (status stuck) when the body stops making progress")
    stuck_window_s: float = field(20.0, doc=f"time window for the stuck test, {PERIOD_LIMIT_DOC}", unit="s", gt=0,
                                  max=MAX_DURATION_S)
    stuck_min_progress_m: float = field(0.005, doc="stuck: less horizontal displacement than this over the "
                                                   "window", unit="m", min=0)


@dataclasses.dataclass(frozen=True)
class Recording:
    transforms_rate_hz: float = field(30.0, doc=f"rate of /tf (all robot links), {RATE_LIMIT_DOC}", unit="Hz",
                                      min=MIN_RATE_HZ)
    pose_rate_hz: float = field(60.0, doc=f"rate of /robot/pose (ground-truth body pose used by analyze), "
                                          f"{RATE_LIMIT_DOC}", unit="Hz", min=MIN_RATE_HZ)
    chunk_size_bytes: int = field(65536, doc="MCAP chunk size; smaller loses less on a crash", unit="B",
                                  min=1024)
    jpeg_quality: int = field(90, doc="JPEG quality of camera images", min=1, max=100)
    timing: bool = field(False, doc="also log the wall-clock time of each controller step on /controller/timing "
                                    "(off by default: wall time differs between runs, the rest of a log does not)")


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str = field(doc="scenario name, used in the log file name: letters, digits, ., _, + or -, at most 100")
    robot: Robot = field(doc="which robot and where it starts")
    goal: Goal = field(doc="where the robot should end")
    controller: ControllerSpec | None = field(None, doc="which method drives the robot", required=True)
    seed: int = field(0, doc="seed of every random draw: sensor noise and the generated obstacle field "
                             "(see \"The seed\" below)", min=0)
    duration_s: float = field(60.0, doc=f"time limit (status timeout when reached), {PERIOD_LIMIT_DOC}, and at "
                              "least one physics step", unit="s",
                              gt=0, max=MAX_DURATION_S)
    description: str = field("", doc="free text")
    physics: Physics = field(doc="physics settings", factory=Physics)
    terrain: Terrain = field(doc="ground", factory=Terrain)
    obstacles: tuple[Obstacle, ...] = field(doc="obstacles (see the obstacle fields below)", factory=tuple)
    obstacle_field: ObstacleField | None = field(
        None, doc="a generated field of ellipsoid obstacles along the start heading (hexapod paper sec. 2.2), "
                  "drawn from the seed and added to `obstacles`")
    sensors: tuple[SensorSpec, ...] = field(doc="sensors (see the sensor fields below)", factory=tuple)
    termination: Termination = field(doc="when a run ends besides the time limit", factory=Termination)
    recording: Recording = field(doc="what goes into the MCAP log", factory=Recording)
    source: str = dataclasses.field(default="", metadata={"doc": "the scenario file (set by the loader)"},
                                    init=False, compare=False)
    resolved_yaml: str = dataclasses.field(default="", metadata={"doc": "YAML as resolved"}, init=False,
                                           compare=False)

    def sensor(self, name):
        """The SensorSpec called ``name``."""
        return next(s for s in self.sensors if s.name == name)


def _check_scenario_keys(sourced):
    """A UserError for a mapping with no scenario field at all (e.g. /etc/passwd): one line
    instead of an unknown key per line of the file, and none of its content shown."""
    known = [f.name for f in dataclasses.fields(Scenario) if f.init] + ["extends"]
    if sourced.data and not any(key in known for key in sourced.data):
        raise UserError(f"{sourced.locate(())}: expected a mapping of scenario fields ({', '.join(known[:4])}, "
                        f"...), found none of them among its {len(sourced.data)} keys")


def _load_part(path, via):
    """One file of an extends chain; a problem with the file as a whole is one line, after
    ``via`` (the 'file:line: extends' that named it) for a base file."""
    try:
        sourced = load_yaml(path)
        _check_scenario_keys(sourced)
    except UserError as exc:
        raise UserError([f"{via}: {line}" for line in exc.problems] if via else exc.problems) from None
    return sourced


def _resolve_extends(path, seen=(), via=None):
    """Load ``path`` and the chain of files it ``extends``, merged base-first; ``via`` is the
    'file:line: extends' that named a base file."""
    path = pathlib.Path(path)
    sourced = _load_part(path, via)
    identity = path.resolve()  # a regular file was read from it: no symlink loop
    if identity in seen:
        raise UserError(f"{path}: extends: the chain of files extends itself")
    if len(seen) >= MAX_EXTENDS:
        raise UserError(f"{path}: extends: a chain of more than {MAX_EXTENDS} files")
    data = dict(sourced.data)
    base_name = data.pop("extends", None)
    if base_name is None:
        return Sourced(data, sourced.lines)
    at = f"{sourced.locate(('extends',))}: extends"
    if not isinstance(base_name, str):
        raise UserError(f"{at}: expected a file name, found {base_name!r}")
    base_path = path.parent / base_name
    problem = file_problem(base_path)
    if problem is not None:
        raise UserError(f"{at}: {problem}: {base_path}")
    base = _resolve_extends(base_path, seen + (identity,), via=at)
    lines = dict(base.lines)
    lines.update(sourced.lines)
    return Sourced(deep_merge(base.data, data), lines)


def scenario_data(path):
    """The mapping of scenario file ``path`` with its ``extends`` chain merged (before overrides)."""
    return _resolve_extends(path).data


def parse_override(text):
    """Split a ``dotted.path=value`` override; the value is read as YAML (numbers, lists, ...)."""
    printable = text.encode("utf-8", "backslashreplace").decode("utf-8")  # an undecodable argv byte: \udcff
    shown = printable if len(printable) <= 80 else f"{printable[:77]}..."  # a hostile value stays one short line
    if printable != text:
        raise UserError(f"--set {shown}: expected UTF-8 text, found a byte that is not UTF-8")
    if "=" not in text:
        raise UserError(f"--set {shown}: expected dotted.path=value")
    key, raw = text.split("=", 1)
    if len(key.strip()) > MAX_OVERRIDE_PATH:
        raise UserError(f"--set {shown}: expected a dotted.path of at most {MAX_OVERRIDE_PATH} characters")
    return key.strip(), parse_value(raw, f"--set {shown}")


def _blame_override(lines, path, origin):
    """Point ``lines`` (path -> 'file:line') at ``origin`` for ``path`` and everything it replaced
    or created, so that a problem there names the option, not a line of the file."""
    for known in [k for k in lines if k[:len(path)] == path]:
        del lines[known]
    for depth in range(1, len(path) + 1):
        lines.setdefault(path[:depth], origin)


def _usable_timestep(physics):
    """``physics.timestep_s`` when it is within its range, else None (it has its own problem line)."""
    timestep_s = physics.timestep_s if physics is not None else None
    if timestep_s is None or not TIMESTEP_RANGE_S[0] <= timestep_s <= TIMESTEP_RANGE_S[1]:
        return None
    return timestep_s


def _rate_check(problems, path, rate_hz, timestep_s):
    if rate_hz is None or timestep_s is None or rate_hz < MIN_RATE_HZ:
        return  # the invalid value has its own problem line
    steps = 1.0 / (rate_hz * timestep_s)  # physics steps per sample
    if steps < 1 - 1e-9 or abs(steps - round(steps)) > 1e-6:
        physics_hz = 1.0 / timestep_s
        whole = [physics_hz / k for k in range(1, 25) if abs(physics_hz / k - round(physics_hz / k)) < 1e-9]
        examples = ", ".join(f"{d:g}" for d in whole[:8]) or f"{physics_hz:g}"
        problems.add(path, f"expected a rate that divides the physics rate {physics_hz:g} Hz "
                           f"(e.g. {examples}), found {rate_hz:g}")


def default_rate(device_rate_hz, timestep_s):
    """The highest rate (Hz) at or below ``device_rate_hz`` that divides the physics rate."""
    physics_hz = 1.0 / timestep_s
    return physics_hz / math.ceil(physics_hz / device_rate_hz - 1e-9)


def _type_fields(params_cls, rest, path, problems):
    """The entries of ``rest`` that are fields of ``params_cls``; each other key is a problem
    that lists every key a sensor entry takes (body_pose's Params alone takes none)."""
    own = [f.name for f in dataclasses.fields(params_cls)]
    for key in rest:
        if key not in own:
            problems.add(path + (key,), config.unknown_key_message(key, list(SENSOR_COMMON_KEYS) + own))
    return {k: v for k, v in rest.items() if k in own}


def _build_sensors(raw, problems, timestep_s):
    from legbot.sensors.base import SENSORS  # registry filled by importing legbot.sensors
    import legbot.sensors  # noqa: F401

    if raw is None:
        return ()
    if not isinstance(raw, list):
        problems.add(("sensors",), f"expected a list of sensors, found {raw!r}")
        return ()
    specs, names = [], set()
    for i, entry in enumerate(raw):
        path = ("sensors", i)
        if not isinstance(entry, dict):
            problems.add(path, "expected a mapping with name, type and the type's fields")
            continue
        common = {k: v for k, v in entry.items() if k in SENSOR_COMMON_KEYS}
        rest = {k: v for k, v in entry.items() if k not in SENSOR_COMMON_KEYS}
        spec = config.build(SensorSpec, common, path, problems)
        sensor_type = entry.get("type")
        if sensor_type is not None and sensor_type not in SENSORS:
            problems.add(path + ("type",), f"unknown sensor type {sensor_type!r}{SENSORS.suggestion(sensor_type)}; "
                                           f"expected one of {', '.join(SENSORS.names())}")
            continue
        if spec is None or sensor_type is None:
            continue
        if spec.name is not None and not SENSOR_NAME_PATTERN.fullmatch(spec.name):
            problems.add(path + ("name",), f"expected letters, digits, '_' or '-' (at most 64; it names the "
                                           f"channels /sensors/<name>/...), found {spec.name[:60]!r}")
        elif spec.name in names:
            problems.add(path + ("name",), f"sensor name {spec.name!r} is used twice")
        names.add(spec.name)
        sensor_cls = SENSORS.get(sensor_type)
        params = config.build(sensor_cls.Params, _type_fields(sensor_cls.Params, rest, path, problems), path,
                              problems)
        rate = spec.rate_hz if spec.rate_hz is not None else default_rate(sensor_cls.device_rate_hz, timestep_s)
        if spec.enabled:
            specs.append(dataclasses.replace(spec, params=params, rate_hz=rate, position=i))
    return tuple(specs)


def _build_controller(raw, problems):
    from legbot.methods.base import CONTROLLERS
    import legbot.methods  # noqa: F401

    spec = config.build(ControllerSpec, raw, ("controller",), problems)
    if spec is None or spec.name is None:
        return spec
    if spec.name not in CONTROLLERS:
        problems.add(("controller", "name"), f"unknown controller {spec.name!r}{CONTROLLERS.suggestion(spec.name)}; "
                                             f"expected one of {', '.join(CONTROLLERS.names())}")
        return spec
    params = config.build(CONTROLLERS.get(spec.name).Params, spec.params, ("controller", "params"), problems)
    return dataclasses.replace(spec, params=params)


def _check_robot(robot, problems, base_dir):
    from legbot.robots import ROBOTS

    if robot is None or robot.name is None:
        return
    if robot.name in ROBOTS:
        return
    if robot.name.endswith((".yaml", ".yml")):
        problem = file_problem(base_dir / robot.name)
        if problem is not None:
            problems.add(("robot", "name"), f"robot card: {problem}: {base_dir / robot.name}")
        return
    problems.add(("robot", "name"), f"unknown robot {robot.name!r}{ROBOTS.suggestion(robot.name)}; "
                                    f"expected one of {', '.join(ROBOTS.names())} or a card .yaml path")


def _with_generated_obstacles(scenario, problems):
    """The scenario with its obstacle field's ellipsoids appended to ``obstacles``."""
    start = scenario.robot.start
    generated = generate_obstacle_field(scenario.obstacle_field, (start.x, start.y), math.radians(start.yaw_deg),
                                        scenario.seed)
    extra = config.convert(tuple[Obstacle, ...], generated, ("obstacle_field",), problems)
    return dataclasses.replace(scenario, obstacles=scenario.obstacles + (extra or ()))


def robot_names():
    """Names of the registered robot cards."""
    from legbot.robots import ROBOTS

    return ROBOTS.names()


def build_scenario(data, source="<scenario>", locate=None, base_dir=None, generate=True):
    """A validated Scenario from plain data; a UserError listing every problem, one per line.

    ``generate=False`` leaves the obstacle field undrawn (a check of the fields alone)."""
    problems = config.Problems(locate)
    raw = dict(data)
    sensors_raw = raw.pop("sensors", None)
    controller_raw = raw.pop("controller", None)
    scenario = config.build(Scenario, raw, (), problems)
    dt = _usable_timestep(scenario.physics if scenario is not None else None)
    sensors = _build_sensors(sensors_raw, problems, dt or Physics().timestep_s)
    if controller_raw is None:
        problems.add(("controller",), "required field missing; expected a mapping with name and params")
        controller = None
    else:
        controller = _build_controller(controller_raw, problems)
    if scenario is not None:
        if scenario.name is not None and not NAME_PATTERN.fullmatch(scenario.name):
            problems.add(("name",), f"expected letters, digits, '.', '_', '+' or '-' (at most 100; the log file "
                                    f"is named after it), found {scenario.name[:60]!r}")
        _check_robot(scenario.robot, problems, pathlib.Path(base_dir or "."))
        if dt is not None and scenario.duration_s is not None and 0 < scenario.duration_s < dt:
            problems.add(("duration_s",), f"expected at least one physics step ({dt:g} s), found "
                                          f"{scenario.duration_s:g} s (the run would record nothing)")
        if controller is not None:
            _rate_check(problems, ("controller", "rate_hz"), controller.rate_hz, dt)
        for spec in sensors:
            _rate_check(problems, ("sensors", spec.position, "rate_hz"), spec.rate_hz, dt)
    if problems.lines:
        raise UserError(problems.lines)
    if scenario.obstacle_field is not None and generate:
        scenario = _with_generated_obstacles(scenario, problems)
        if problems.lines:
            raise UserError(problems.lines)
    robot = scenario.robot
    if robot.name not in robot_names():
        robot = dataclasses.replace(robot, name=str((pathlib.Path(base_dir or ".") / robot.name).resolve()))
    scenario = dataclasses.replace(scenario, robot=robot, sensors=sensors, controller=controller)
    object.__setattr__(scenario, "source", source)
    object.__setattr__(scenario, "resolved_yaml", yaml.safe_dump(data, sort_keys=False))
    return scenario


def load_scenario(path, overrides=(), seed=None, generate=True):
    """Load, merge (``extends``), override (``--set`` strings) and validate a scenario file.

    ``seed`` replaces the file's seed when given. ``generate=False`` skips drawing the obstacle
    field (a sweep checks its runs that way before the first). Raises UserError with one line
    per problem.
    """
    path = pathlib.Path(path)
    sourced = _resolve_extends(path)
    data = sourced.data
    for text in overrides:
        key, value = parse_override(text)
        _blame_override(sourced.lines, set_path(data, key, value, f"--set {key}"), f"--set {key}")
    if seed is not None:
        data["seed"] = seed
        _blame_override(sourced.lines, ("seed",), "--seed")
    return build_scenario(data, source=str(path), locate=sourced.locate, base_dir=path.parent, generate=generate)


def goal_distance(scenario):
    """Straight-line distance (m) from the start to the goal."""
    start = scenario.robot.start
    return math.hypot(scenario.goal.position[0] - start.x, scenario.goal.position[1] - start.y)
