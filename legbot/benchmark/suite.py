"""Benchmark suite files: which methods, robots, courses and seeds, and at which scale.

A suite file (scenarios/benchmark/suite.yaml) names methods of the catalogue
(legbot.benchmark.methods), robot cards, courses (files ``<courses_dir>/<name>.yaml``,
legbot.benchmark.courses), the seeds every cell runs, and the scale: ``relative`` sizes every
course to each robot's own lengths; ``absolute`` plays every course at the same metres
(``units_m``: metres per course unit, one number for every unit or a mapping unit -> m;
a course unit the mapping does not name falls back to its ``"*"`` entry).
Bad input is one line naming the file, the field and what was expected (UserError, exit 2).
"""

import dataclasses
import math
import pathlib
import re

from legbot import config
from legbot.config import MAX_DURATION_S, MIN_RATE_HZ, PERIOD_LIMIT_DOC, field
from legbot.errors import UserError
from legbot.scenario import NAME_PATTERN, Recording
from legbot.sweep import MAX_RUNS
from legbot.yamlio import file_problem, load_yaml

SCALES = ("relative", "absolute")
NAME_CHARS = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]*")  # those of a scenario name (legbot.scenario)


@dataclasses.dataclass(frozen=True)
class Duration:
    """Time limit of a cell: ``factor`` x goal distance / the method's nominal speed on the robot,
    clamped to [min_s, max_s]."""

    factor: float = field(3.0, doc="time limit as a multiple of the time the goal takes at the nominal speed",
                          gt=0)
    min_s: float = field(20.0, doc=f"shortest time limit, {PERIOD_LIMIT_DOC}", unit="s", gt=0, max=MAX_DURATION_S)
    max_s: float = field(600.0, doc=f"longest time limit, {PERIOD_LIMIT_DOC}", unit="s", gt=0, max=MAX_DURATION_S)


@dataclasses.dataclass(frozen=True)
class SuiteSpec:
    """The fields of a suite file."""

    name: str = field(doc="suite name, used in scenario and log names")
    methods: tuple[str, ...] = field(doc="methods of the catalogue (legbot.benchmark.methods)")
    robots: tuple[str, ...] = field(doc="robot card names; each needs a sensor kit robots/kits/<name>.yaml")
    courses: tuple[str, ...] = field(doc="course names: files <courses_dir>/<name>.yaml")
    seeds: tuple[int, ...] = field(doc="seeds every cell runs with", min=0)
    description: str = field("", doc="free text")
    scale: str = field("relative", doc="relative: each course sized to each robot; absolute: the same metres "
                                       "for every robot", choices=SCALES)
    courses_dir: str = field("courses", doc="directory of the course files, relative to the suite file")
    goal_scale: float = field(1.0, doc="multiplies every course's goal distance (a quick suite shortens them)",
                              gt=0)
    free_scale: float = field(1.0, doc="multiplies each course's free path, the run-up before its first obstacle "
                                       "and the run-out after its last, keeping the obstacles whole (a reduced "
                                       "run shortens these; goal_scale can cut obstacles off)", gt=0, max=1)
    min_free: float = field(1.0, doc="with free_scale: the shortest run-up and run-out, in the course's length "
                                     "unit (stance lengths on the shipped courses)", min=0)
    max_rate_hz: dict = field(doc="sensor type -> highest rate (Hz) of the kits' sensors of that type (a reduced "
                                  "run slows the image sensors), e.g. {camera: 5, tof: 10}", factory=dict)
    duration: Duration = field(doc="time limit of each cell", factory=Duration)
    recording: dict = field(doc="scenario `recording` fields given to every cell (e.g. transforms_rate_hz)",
                            factory=dict)
    start_jitter: float = field(0.0, doc="each seed starts the robot this far at most (uniform, either way) before "
                                         "or after the course's start along its path, in the course's length unit "
                                         "(stance lengths on the shipped courses): the gait meets the obstacles "
                                         "in another phase, so seeds differ on fixed courses too", min=0)
    unread_sensors: str = field("simulate", doc="simulate: every cell carries its robot's whole sensor kit; skip: "
                                                "the kit's sensors of kinds the method never reads (and the "
                                                "metrics do not need) are switched off (`enabled: false`): the "
                                                "same runs at a fraction of the CPU", choices=("simulate", "skip"))
    keep_logs: str = field("all", doc="all: keep every run's log; representative: per cell only the logs of the "
                                      "lowest seed that succeeded and the lowest that did not (the report links "
                                      "one of them), the others leave their analysis and metrics "
                                      "(legbot.benchmark.logs)", choices=("all", "representative"))


@dataclasses.dataclass(frozen=True)
class Cell:
    """One (method, robot, course) combination of a suite."""

    method: str
    robot: str
    course: str

    @property
    def key(self):
        """'method/robot/course', a name for tables and directories."""
        return f"{self.method}/{self.robot}/{self.course}"


@dataclasses.dataclass(frozen=True)
class Suite:
    """A loaded, checked suite. ``path`` is the suite file; ``units_m`` a mapping unit -> m (absolute
    scale; a single number becomes ``{"*": number}``) or None."""

    path: pathlib.Path
    name: str
    methods: tuple
    robots: tuple
    courses: tuple
    seeds: tuple
    scale: str
    units_m: dict | None
    courses_dir: pathlib.Path
    goal_scale: float
    duration: Duration
    recording: dict
    description: str = ""
    free_scale: float = 1.0
    min_free: float = 1.0
    max_rate_hz: dict = dataclasses.field(default_factory=dict)
    keep_logs: str = "all"
    unread_sensors: str = "simulate"
    start_jitter: float = 0.0

    def cells(self):
        """Every (method, robot, course) Cell, methods outermost, then robots, then courses."""
        return [Cell(m, r, c) for m in self.methods for r in self.robots for c in self.courses]

    @property
    def baseline(self):
        """The blind baseline method's name."""
        from legbot.benchmark.methods import BASELINE

        return BASELINE

    def paper_courses(self, method):
        """Courses of this suite whose obstacle kinds ``method``'s paper crossed (empty for the baseline)."""
        from legbot.benchmark.methods import METHODS

        return tuple(c for c in METHODS.get(method).paper_courses if c in self.courses)

    def course_path(self, course):
        """The file of course ``course``."""
        return self.courses_dir / f"{course}.yaml"


def _metres(value):
    """Whether ``value`` is a finite number of metres > 0 (a YAML .nan or .inf is not)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value < math.inf


def _units(value, where):
    if value is None:
        return None
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not _metres(value):
            raise UserError(f"{where}: expected metres > 0, found {value!r}")
        return {"*": float(value)}
    if isinstance(value, dict) and all(_metres(v) for v in value.values()):
        return {str(k): float(v) for k, v in value.items()}
    raise UserError(f"{where}: expected metres per course unit, a number > 0 or a mapping unit -> metres > 0")


def _courses_dir(path, name, where):
    """The absolute directory ``name`` (relative to suite file ``path``); UserError (``where``:
    file and field) when it is no directory or no name the system can resolve."""
    try:
        courses_dir = (path.parent / name).resolve()
    except (OSError, RuntimeError, ValueError) as exc:  # RuntimeError: a symlink loop; ValueError: a NUL byte
        raise UserError(f"{where}: expected a directory of course files, found {name!r} ({exc})") from None
    if not courses_dir.is_dir():
        raise UserError(f"{where}: expected a directory of course files, found {name!r} "
                        f"({'not found' if not courses_dir.exists() else 'not a directory'}: {courses_dir})")
    return courses_dir


def load_suite(path):
    """The Suite of the file at ``path``; UserError (one line per problem) on bad input."""
    from legbot.benchmark.kits import kit_path
    from legbot.benchmark.methods import METHODS
    from legbot.robots import ROBOTS

    path = pathlib.Path(path)
    sourced = load_yaml(path, "benchmark suite fields")
    problems = config.Problems(locate=sourced.locate)
    data = dict(sourced.data) if isinstance(sourced.data, dict) else sourced.data
    units_m = data.pop("units_m", None) if isinstance(data, dict) else None  # a number or a mapping
    spec = config.build(SuiteSpec, data, (), problems)
    if spec is not None:  # the recording fields every cell's scenario gets, checked here to name this file
        config.build(Recording, spec.recording, ("recording",), problems)
    if problems.lines:
        raise UserError(problems.lines)
    where = lambda key: f"{sourced.locate((key,)) or path}: {key}"  # noqa: E731
    lines = []
    for key, names, known in (("methods", spec.methods, METHODS), ("robots", spec.robots, ROBOTS)):
        for name in names:
            if name not in known:
                lines.append(f"{where(key)}: unknown {key[:-1]} {name!r}{known.suggestion(name)}; expected one of "
                             f"{', '.join(known.names())}")
    for key, values in (("methods", spec.methods), ("robots", spec.robots), ("courses", spec.courses),
                        ("seeds", spec.seeds)):
        if not values:
            lines.append(f"{where(key)}: expected a non-empty list")
        elif len(set(values)) != len(values):
            lines.append(f"{where(key)}: expected each entry once, found {list(values)}")
    if len(spec.methods) * len(spec.robots) * len(spec.courses) * len(spec.seeds) > MAX_RUNS:
        lines.append(f"{where('seeds')}: expected at most {MAX_RUNS:,} runs (methods x robots x courses x seeds), "
                     f"found {len(spec.methods) * len(spec.robots) * len(spec.courses) * len(spec.seeds):,}")
    courses_dir = _courses_dir(path, spec.courses_dir, where("courses_dir"))
    for course in spec.courses:
        problem = file_problem(courses_dir / f"{course}.yaml")
        if problem is not None:
            lines.append(f"{where('courses')}: course {course!r}: {problem}: {courses_dir / course}.yaml")
    for robot in spec.robots:
        if robot in ROBOTS and not kit_path(robot).is_file():
            lines.append(f"{where('robots')}: robot {robot!r} has no sensor kit {kit_path(robot)}")
    if spec.scale == "absolute" and units_m is None:
        lines.append(f"{where('units_m')}: scale absolute needs units_m (metres per course unit)")
    if spec.scale == "relative" and units_m is not None:
        lines.append(f"{where('units_m')}: expected no units_m with scale relative (it sizes each course to "
                     f"each robot), found {units_m!r}; set scale: absolute to play the courses in metres")
    from legbot.sensors import SENSORS

    for kind, rate in spec.max_rate_hz.items():
        if kind not in SENSORS:
            lines.append(f"{where('max_rate_hz')}: unknown sensor type {kind!r}{SENSORS.suggestion(str(kind))}; "
                         f"expected one of {', '.join(SENSORS.names())}")
        elif isinstance(rate, bool) or not isinstance(rate, (int, float)) or not MIN_RATE_HZ <= rate < math.inf:
            lines.append(f"{where('max_rate_hz')}: {kind}: expected a finite rate in Hz >= {MIN_RATE_HZ:g} "
                         f"(one per {MAX_DURATION_S:,.0f} s, the longest run), found {rate!r}")
    if spec.duration.min_s > spec.duration.max_s:
        lines.append(f"{where('duration')}: expected min_s <= max_s")
    if lines:
        raise UserError(lines)
    suite = Suite(path=path, name=spec.name, methods=spec.methods, robots=spec.robots, courses=spec.courses,
                 seeds=spec.seeds, scale=spec.scale, units_m=_units(units_m, where("units_m")),
                 courses_dir=courses_dir, goal_scale=spec.goal_scale, duration=spec.duration,
                 recording=dict(spec.recording), description=spec.description, free_scale=spec.free_scale,
                 min_free=spec.min_free, max_rate_hz=dict(spec.max_rate_hz), keep_logs=spec.keep_logs,
                  unread_sensors=spec.unread_sensors, start_jitter=spec.start_jitter)
    _check_names(suite, where)
    return suite


def _check_names(suite, where):
    """UserError when the suite's name or a course name makes a cell's scenario (and log) name
    that a scenario refuses: the name starts every one of them, so it is blamed for the length."""
    from legbot.benchmark.cells import scenario_name

    for key, names in (("name", [suite.name]), ("courses", suite.courses)):
        for name in names:
            if not NAME_CHARS.fullmatch(name):
                raise UserError(f"{where(key)}: expected letters, digits, '.', '_', '+' or '-' (it is part of "
                                f"every cell's scenario and log name), found {name[:60]!r}")
    longest = max((scenario_name(suite, cell, seed) for cell in suite.cells() for seed in suite.seeds), key=len)
    if not NAME_PATTERN.fullmatch(longest):
        raise UserError(f"{where('name')}: too long: it makes the scenario name {longest[:60]!r}... of "
                        f"{len(longest)} characters; expected at most 100 in all")
