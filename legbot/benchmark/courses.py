"""Benchmark courses: obstacle layouts whose sizes are stated in units of the robot.

A course file (scenarios/benchmark/courses/<name>.yaml) says which length unit each quantity
uses: ``units.height`` for obstacle heights and z, ``units.length`` for positions, depths and
widths along and across the path, ``units.goal`` for the goal distance and tolerance. The units
are lengths of the robot card (``robot_lengths``) or ``m``, so the same course is equally hard
for a 10 cm hexapod and a 60 cm quadruped at scale ``relative``; at scale ``absolute`` the suite
gives the metres of each unit, the same for every robot. The robot starts at the origin heading
+x; ``at`` is an obstacle centre's distance along the path, ``y`` its offset to the left.
A ``scattered`` field of ellipsoids is drawn from the cell's seed (the hexapod paper's classes,
sec. 2.2, in robot units) and placed with legbot.terrain.obstacle_field's dart throwing.
"""

import dataclasses
import math

import numpy as np

from legbot import config
from legbot.config import field
from legbot.errors import UserError
from legbot.terrain.obstacle_field import place_centres
from legbot.yamlio import load_yaml

UNITS = ("standing_height", "leg_length", "stance_length", "body_length", "m")
#: The most obstacles a scattered field may be able to place (``max_field_obstacles``): 6x the
#: densest field of the hexapod paper (high density, 10 cm spacing over 1 x 0.5 m: at most 84).
#: Drawing a field costs attempts x obstacles distance checks, done for every cell and seed when
#: a suite is planned; with at most 10000 attempts this keeps one draw to about a second.
MAX_FIELD_OBSTACLES = 500


def robot_lengths(card):
    """Unit name -> metres for robot ``card`` (a RobotCard).

    standing_height: the card's base height in neutral stance; leg_length: mean over the legs of
    the summed segment lengths (hip to foot, straightened); stance_length: front-most minus
    hind-most neutral foot x; body_length: the base collision box's x extent (stance_length
    when the base has no box)."""
    stance = max(leg.neutral_foot_xyz[0] for leg in card.legs) - min(leg.neutral_foot_xyz[0] for leg in card.legs)
    return {"standing_height": card.standing_height_m,
            "leg_length": sum(sum(leg.lengths) for leg in card.legs) / len(card.legs),
            "stance_length": stance,
            "body_length": card.base_box_m[0] if card.base_box_m else stance,
            "m": 1.0}


@dataclasses.dataclass(frozen=True)
class Units:
    height: str = field(doc="unit of obstacle heights and z", choices=UNITS)
    length: str = field(doc="unit of positions, depths and widths", choices=UNITS)
    goal: str | None = field(None, doc="unit of the goal distance and tolerance; default: the length unit",
                             choices=UNITS)


@dataclasses.dataclass(frozen=True)
class CourseGoal:
    distance: float = field(doc="goal distance straight ahead, in units.goal", gt=0)
    tolerance: float = field(doc="goal radius, in units.goal", gt=0)


@dataclasses.dataclass(frozen=True)
class CourseObstacle:
    at: float = field(doc="centre distance along the path, in units.length")
    size: tuple[float, float, float] = field(doc="[depth, width] in units.length, height in units.height", gt=0)
    type: str = field("box", doc="shape", choices=("box", "ellipsoid", "cylinder"))
    y: float = field(0.0, doc="centre offset to the left, in units.length")
    z: float | None = field(None, doc="centre height in units.height; default: resting on the ground")
    yaw_deg: float = field(0.0, doc="rotation about z", unit="deg", min=-360, max=360)
    friction: float = field(0.8, doc="lateral friction coefficient", min=0)


@dataclasses.dataclass(frozen=True)
class CourseField:
    start: float = field(doc="first centre no nearer than this along the path, in units.length", min=0)
    length: float = field(doc="field length along the path, in units.length", gt=0)
    width: float = field(doc="field width across the path, in units.length", gt=0)
    spacing: tuple[float, float | None] = field(doc="[min, max] nearest-neighbour centre distance, in "
                                                    "units.length; max null: no upper limit")
    height: tuple[float, float] = field(doc="range of obstacle heights, in units.height", gt=0)
    obstacle_length: tuple[float, float] = field(doc="range of obstacle lengths, in units.length", gt=0)
    obstacle_width: tuple[float, float] = field(doc="range of obstacle widths, in units.length", gt=0)
    attempts: int = field(4000, doc="random placement attempts (each costs a distance check against the "
                                    "obstacles placed so far; the default already fills the paper's fields)",
                          min=1, max=10_000)


@dataclasses.dataclass(frozen=True)
class CourseSpec:
    name: str = field(doc="course name; must equal the file's stem")
    units: Units = field(doc="the unit of each quantity")
    goal: CourseGoal = field(doc="the goal straight ahead")
    description: str = field("", doc="free text")
    obstacles: tuple[CourseObstacle, ...] = field(doc="obstacles", factory=tuple)
    scattered: CourseField | None = field(None, doc="a scattered field of ellipsoids drawn from the seed")


@dataclasses.dataclass(frozen=True)
class Course:
    """A loaded course file."""

    path: object
    spec: CourseSpec

    @property
    def name(self):
        """The course name."""
        return self.spec.name

    @property
    def units_used(self):
        """The units this course's quantities are stated in."""
        u = self.spec.units
        return {u.height, u.length, u.goal or u.length}

    def instantiate(self, lengths, seed):
        """Goal, obstacles and the highest obstacle in metres for ``lengths`` (unit -> m) and ``seed``.

        Returns {"goal": {position, tolerance_m}, "obstacles": [scenario obstacle dicts],
        "max_obstacle_height_m": float (0 on a flat course)}."""
        u, spec = self.spec.units, self.spec
        h, ln, g = lengths[u.height], lengths[u.length], lengths[u.goal or u.length]
        obstacles = []
        for o in spec.obstacles:
            entry = {"type": o.type, "position": [_r(o.at * ln), _r(o.y * ln)],
                     "size": [_r(o.size[0] * ln), _r(o.size[1] * ln), _r(o.size[2] * h)],
                     "yaw_deg": o.yaw_deg, "friction": o.friction}
            if o.type == "cylinder":
                entry["size"][1] = entry["size"][0]
            if o.z is not None:
                entry["z"] = _r(o.z * h)
            obstacles.append(entry)
        if spec.scattered is not None:
            obstacles += _field(spec.scattered, ln, h, seed)
        top = max((o.get("z", o["size"][2] / 2) + o["size"][2] / 2 for o in obstacles), default=0.0)
        return {"goal": {"position": [_r(spec.goal.distance * g), 0.0], "tolerance_m": _r(spec.goal.tolerance * g)},
                "obstacles": obstacles, "max_obstacle_height_m": _r(top)}


def _r(x):
    return round(float(x), 5)


def shorten(laid, scale, min_free_m):
    """An instantiated course (``Course.instantiate``) with its free path shortened: the run-up
    before the first obstacle's near edge and the run-out from the last obstacle's far edge to
    the goal each become ``scale`` of themselves, never shorter than ``min_free_m`` (nor longer
    than they were); obstacles keep their sizes, spacings and order. A course without obstacles
    keeps ``scale`` of its goal distance."""
    goal = dict(laid["goal"])
    gx = goal["position"][0]
    if not laid["obstacles"]:
        goal["position"] = [_r(gx * scale), goal["position"][1]]
        return dict(laid, goal=goal)
    near, far = math.inf, -math.inf
    for o in laid["obstacles"]:
        yaw = math.radians(o.get("yaw_deg", 0.0))
        half = abs(o["size"][0] / 2 * math.cos(yaw)) + abs(o["size"][1] / 2 * math.sin(yaw))
        near, far = min(near, o["position"][0] - half), max(far, o["position"][0] + half)
    shift = near - min(near, max(min_free_m, near * scale))
    obstacles = [dict(o, position=[_r(o["position"][0] - shift), o["position"][1]]) for o in laid["obstacles"]]
    run_out = max(0.0, gx - far)
    run_out = min(run_out, max(min_free_m, run_out * scale))
    goal["position"] = [_r(far - shift + run_out if gx > far else gx - shift), goal["position"][1]]
    return dict(laid, goal=goal, obstacles=obstacles)


def _field(spec, ln, h, seed):
    """Ellipsoids of a scattered field (hexapod paper sec. 2.2 in robot units), drawn from ``seed``."""
    rng = np.random.default_rng([seed, 1729])
    high = math.inf if spec.spacing[1] is None else spec.spacing[1] * ln
    centres = place_centres((spec.spacing[0] * ln, high), spec.length * ln, spec.width * ln, spec.attempts, rng)
    out = []
    for along, across in centres:
        size = [rng.uniform(*spec.obstacle_length) * ln, rng.uniform(*spec.obstacle_width) * ln,
                rng.uniform(*spec.height) * h]
        out.append({"type": "ellipsoid", "position": [_r(along + spec.start * ln), _r(across)],
                    "size": [_r(s) for s in size], "yaw_deg": 0.0, "friction": 0.8})
    return out


def load_course(path):
    """The Course of the file at ``path``; UserError naming file, field and expectation on bad input."""
    sourced = load_yaml(path, "course fields")
    problems = config.Problems(locate=sourced.locate)
    spec = config.build(CourseSpec, sourced.data, (), problems)
    if problems.lines:
        raise UserError(problems.lines)
    if spec.name != path.stem:
        raise UserError(f"{path}: name: expected the file's stem {path.stem!r}, found {spec.name!r}")
    f = spec.scattered
    if f is not None and f.spacing[1] is not None and f.spacing[1] <= f.spacing[0]:
        raise UserError(f"{sourced.locate(('scattered', 'spacing'))}: scattered.spacing: expected min < max")
    if f is not None and f.spacing[0] < 0:
        raise UserError(f"{sourced.locate(('scattered', 'spacing'))}: scattered.spacing: expected a min >= 0, found "
                        f"{f.spacing[0]:g}")
    for key in ("height", "obstacle_length", "obstacle_width"):
        low, high = getattr(f, key) if f is not None else (0, 0)
        if low > high:
            raise UserError(f"{sourced.locate(('scattered', key))}: scattered.{key}: expected a range [min, max] "
                            f"with min <= max, found [{low:g}, {high:g}]")
    if f is not None and max_field_obstacles(f) > MAX_FIELD_OBSTACLES:
        raise UserError(f"{sourced.locate(('scattered',))}: scattered: can place up to {max_field_obstacles(f):,} "
                        f"obstacles (spacing min {f.spacing[0]:g} in a {f.length:g} x {f.width:g} field, "
                        f"{f.attempts} attempts); expected at most {MAX_FIELD_OBSTACLES}: a larger spacing min "
                        f"or fewer attempts")
    for i, o in enumerate(spec.obstacles):
        if o.type == "cylinder" and o.size[0] != o.size[1]:
            raise UserError(f"{sourced.locate(('obstacles', i, 'size'))}: obstacles.{i}.size: expected a cylinder "
                            f"with depth == width (its diameter)")
    return Course(path=path, spec=spec)


def max_field_obstacles(spec):
    """The most obstacles a scattered field ``spec`` can place: one per attempt, and no more
    than discs of diameter spacing min fit in the field grown by one spacing (any scale)."""
    low = spec.spacing[0]
    if low <= 0:
        return spec.attempts
    return min(spec.attempts, math.floor((spec.length + low) * (spec.width + low) / (math.pi * low * low / 4)))


def course_lengths(suite, card):
    """Unit -> metres for playing a course of ``suite`` with robot ``card``: the robot's own lengths
    at scale relative, the suite's ``units_m`` at scale absolute."""
    if suite.scale == "relative":
        return robot_lengths(card)
    own = {u: suite.units_m.get(u, suite.units_m.get("*")) for u in UNITS}
    own["m"] = 1.0
    return own


def check_units(suite, course):
    """UserError when scale absolute leaves a unit of ``course`` without metres."""
    if suite.scale != "absolute":
        return
    missing = sorted(u for u in course.units_used if u != "m" and u not in suite.units_m and "*" not in suite.units_m)
    if missing:
        raise UserError(f"{suite.path}: units_m: course {course.name!r} uses {', '.join(missing)}; expected metres "
                        f"for them (or one number for every unit)")
