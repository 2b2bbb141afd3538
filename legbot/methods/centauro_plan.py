"""The centauro finite-state planner (paper sec. 2.2): one obstacle at a time, pick and
parameterise the primitives Drive, StepOver, StepOn, StepDown, Reshape and DriveAround.

Pure: no simulator. Geometry is in the obstacle's approach frame: u along the box's depth axis
(towards the goal), v across it, origin at the box centre; body-frame foot positions x
forward, y left (m). The rule (sec. 2.2): an obstacle lower than ``drive_max_height_m`` is
driven over; a narrow one that a short detour passes, or one too tall to step on, is driven
around; else StepOver when one swing of each leg clears height and depth (checked with the
leg IK), else StepOn / StepDown, front pair then rear pair (all four wheels on top when the
obstacle is longer than the wheelbase allows for). Stepping parameters come from the estimate:
stepping distance (depth + wheel + gaps), clearance height (estimated height + 7 cm for StepOn,
sec. 2.2), new foothold height (the estimated top). A Reshape (the partner wheel of the pair
rolls under the pelvis, sec. 2.2, Fig. 6) precedes every lift.
"""

import dataclasses
import math

import numpy as np

from legbot.config import field
from legbot.errors import UserError

PRIMITIVES = ("Drive", "StepOver", "StepOn", "StepDown", "Reshape", "DriveAround")


def check_disabled(names, where):
    """The disabled primitive names, or UserError naming ``where`` and the valid names."""
    bad = [n for n in names if n not in PRIMITIVES]
    if bad:
        raise UserError(f"{where}: unknown primitive {bad[0]!r}; expected some of {', '.join(PRIMITIVES)}")
    return tuple(names)


@dataclasses.dataclass(frozen=True)
class PlannerParams:
    """Thresholds and margins of the primitive planner (SI units)."""

    drive_max_height_m: float = field(0.05, doc="obstacles lower than this are driven over (paper: ~5 cm)",
                                      unit="m", min=0)
    step_on_clearance_m: float = field(0.07, doc="StepOn/StepDown: wheel lifted this far above the estimated "
                                       "height (paper: +7 cm)", unit="m", gt=0)
    step_over_clearance_m: float = field(0.07, doc="StepOver: wheel bottom this far above the estimated height",
                                         unit="m", gt=0)
    approach_gap_m: float = field(0.06, doc="wheel front to the obstacle face before a lift (room for the "
                                  "estimate's error and for the body's sway while the wheels steer)", unit="m", gt=0)
    landing_gap_m: float = field(0.02, doc="wheel back past the far face after a StepOver/StepDown", unit="m", gt=0)
    edge_margin_m: float = field(0.08, doc="a wheel set on top rests this far inside the edge", unit="m", gt=0)
    step_half_track_m: float = field(0.35, doc="wheel y (+-) while stepping; narrower on a box too narrow "
                                     "for it (StepOn)", unit="m", gt=0)
    side_margin_m: float = field(0.02, doc="StepOn: a wheel's outer face stays this far inside the box's side",
                                 unit="m", min=0)
    wheel_width_m: float = field(0.11, doc="wheel width (ROBOT-FACTS: 0.11 m)", unit="m", gt=0)
    min_front_x_m: float = field(0.10, doc="front wheels never start a step nearer the pelvis than this (the "
                                 "support triangle of a front lift shrinks with it)", unit="m", gt=0)
    reach_margin_m: float = field(0.015, doc="stay this far inside the leg's reach", unit="m", min=0)
    around_max_width_m: float = field(0.6, doc="obstacles at most this wide are driven around when a path "
                                      "exists", unit="m", gt=0)
    max_step_height_m: float = field(0.30, doc="tallest obstacle to step on (paper: ~32 cm elevation)",
                                     unit="m", gt=0)
    body_heights_m: tuple[float, ...] = field((0.719, 0.74, 0.76, 0.78), doc="pelvis heights tried for "
                                              "stepping, lowest first (a taller stance frees the knee "
                                              "for high lifts, a lower one reaches farther)", unit="m")
    min_support_margin_m: float = field(0.03, doc="lift a wheel only with the centre of mass this far inside "
                                        "the other wheels' support triangle", unit="m", min=0)


@dataclasses.dataclass(frozen=True)
class Action:
    """One executable action. ``kind``: "height" (pelvis to ``u`` m above the ground), "stance"
    (roll grounded wheels to ``feet``: leg -> (x, y) body frame), "drive" (body to u = ``u`` - the x of ``legs``' mean contact, heading the box
    yaw, v = 0), "reshape" (roll ``leg`` to ``target`` (x, y) body frame), "step" (lift ``leg`` to apex z
    ``apex_z`` while moving ``lift_dx`` along x, carry it to ``lower_dx`` beyond ``target``
    (x, y, z) body frame and set it down there), "around" (A* detour)."""

    kind: str
    primitive: str | None = None
    legs: tuple = ()
    feet: dict = dataclasses.field(default_factory=dict)
    u: float = 0.0
    leg: str = ""
    y: float = 0.0
    target: tuple = ()
    apex_z: float = 0.0
    lift_dx: float = 0.0
    lower_dx: float = 0.0


@dataclasses.dataclass
class Plan:
    """The primitives of one obstacle crossing, their actions, and why."""

    primitives: list
    actions: list
    reason: str


class Geometry:
    """What the planner needs of a wheeled robot card: front/rear leg pairs (left first), the
    standing height, the wheel radius and the IK-checked reach of each leg."""

    def __init__(self, card):
        self.card = card
        legs = sorted(card.legs, key=lambda leg: (-leg.neutral_foot_xyz[0], -leg.neutral_foot_xyz[1]))
        self.front = tuple(leg.name for leg in legs[:2])
        self.rear = tuple(leg.name for leg in legs[2:])
        self.height = card.standing_height_m
        self.radius = card.legs[0].wheel_radius_m
        self.home = {leg.name: tuple(leg.neutral_foot_xyz[:2]) for leg in card.legs}
        self._reach = {}

    def reachable(self, name, x, y, z):
        """Whether leg ``name`` reaches the body-frame contact point (x, y, z)."""
        try:
            self.card.leg(name).ik((x, y, z))
            return True
        except ValueError:
            return False

    def precompute(self, params):
        """Scan the ground-level reach of both leg pairs at every stepping height once, so that
        planning itself only looks it up."""
        for height in params.body_heights_m:
            self.reach_x(self.front[0], params.step_half_track_m, -height)
            self.reach_x(self.rear[0], params.step_half_track_m, -height)

    def reach_x(self, name, y, z, step=0.005):
        """(min, max) body x (m) that leg ``name`` reaches at (y, z), scanning in ``step``
        (remembered per leg, y and z)."""
        key = (name, round(y, 4), round(z, 4))
        if key not in self._reach:
            xs = [x for x in np.arange(-1.0, 1.0, step) if self.reachable(name, x, y, z)]
            self._reach[key] = (min(xs), max(xs)) if xs else (math.nan, math.nan)
        return self._reach[key]


def _side(name, geometry):
    return math.copysign(1.0, geometry.home[name][1])


def swing_offsets(geometry, leg, x_from, z_from, x_to, z_to, y, apex_z, slack_m, free_m=0.10):
    """(lift_dx, lower_dx): the smallest shifts (m) of the apex waypoints above the start and
    above the target that keep the swing reachable (a knee cannot fold a wheel right under its
    hip, nor a hip pitch past its limit). Towards the obstacle a shift is at most ``slack_m``
    (the wheel must not touch a face), away from it at most ``free_m``; None if none works."""
    side = _side(leg, geometry) * y
    shifts = sorted(np.arange(-free_m, free_m + 1e-9, 0.01), key=abs)
    lift = next((dx for dx in shifts if dx <= slack_m and geometry.reachable(leg, x_from + dx, side, apex_z)), None)
    lower = next((dx for dx in shifts if dx >= -slack_m and geometry.reachable(leg, x_to + dx, side, apex_z)), None)
    if lift is None or lower is None:
        return None
    waypoints = [(x_from, z_from), (x_from + lift, apex_z), (x_to + lower, apex_z), (x_to, z_to)]
    for (xa, za), (xb, zb) in zip(waypoints, waypoints[1:]):  # the whole path, not only its corners
        if not all(geometry.reachable(leg, xa + (xb - xa) * f, side, za + (zb - za) * f) for f in np.linspace(0, 1, 9)):
            return None
    return float(lift), float(lower)


def _pair_steps(plan, pair, primitive, x_from, z_from, x_to, z_to, apex_z, y, geometry, slack_m):
    """Reshape + step for each leg of ``pair``: the partner rolls under the pelvis, the leg
    steps from x ``x_from`` to ``x_to``, y +-``y``, height ``z_from`` to ``z_to``, the partner
    rolls back. Returns False when a swing is out of reach."""
    for k, (leg, partner) in enumerate(((pair[0], pair[1]), (pair[1], pair[0]))):
        offsets = swing_offsets(geometry, leg, x_from, z_from, x_to, z_to, y, apex_z, slack_m)
        partner_x, partner_z = (x_from, z_from) if k == 0 else (x_to, z_to)
        under = reshape_target(geometry, partner, partner_x, _side(partner, geometry) * y, partner_z, slack_m)
        if offsets is None or under is None:
            return False  # a swing, or the partner's Reshape roll under the pelvis, is out of reach
        plan.primitives += ["Reshape", primitive]
        plan.actions += [Action("reshape", "Reshape", leg=partner, target=under),
                         Action("step", primitive, leg=leg, target=(x_to, _side(leg, geometry) * y, z_to),
                                apex_z=apex_z, lift_dx=offsets[0], lower_dx=offsets[1]),
                         Action("reshape", None, leg=partner, target=(partner_x, _side(partner, geometry) * y))]
    return True


def reshape_target(geometry, leg, x, y, z, slack_m, free_m=0.08, max_inward_y_m=0.25):
    """Where the Reshape rolls wheel ``leg`` from (x, y) (body frame): towards under the pelvis
    (y = 0), along the straight roll that gets nearest to it with every point reachable (the
    hip-yaw axis and the joint limits leave holes in the workspace), ending at most ``slack_m``
    forward or ``free_m`` back; None unless it gets within ``max_inward_y_m`` of y = 0."""
    best = None
    for dx in sorted(np.arange(-free_m, slack_m + 1e-9, 0.01), key=abs):
        reached = None
        for f in np.linspace(0.0, 1.0, 13):
            point = (x + dx * f, y * (1 - f), z)
            if not geometry.reachable(leg, *point):
                break
            reached = point
        if reached is not None and (best is None or abs(reached[1]) < abs(best[1]) - 1e-9):
            best = reached
        if best is not None and abs(best[1]) < 1e-9:
            break
    if best is None or abs(best[1]) > max_inward_y_m:
        return None
    return (float(best[0]), float(best[1]))


def _drive(plan, pair, u):
    plan.primitives.append("Drive")
    plan.actions.append(Action("drive", "Drive", legs=pair, u=u))


def _stance(plan, geometry, front_x, rear_x, y, height):
    plan.actions.append(Action("height", None, u=height))
    feet = {}
    for name in geometry.front:
        feet[name] = (front_x, _side(name, geometry) * y)
    for name in geometry.rear:
        feet[name] = (rear_x, _side(name, geometry) * y)
    plan.actions.append(Action("stance", None, feet=feet))


def step_over(box, geometry, params, H):
    """The StepOver plan with the pelvis ``H`` (m) above the ground, or None when one swing per
    leg cannot clear the box."""
    d, h, r, g = box.depth_m, box.height_m, geometry.radius, params.approach_gap_m
    y = params.step_half_track_m
    length = d + g + params.landing_gap_m + 2 * r  # stepping distance: face to face plus the wheel
    apex = -H + h + params.step_over_clearance_m
    front_max = geometry.reach_x(geometry.front[0], y, -H)[1] - params.reach_margin_m
    rear_min = geometry.reach_x(geometry.rear[0], y, -H)[0] + params.reach_margin_m
    front_x, rear_x = front_max - length, rear_min
    if front_x < params.min_front_x_m or rear_x + length > -params.min_front_x_m:
        return None
    slack = min(g, params.landing_gap_m) - 0.01  # a wheel may shift this much towards a face at the apex
    plan = Plan([], [], f"one swing clears {h:.3f} m x {d:.3f} m (stepping distance {length:.3f} m)")
    _stance(plan, geometry, front_x, geometry.home[geometry.rear[0]][0], y, H)
    _drive(plan, geometry.front, -d / 2 - g - r)
    if not _pair_steps(plan, geometry.front, "StepOver", front_x, -H, front_x + length, -H, apex, y, geometry, slack):
        return None
    _stance(plan, geometry, front_x + length, rear_x, y, H)
    _drive(plan, geometry.rear, -d / 2 - g - r)
    if not _pair_steps(plan, geometry.rear, "StepOver", rear_x, -H, rear_x + length, -H, apex, y, geometry, slack):
        return None
    _stance(plan, geometry, geometry.home[geometry.front[0]][0], geometry.home[geometry.rear[0]][0],
            geometry.home[geometry.front[0]][1], geometry.height)
    return plan


def step_on(box, geometry, params, H):
    """The StepOn ... StepDown plan with the pelvis ``H`` (m) above the ground (front pair, then
    rear pair; all four on top when the box is longer than the wheelbase allows for), or None
    when the legs cannot do it."""
    d, h, r, g, e = (box.depth_m, box.height_m, geometry.radius, params.approach_gap_m, params.edge_margin_m)
    y = min(params.step_half_track_m, box.width_m / 2 - params.wheel_width_m / 2 - params.side_margin_m)
    if h > params.max_step_height_m or d < 2 * e or y < 0.2:
        return None
    up, down = g + r + e, e + r + params.landing_gap_m  # stepping distances: onto the top past its edge, off it
    apex = -H + h + params.step_on_clearance_m  # paper: clearance = estimated height + 7 cm
    front_max = geometry.reach_x(geometry.front[0], y, -H)[1] - params.reach_margin_m
    rear_min = geometry.reach_x(geometry.rear[0], y, -H)[0] + params.reach_margin_m
    front_x = min(front_max - up - down, geometry.home[geometry.front[0]][0])
    rear_x = rear_min
    if front_x < params.min_front_x_m:
        return None
    slack, top = g - 0.01, -H + h
    wheelbase = front_x - rear_x
    plan = Plan([], [], f"{h:.3f} m high: step on (clearance {params.step_on_clearance_m} m above the top)")
    _stance(plan, geometry, front_x, rear_x, y, H)
    near, far = -d / 2 - g - r, d / 2 - e
    front, rear = geometry.front, geometry.rear
    steps = [lambda: _drive(plan, front, near),
             lambda: _pair_steps(plan, front, "StepOn", front_x, -H, front_x + up, top, apex, y, geometry, slack)]
    front_down = [lambda: _drive(plan, front, far),
                  lambda: _pair_steps(plan, front, "StepDown", front_x + up, top, front_x + up + down, -H, apex, y,
                                      geometry, slack)]
    rear_up = [lambda: _drive(plan, rear, near),
               lambda: _pair_steps(plan, rear, "StepOn", rear_x, -H, rear_x + up, top, apex, y, geometry, slack)]
    if far - (near + up) > wheelbase:  # the rear pair reaches the near face before the front one the far edge
        plan.reason += "; long: all four wheels on top"
        steps += rear_up + front_down
    else:
        steps += front_down + rear_up
    steps += [lambda: _drive(plan, rear, far),
              lambda: _pair_steps(plan, rear, "StepDown", rear_x + up, top, rear_x + up + down, -H, apex, y,
                                  geometry, slack)]
    if any(step() is False for step in steps):
        return None
    _stance(plan, geometry, geometry.home[front[0]][0], geometry.home[rear[0]][0], geometry.home[front[0]][1],
            geometry.height)
    return plan


def plan_crossing(box, geometry, params, disabled, around_possible):
    """The Plan for one obstacle ``box`` (a segmentation Box) without the primitives in
    ``disabled``. ``around_possible()`` says whether an A* detour exists. Raises UserError
    when every usable primitive fails."""
    disabled = set(disabled)
    if box.height_m < params.drive_max_height_m and "Drive" not in disabled:
        return Plan(["Drive"], [], f"{box.height_m:.3f} m is below {params.drive_max_height_m} m: drive over")
    prefer_around = box.width_m <= params.around_max_width_m or box.height_m > params.max_step_height_m
    tried = []
    if prefer_around and "DriveAround" not in disabled:
        if around_possible():
            return Plan(["DriveAround"], [Action("around", "DriveAround")],
                        f"{box.width_m:.3f} m wide / {box.height_m:.3f} m high: drive around")
        tried.append("DriveAround: no path on the occupancy grid")
    for name, planner, needs in (("StepOver", step_over, {"StepOver", "Reshape"}),
                                 ("StepOn/StepDown", step_on, {"StepOn", "StepDown", "Reshape"})):
        if needs & disabled:
            continue
        for height in params.body_heights_m:  # the pelvis height is regulated too: the lowest that works
            plan = planner(box, geometry, params, height)
            if plan is not None:
                plan.reason += f"; pelvis {height:.3f} m up"
                return plan
        tried.append(f"{name}: no swing of the legs clears it at pelvis heights {list(params.body_heights_m)} m")
    if not prefer_around and "DriveAround" not in disabled and around_possible():
        return Plan(["DriveAround"], [Action("around", "DriveAround")], "no stepping plan: drive around")
    raise UserError(f"controller centauro: no plan crosses the obstacle {box.depth_m:.2f} x {box.width_m:.2f} x "
                    f"{box.height_m:.2f} m at ({box.center_xy[0]:.2f}, {box.center_xy[1]:.2f}) with disabled "
                    f"primitives [{', '.join(sorted(disabled))}]: {'; '.join(tried) or 'all disabled'}")
