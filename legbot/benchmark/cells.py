"""One benchmark cell as a scenario: robot + its sensor kit + course + method.

``cell_scenario`` returns the scenario mapping (the shape a scenario YAML loads into) after it
passed the same checks as `legbot validate` (legbot.scenario.build_scenario and
legbot.preflight.check_runnable), or the one-line reason the method cannot run there: the first
problem the controller's parameter schema, its own check or its constructor reports, without
the file prefix. A problem of the robot card, its kit or the course is not a reason but a
UserError (a broken suite).
"""

import functools
import math
import re

import numpy as np

from legbot.benchmark.courses import check_units, course_lengths, load_course, shorten
from legbot.benchmark.kits import load_kit
from legbot.benchmark.methods import METHODS, within_limits
from legbot.errors import UserError
from legbot.methods.base import CONTROLLERS
from legbot.preflight import check_runnable
from legbot.robots import load_robot
from legbot.scenario import build_scenario

#: Defaults of every cell's termination: a fall ends the run, and a robot that makes no progress
#: for a long while is stuck (a method that stands still to scan or crawls turns this off).
TERMINATION = {"fall": True, "goal_reached": True, "stuck": True, "stuck_window_s": 20.0}

#: Sensor kinds the benchmark metrics read from every log (the cost of transport's torques and
#: joint velocities); the trajectory, contacts and status are recorded without sensors.
METRIC_SENSORS = ("joint_state",)


@functools.lru_cache(maxsize=None)
def _course(path):
    return load_course(path)


def scenario_name(suite, cell, seed):
    """The cell's scenario (and log) name: suite-method-robot-course-sSEED."""
    return f"{suite.name}-{cell.method}-{cell.robot}-{cell.course}-s{seed}"


def cell_source(suite, cell):
    """The name problems of a cell's scenario are reported under."""
    return f"{suite.path}[{cell.key}]"


def reason_line(problem, source):
    """A controller's problem line as a matrix reason: one line, without the scenario-file prefix."""
    line = problem.split("\n", 1)[0]
    line = line[len(source) + 2:] if line.startswith(f"{source}: ") else line
    return re.sub(r"\s+", " ", line).strip()


def cell_data(suite, cell, seed):
    """The scenario mapping of ``cell`` with ``seed``, unchecked; UserError for a bad course or kit."""
    method = METHODS.get(cell.method, where=f"{suite.path}: methods")
    card = load_robot(cell.robot)
    course = _course(suite.course_path(cell.course))
    check_units(suite, course)
    sensors = [dict(s, rate_hz=min(s["rate_hz"], suite.max_rate_hz[s.get("type")]))
               if s.get("type") in suite.max_rate_hz and "rate_hz" in s else s for s in load_kit(card.name)]
    lengths = course_lengths(suite, card)
    laid = course.instantiate(lengths, seed)
    if suite.free_scale != 1.0:
        laid = shorten(laid, suite.free_scale, suite.min_free * lengths[course.spec.units.length])
    goal = laid["goal"]
    goal["position"] = [round(goal["position"][0] * suite.goal_scale, 5), 0.0]
    start_x = round(start_offset(suite.start_jitter, seed) * lengths[course.spec.units.length], 4)
    params = within_limits(method.controller, method.params(card, sensors, laid))
    if suite.unread_sensors == "skip":
        sensors = switch_off_unread(sensors, CONTROLLERS.get(method.controller).read_sensors)
    speed = method.speed(card, params)
    d = suite.duration
    duration = min(d.max_s, max(d.min_s, d.factor * math.dist(goal["position"], (start_x, 0.0)) / speed))
    termination = dict(TERMINATION, **method.termination)
    return {"name": scenario_name(suite, cell, seed),
            "description": f"benchmark {suite.name}: method {cell.method} on robot {cell.robot}, course "
                           f"{cell.course} ({suite.scale} scale)",
            "seed": seed, "duration_s": round(duration, 1),
            "robot": {"name": card.name, "start": {"x": start_x, "y": 0.0, "yaw_deg": 0.0}},
            "terrain": {"type": "flat", "friction": 1.0},
            "goal": goal, "obstacles": laid["obstacles"],
            "controller": {"name": method.controller, "rate_hz": method.rate_hz, "params": params},
            "sensors": sensors, "termination": termination, "recording": dict(suite.recording)}


def _check_goal_away(suite, cell, data):
    """UserError when the goal of cell scenario ``data`` lies within its tolerance of the start:
    every run would succeed at once. The suite's goal_scale (or free_scale) is blamed when it
    shortens the course, else the course."""
    goal = data["goal"]
    distance = math.dist(goal["position"], (data["robot"]["start"]["x"], 0.0))
    if distance > goal["tolerance_m"]:
        return
    shortened = "goal_scale" if suite.goal_scale < 1 else "free_scale" if suite.free_scale < 1 else None
    where = f"{suite.path}: {shortened}" if shortened else f"{suite.course_path(cell.course)}: goal"
    raise UserError(f"{where}: expected a goal farther from the start than its tolerance, found {distance:.3g} m "
                    f"from the start with a tolerance of {goal['tolerance_m']:.3g} m (robot {cell.robot}): every "
                    f"run would succeed at once")


def start_offset(jitter, seed):
    """The start's offset along the path for ``seed``: uniform in [-jitter, jitter], in the
    course's length unit (0 when ``jitter`` is 0)."""
    if jitter == 0:
        return 0.0
    return float(np.random.default_rng([seed, 4217]).uniform(-jitter, jitter))


def switch_off_unread(sensors, read_kinds):
    """The sensor entries with ``enabled: false`` on those whose kind neither ``read_kinds`` (a
    controller's read_sensors; None: every kind) nor the metrics read. The others' noise stays
    the same: it is seeded by the position in the list (legbot.scenario.SensorSpec)."""
    if read_kinds is None:
        return sensors
    used = set(read_kinds) | set(METRIC_SENSORS)
    return [s if s.get("type") in used else dict(s, enabled=False) for s in sensors]


def cell_scenario(suite, cell, seed):
    """The checked scenario mapping of ``cell`` with ``seed``, or a one-line reason (str) why the
    method cannot run on that robot and course. A broken course, kit or suite is a UserError."""
    data = cell_data(suite, cell, seed)
    source = cell_source(suite, cell)
    try:
        scenario = build_scenario(data, source=source)
    except UserError as exc:  # parameters the controller refuses are a reason; anything else a broken suite
        if all(line.startswith("controller.") for line in exc.problems):
            return reason_line(exc.problems[0], source)
        raise UserError([_from_file(suite, cell, line) for line in exc.problems]) from None
    _check_goal_away(suite, cell, data)
    problems = CONTROLLERS.get(method_controller(cell)).check(scenario, load_robot(cell.robot))
    if problems:
        return reason_line(problems[0], source)
    check_runnable(scenario)  # the robot, its URDF and its kit: a problem here is a bug, a UserError
    return data


def _from_file(suite, cell, problem):
    """A problem of a cell's scenario with the file it comes from in front: the course file for
    its goal and obstacles (as laid out for the robot), else the suite file and the cell."""
    if problem.split(":", 1)[0].split(".", 1)[0] in ("goal", "obstacles"):
        return f"{suite.course_path(cell.course)}: {problem} (as laid out for robot {cell.robot})"
    return f"{cell_source(suite, cell)}: {problem}"


def method_controller(cell):
    """The registered controller name of ``cell``'s method."""
    return METHODS.get(cell.method).controller
