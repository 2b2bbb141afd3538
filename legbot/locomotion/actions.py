"""The titan8 paper's actions as sequences of movement parameter vectors (sec. 4, eqs 15-19).

An action A_i is a series of movement parameter vectors c_1..c_m (eq 16); each vector drives one
unit cycle of the intermittent crawl (legbot.locomotion.crawl): c = [dx dy dz | dz_1 .. dz_4]
with dz_j = (up_j, down_j) for TITAN-VIII's legs j = 1 (LF), 2 (RF), 3 (LH), 4 (RH) (eq 17).
The default action A1 is one cycle of c1 = [200 0 0 | 50 50 | 50 50 | 50 50 | 50 50] mm (eq 19;
the OCR reads "200005050505050505050" and only dx = 200 fits its 21 characters and 11 numbers).
The legbot titan8 robot (robots/make_titan8.py) is sized so that 200 mm per cycle fits its
legs, so c1 is used unscaled; on a robot with shorter legs the titan8 controller shrinks c1 and
the actions' lengths to what its legs reach (legbot.locomotion.action_fit).

The paper describes A2-A4 only as process sequences (sec. 4.2-4.4); here each is adapted to the
measured obstacle, a box of depth Zo (along x), width W, height H whose near face is L ahead:

- A2 stride over (sec. 4.2): walk up to the obstacle, the front legs stride over it, the rear
  legs approach and stride over it; no foot lands on it. Each cycle's dx is the longest (at
  most c1's) that puts no foothold within ``edge_margin_m`` of the obstacle, or the shortest
  longer one (up to ``max_stride_m``) that jumps it; a leg whose swing crosses the obstacle
  rises to H + the swing clearance and comes down as far (its (up, down) pair). The body rises
  (dz) to clear the obstacle top by ``body_clearance_m`` before it passes over, and lowers after.
- A3 climb over (sec. 4.3): the same planner with footholds allowed on the top (clear of its
  edges): front legs step up onto it (up = H + clearance, down = clearance), the rear legs
  approach and step up, the front legs get off, then the rear legs (down = H + clearance);
  the body rises with the feet and comes down at the end.
- A4 detour (sec. 4.4, a crank-like path): approach, crab sideways (dy) until every foot
  clears the obstacle's width, walk forward until the rear feet have passed it, crab back onto
  the start line.

Cycles per action (sec. 6 counts A1 as 1 cycle; A2 6-7, A3 9-10, A4 15-19 on TITAN-VIII): here
the count follows from the obstacle: see ``cycles_needed``. Frames: the plan frame of
legbot.locomotion.crawl (x forward along the start heading, y left, z up; m).
"""

import dataclasses
import math

import numpy as np

from legbot.locomotion.crawl import CRAWL_ORDER, PlannedCycle, check_phases, plan_cycle
from legbot.robots import UnreachableError

# TITAN-VIII leg numbers (sec. 6.1: legs 1 and 3 are "the left side legs").
TITAN_LEGS = ("LF", "RF", "LH", "RH")  # legs 1, 2, 3, 4
MM = 0.001  # m per mm


@dataclasses.dataclass(frozen=True)
class MovementVector:
    """A movement parameter vector c_i (eq 17), in SI units.

    ``dx_m``, ``dy_m``, ``dz_m``: body translation over the unit cycle (m, plan frame).
    ``up_m``/``down_m``: for TITAN-VIII legs 1..4 (LF, RF, LH, RH), how far the foot rises
    when it becomes a swing leg and how far it descends before it becomes a support leg (m).
    """

    dx_m: float
    dy_m: float = 0.0
    dz_m: float = 0.0
    up_m: tuple = (0.05, 0.05, 0.05, 0.05)
    down_m: tuple = (0.05, 0.05, 0.05, 0.05)

    def __post_init__(self):
        if len(self.up_m) != 4 or len(self.down_m) != 4:
            raise ValueError(f"expected 4 up and 4 down distances (legs 1-4), got {self.up_m}, {self.down_m}")
        if any(u < 0 for u in self.up_m) or any(d < 0 for d in self.down_m):
            raise ValueError(f"up and down distances must be >= 0, got {self.up_m}, {self.down_m}")

    @classmethod
    def from_mm(cls, values):
        """From the paper's 11 numbers [dx dy dz up1 down1 .. up4 down4] in mm (eq 17)."""
        values = [float(v) for v in values]
        if len(values) != 11:
            raise ValueError(f"a movement vector has 11 elements (eq 17), got {len(values)}")
        m = [v * MM for v in values]
        return cls(m[0], m[1], m[2], tuple(m[3::2]), tuple(m[4::2]))

    def to_mm(self):
        """The paper's 11 numbers in mm (eq 17)."""
        pairs = [v for u, d in zip(self.up_m, self.down_m) for v in (u, d)]
        return [round(v / MM, 3) for v in (self.dx_m, self.dy_m, self.dz_m, *pairs)]

    def up(self, leg):
        """Rise (m) of ``leg`` (LF, RF, LH or RH) at lift-off."""
        return self.up_m[TITAN_LEGS.index(leg)]

    def down(self, leg):
        """Descent (m) of ``leg`` before touchdown."""
        return self.down_m[TITAN_LEGS.index(leg)]


C1 = MovementVector.from_mm([200, 0, 0, 50, 50, 50, 50, 50, 50, 50, 50])  # eq 19


@dataclasses.dataclass(frozen=True)
class ObstacleBox:
    """A box obstacle in the plan frame (m): near face at x ``x_near``, far face ``x_far``,
    y from ``y_min`` to ``y_max``, top at ``height`` above the start ground."""

    x_near: float
    x_far: float
    y_min: float
    y_max: float
    height: float

    @classmethod
    def from_measurement(cls, distance_m, width_m, height_m, depth_m, reference_xy, lateral_m=0.0):
        """From the paper's measurement: L (``distance_m``, to the near face along x from the
        plan-frame point ``reference_xy``, e.g. the camera), W, H, Zo, and the lateral offset
        of the obstacle's centre from the reference (m, + left)."""
        x0 = reference_xy[0] + distance_m
        y0 = reference_xy[1] + lateral_m
        return cls(x0, x0 + depth_m, y0 - width_m / 2, y0 + width_m / 2, height_m)

    @property
    def depth(self):
        return self.x_far - self.x_near

    @property
    def width(self):
        return self.y_max - self.y_min


@dataclasses.dataclass(frozen=True)
class ActionParams:
    """How the actions adapt c1 to an obstacle (m). Defaults fit the legbot titan8 robot.

    ``swing_clearance_m``: height of a swing above the highest surface it crosses (eq 19's
    50 mm); ``edge_margin_m``: least horizontal gap between a foot centre and an obstacle edge
    at a foothold; ``body_clearance_m``: least gap between the body's bottom and an obstacle
    top it passes over; ``max_stride_m``: longest dx of one cycle (leg reach); ``max_crab_m``:
    longest dy of one cycle; ``min_step_m``: shortest useful dx when approaching; ``detour_gap_m``:
    distance kept from the obstacle's sides and faces by every foot in a detour;
    ``max_body_rise_m``: highest body rise above the feet's mean ground.
    """

    default: MovementVector = C1
    swing_clearance_m: float = 0.05
    edge_margin_m: float = 0.09
    body_clearance_m: float = 0.04
    max_stride_m: float = 0.30
    max_crab_m: float = 0.15
    min_step_m: float = 0.03
    detour_gap_m: float = 0.08
    max_body_rise_m: float = 0.20


class PlanError(ValueError):
    """An action cannot be planned for this obstacle with this robot (too high, too deep, ...)."""


def _numbered(action, steps, action_id):
    """PlannedCycles from (step, vector) pairs, numbered within the action."""
    return [PlannedCycle(action, step, vector, i, len(steps), action_id) for i, (step, vector) in enumerate(steps)]


def a1(params=ActionParams(), action_id=0):
    """A1, the default straight step: one cycle of c1 (eqs 18-19)."""
    return _numbered("A1", [("default step", params.default)], action_id)


def _landing_x(state, geometry, leg, dx):
    """Plan-frame x (m) where ``leg`` lands in a cycle of forward step ``dx`` from ``state``."""
    return state.feet[leg][0] + dx  # every foot travels dx (legbot.locomotion.crawl)


def _in_y(box, y, radius):
    return box.y_min - radius <= y <= box.y_max + radius


class _BoxCrossing:
    """Foothold and height rules for crossing ``box`` (stride: no foothold on it; climb: on top)."""

    def __init__(self, box, geometry, params, climb):
        self.box, self.geometry, self.params, self.climb = box, geometry, params, climb

    def surface(self, x, y):
        """Height (m) of the surface a foot centre at (x, y) rests on, or None if forbidden."""
        box, m = self.box, self.params.edge_margin_m
        if not _in_y(box, y, m):
            return 0.0
        if x <= box.x_near - m or x >= box.x_far + m:
            return 0.0
        if self.climb and box.x_near + m <= x <= box.x_far - m:
            return box.height
        return None

    def crosses(self, x_a, x_b, y):
        """True when a swing between x_a and x_b at y passes over the obstacle."""
        lo, hi = sorted((x_a, x_b))
        m = self.params.edge_margin_m
        return _in_y(self.box, y, m) and hi > self.box.x_near - m and lo < self.box.x_far + m

    def body_over(self, x_lo, x_hi, y):
        """True when a body spanning x_lo..x_hi at lateral y overlaps the obstacle's footprint."""
        half_y = self.geometry.body_half_extents_m[1]
        return (x_hi > self.box.x_near and x_lo < self.box.x_far
                and y + half_y > self.box.y_min and y - half_y < self.box.y_max)

    def vector(self, state, dx):
        """The movement vector of a cycle of forward step ``dx`` from ``state``, or None when a
        foothold would be forbidden."""
        geometry, params = self.geometry, self.params
        ups, downs, grounds = {}, {}, {}
        for leg in CRAWL_ORDER:
            x_land = _landing_x(state, geometry, leg, dx)
            y = state.feet[leg][1]
            ground = self.surface(x_land, y)
            if ground is None:
                return None
            grounds[leg] = ground
            x_lift = state.feet[leg][0]
            top = max(state.ground[leg], ground,
                      self.box.height if self.crosses(x_lift, x_land, y) else 0.0)
            apex = top + params.swing_clearance_m
            ups[leg], downs[leg] = apex - state.ground[leg], apex - ground
        # body height: standing height above the feet's mean ground, or clear of the obstacle
        # top while the body (one cycle ahead) is over it
        half = geometry.body_half_extents_m
        mean_ground = float(np.mean(list(grounds.values())))
        target = mean_ground
        x = state.body[0]
        if self.body_over(x - half[0], x + dx + half[0] + params.default.dx_m, state.body[1]):
            needed = self.box.height + params.body_clearance_m + half[2] - geometry.standing_height_m
            target = max(target, needed)
        if target - mean_ground > params.max_body_rise_m + 1e-9:
            raise PlanError(f"the body would have to rise {target - mean_ground:.3f} m above the feet to clear "
                            f"a {self.box.height:.3f} m obstacle; at most {params.max_body_rise_m:.3f} m")
        return MovementVector(dx, 0.0, target - state.body[2],
                              tuple(ups[leg] for leg in TITAN_LEGS), tuple(downs[leg] for leg in TITAN_LEGS))

    def done(self, state):
        """True when every foot and the body are past the far face, on the ground, body down."""
        m = self.params.edge_margin_m
        feet_past = all(state.feet[leg][0] >= self.box.x_far + m or not _in_y(self.box, state.feet[leg][1], m)
                        for leg in CRAWL_ORDER)
        flat = all(abs(g) < 1e-9 for g in state.ground.values())
        rear = state.body[0] - self.geometry.body_half_extents_m[0]
        return feet_past and flat and rear >= self.box.x_far and abs(state.body[2]) < 1e-9


def _cross(executor_or_plan, box, params, climb, action, action_id, max_cycles=40):
    """Cycles crossing ``box`` by striding (climb False) or climbing: a depth-first search over
    each cycle's dx, preferring the longest step up to c1's dx, then the shortest longer one."""
    plan, geometry, state = executor_or_plan
    rules = _BoxCrossing(box, geometry, params, climb)
    grid = np.round(np.arange(params.min_step_m, params.max_stride_m + 1e-9, 0.01), 4)
    normal = [dx for dx in grid[::-1] if dx <= params.default.dx_m + 1e-9]
    longer = [dx for dx in grid if dx > params.default.dx_m + 1e-9]
    seen = set()

    def search(state, depth):
        if rules.done(state):
            return []
        key = (round(state.body[0], 3), round(state.body[2], 3),
               tuple(round(state.feet[leg][0], 3) for leg in CRAWL_ORDER))
        if depth >= max_cycles or key in seen:
            return None
        seen.add(key)
        for dx in normal + longer:
            vector = rules.vector(state, float(dx))
            if vector is None:
                continue
            try:
                end = plan(state, vector)
            except UnreachableError:
                continue
            rest = search(end, depth + 1)
            if rest is not None:
                return [vector] + rest
        return None

    vectors = search(state, 0)
    if vectors is None:
        raise PlanError(f"{action}: no sequence of at most {max_cycles} cycles crosses a {box.depth:.3f} m deep, "
                        f"{box.height:.3f} m high obstacle without a foothold on its edges"
                        + ("" if climb else " or top"))
    return _numbered(action, [(_cross_step(rules, start, v), v) for start, v in
                              zip(_states(plan, state, vectors), vectors)], action_id)


def _states(plan, state, vectors):
    """The state at the start of each of ``vectors``' cycles."""
    states = []
    for vector in vectors:
        states.append(state)
        state = plan(state, vector)
    return states


def _cross_step(rules, state, vector):
    """Name of the process step (sec. 4.2-4.3) of a crossing cycle ``vector`` from ``state``."""
    clearance = rules.params.swing_clearance_m + 1e-6
    names = []
    for pair, legs in (("front", ("LF", "RF")), ("rear", ("LH", "RH"))):
        ups = [vector.up(leg) for leg in legs]
        downs = [vector.down(leg) for leg in legs]
        if max(ups) - min(downs) > 1e-6:
            names.append(f"{pair} legs climb")
        elif max(downs) - min(ups) > 1e-6:
            names.append(f"{pair} legs get off")
        elif max(ups) > clearance:
            names.append(f"{pair} legs stride over")
    if names:
        return " + ".join(names)
    if min(state.feet[leg][0] for leg in CRAWL_ORDER) > rules.box.x_far:
        return "walk on"
    front_past = min(state.feet["LF"][0], state.feet["RF"][0]) > rules.box.x_near
    return "rear legs approach" if front_past else "approach"


class ActionPlanner:
    """Builds the actions A1-A4 for one robot from the crawl executor's geometry and reach.

    ``executor``: a legbot.locomotion.crawl_executor.CrawlExecutor (its geometry, timing and
    legs are used to reach-check every candidate cycle); ``params``: ActionParams.
    """

    def __init__(self, executor, params=ActionParams()):
        self.executor = executor
        self.params = params
        self._ids = 0

    def _plan(self, state, vector):
        phases = plan_cycle(state, vector, self.executor.geometry, self.executor.timing)
        check_phases(phases, self.executor.legs, self.executor.timing)
        return phases[-1].end

    def _next_id(self):
        self._ids += 1
        return self._ids

    def a1(self, state=None):
        """A1: one default cycle (eq 19)."""
        return a1(self.params, self._next_id())

    def a2(self, box, state=None):
        """A2 stride over ``box`` (ObstacleBox, plan frame) from ``state`` (default: the
        executor's planning state). Raises PlanError if it cannot be done."""
        state = state or self.executor.planning_state
        return _cross((self._plan, self.executor.geometry, state), box, self.params, False, "A2", self._next_id())

    def a3(self, box, state=None):
        """A3 climb over ``box`` (ObstacleBox, plan frame); raises PlanError if it cannot be done."""
        state = state or self.executor.planning_state
        return _cross((self._plan, self.executor.geometry, state), box, self.params, True, "A3", self._next_id())

    def a4(self, box, state=None, side=None):
        """A4 detour around ``box``: approach, crab to ``side`` ("left", "right"; default the
        shorter way, left on a tie) until clear, forward past it, crab back onto the start line."""
        state = state or self.executor.planning_state
        geometry, params = self.executor.geometry, self.params
        steps = []
        extent_x = max(abs(geometry.neutral[leg][0]) for leg in CRAWL_ORDER) + params.default.dx_m / 2 \
            + geometry.foot_radius_m
        extent_x = max(extent_x, geometry.body_half_extents_m[0])
        extent_y = max(abs(geometry.neutral[leg][1]) for leg in CRAWL_ORDER) + params.max_crab_m / 2 \
            + geometry.foot_radius_m
        gap = params.detour_gap_m
        line_y = state.body[1]

        def forward(state, to_x, step):
            distance = to_x - state.body[0]
            if distance <= 1e-9:
                return state
            n = math.ceil(distance / params.default.dx_m - 1e-9)
            vector = dataclasses.replace(params.default, dx_m=float(distance / n))
            for _ in range(n):
                steps.append((step, vector))
                state = self._plan(state, vector)
            return state

        def crab(state, to_y, step):
            distance = to_y - state.body[1]
            if abs(distance) <= 1e-9:
                return state
            n = math.ceil(abs(distance) / params.max_crab_m - 1e-9)
            vector = dataclasses.replace(params.default, dx_m=0.0, dy_m=float(distance / n))
            for _ in range(n):
                steps.append((step, vector))
                state = self._plan(state, vector)
            return state

        # 1. approach: the front feet stop detour_gap_m short of the near face
        state = forward(state, box.x_near - gap - extent_x, "approach")
        # 2. crab sideways until every foot is detour_gap_m clear of the obstacle's side
        left_y = box.y_max + gap + extent_y
        right_y = box.y_min - gap - extent_y
        if side is None:
            side = "left" if abs(left_y - line_y) <= abs(right_y - line_y) else "right"
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        state = crab(state, left_y if side == "left" else right_y, f"crab {side}")
        # 3. forward until the rear of the robot is detour_gap_m past the far face
        state = forward(state, box.x_far + gap + extent_x, "forward past")
        # back on the start line
        crab(state, line_y, "crab back")
        return _numbered("A4", steps, self._next_id())


def cycles_needed(planner, action, box, state=None):
    """Number of unit cycles ``action`` ("A1".."A4") takes for ``box`` from ``state``."""
    if action == "A1":
        return 1
    build = {"A2": planner.a2, "A3": planner.a3, "A4": planner.a4}[action]
    return len(build(box, state))
