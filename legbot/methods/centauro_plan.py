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
import functools

from legbot.config import field
from legbot.errors import UserError
# Geometry (what the planner needs of the robot card) is part of the planner's API: the controller builds one
from legbot.methods.centauro_geometry import Geometry, reshape_target, swing_path  # noqa: F401
from legbot.methods.centauro_replay import first_failure, unexecutable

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
    side_clearance_m: float = field(0.02, doc="a swing that cannot rise to the full clearance beside the "
                                    "obstacle lifts the wheel bottom at least this far above its top there and "
                                    "reaches the full clearance over its middle", unit="m", gt=0)
    approach_gap_m: float = field(0.06, doc="wheel front to the obstacle face before a lift (room for the "
                                  "estimate's error and for the body's sway while the wheels steer)", unit="m", gt=0)
    landing_gap_m: float = field(0.03, doc="wheel back past the far face after a StepOver/StepDown", unit="m", gt=0)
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
    body_heights_m: tuple[float, ...] = field((0.719, 0.74, 0.76, 0.78, 0.80, 0.82, 0.85),
                                              doc="pelvis heights tried for stepping, lowest first (a taller "
                                              "stance frees the knee for high lifts, a lower one reaches "
                                              "farther; the leg lifts a wheel to ~0.50 m below the pelvis at "
                                              "most), at least one", unit="m", gt=0)
    tucks_m: tuple[float, ...] = field((0.0, 0.1, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45),
                                       doc="distances tried, least first, for the rear wheels to roll forward while "
                                       "the front pair steps and, apart, for the front wheels to roll back while the "
                                       "rear pair steps (the stepping pair stands far out to reach over the obstacle, "
                                       "the centre of mass away from it), at least one", unit="m", min=0)
    top_rollbacks_m: tuple[float, ...] = field((0.0, 0.05, 0.1), doc="StepOn/StepDown: distances "
                                               "tried, least first (each over all pelvis heights), for the front "
                                               "wheels to roll back on the top before they step down, so that they "
                                               "step on from farther out with the set-down still in reach; "
                                               "at least one", unit="m", min=0)
    min_swing_margin_m: float = field(0.005, doc="the centre of mass stays this far inside the support "
                                      "triangle while the lifted leg swings (its mass moves the centre of mass)",
                                      unit="m", min=0)
    min_support_margin_m: float = field(0.03, doc="lift a wheel only with the centre of mass this far inside "
                                        "the other wheels' support triangle", unit="m", min=0)

    def __post_init__(self):
        # an empty list left the planner nothing to try: an IndexError at the first plan
        for name in ("body_heights_m", "tucks_m", "top_rollbacks_m"):
            if not getattr(self, name):
                raise ValueError(f"{name}: expected a list of at least one distance, found an empty list")


@dataclasses.dataclass(frozen=True)
class Action:
    """One executable action. ``kind``: "height" (pelvis to ``u`` m above the ground), "stance"
    (roll grounded wheels to ``feet``: leg -> (x, y) body frame), "drive" (body to u = ``u`` - the x of ``legs``' mean contact, heading the box
    yaw, v = 0), "reshape" (roll ``leg`` to ``target`` (x, y) body frame), "step" (lift ``leg``
    and carry it through the body-frame waypoints ``path``, the highest at z ``apex_z``, to set
    it down at ``target`` (x, y, z) body frame), "around" (A* detour)."""

    kind: str
    primitive: str | None = None
    legs: tuple = ()
    feet: dict = dataclasses.field(default_factory=dict)
    u: float = 0.0
    leg: str = ""
    y: float = 0.0
    target: tuple = ()
    apex_z: float = 0.0
    path: tuple = ()


@dataclasses.dataclass
class Plan:
    """The primitives of one obstacle crossing, their actions, and why; ``depth_m``: the
    obstacle's depth (the drives' targets are in its frame)."""

    primitives: list
    actions: list
    reason: str
    depth_m: float


def _pair_steps(plan, pair, primitive, x_from, z_from, x_to, z_to, apex_z, side_z, y, geometry, slack_m):
    """Reshape + step for each leg of ``pair``: the partner rolls under the pelvis, the leg
    steps from x ``x_from`` to ``x_to``, y +-``y``, height ``z_from`` to ``z_to`` (swing_path),
    the partner rolls back. Returns False when a swing is out of reach."""
    for k, (leg, partner) in enumerate(((pair[0], pair[1]), (pair[1], pair[0]))):
        path = geometry.memo(swing_path, leg, float(x_from), float(z_from), float(x_to), float(z_to), float(y),
                             float(apex_z), float(side_z), float(slack_m))
        partner_x, partner_z = (x_from, z_from) if k == 0 else (x_to, z_to)
        under = geometry.memo(reshape_target, partner, float(partner_x), float(geometry.sides[partner] * y),
                              float(partner_z), float(slack_m), 1.0 if k == 0 else -1.0)
        if path is None or under is None:
            return False  # a swing, or the partner's stance, is out of reach
        plan.primitives += ["Reshape", primitive]
        plan.actions += [Action("reshape", "Reshape", leg=partner, target=under),
                         Action("step", primitive, leg=leg, target=(x_to, geometry.sides[leg] * y, z_to),
                                apex_z=apex_z, path=path),
                         Action("reshape", None, leg=partner, target=(partner_x, geometry.sides[partner] * y))]
    return True


def _drive(plan, pair, u):
    plan.primitives.append("Drive")
    plan.actions.append(Action("drive", "Drive", legs=pair, u=u))


def _stance(plan, geometry, front_x, rear_x, y, height):
    plan.actions.append(Action("height", None, u=height))
    feet = {}
    for name in geometry.front:
        feet[name] = (front_x, geometry.sides[name] * y)
    for name in geometry.rear:
        feet[name] = (rear_x, geometry.sides[name] * y)
    plan.actions.append(Action("stance", None, feet=feet))


def _pair_stance(plan, geometry, pair, x, y):
    """Roll the wheels of ``pair`` to body x ``x``, y +-``y``."""
    plan.actions.append(Action("stance", None, feet={n: (x, geometry.sides[n] * y) for n in pair}))


def _home(plan, geometry, params, d, rear_x, y):
    """Back to the home stance past a box of depth ``d`` with the rear wheels at body x
    ``rear_x``, y +-``y``: the front wheels roll home, the body drives on until the rear wheels
    can roll back home clear of the far face, they do, and the pelvis returns to its height."""
    front, rear = geometry.front, geometry.rear
    home_front, home_rear = geometry.home[front[0]][0], geometry.home[rear[0]][0]
    _pair_stance(plan, geometry, front, home_front, y)
    clear_u = d / 2 + params.approach_gap_m + geometry.radius  # box frame: the rear wheels roll back no nearer
    if rear_x > home_rear:
        _drive(plan, rear, clear_u - home_rear + rear_x)
    _stance(plan, geometry, home_front, home_rear, abs(geometry.home[front[0]][1]), geometry.height)


def _front_tucked(plan, geometry, front_x, lowest_x, tuck, y, steps):
    """Run ``steps()`` (the rear pair's steps) with the front wheels rolled back from body x
    ``front_x`` by ``tuck`` (m), to no less than ``lowest_x``, and rolled forward again after
    (the centre of mass then lies farther inside the support triangles of the rear lifts)."""
    tucked = max(front_x - tuck, lowest_x)
    if tucked < front_x - 1e-6:
        _pair_stance(plan, geometry, geometry.front, tucked, y)
    if steps() is False:
        return False
    if tucked < front_x - 1e-6:
        _pair_stance(plan, geometry, geometry.front, front_x, y)
    return True


def step_over(box, geometry, params, H, front_tuck, rear_tuck):
    """The StepOver plan with the pelvis ``H`` (m) above the ground, the rear wheels rolled
    ``front_tuck`` (m) forward of home while the front pair steps and the front wheels
    ``rear_tuck`` back while the rear pair steps, or None when one swing per leg cannot clear
    the box."""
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
    plan = Plan([], [], f"one swing clears {h:.3f} m x {d:.3f} m (stepping distance {length:.3f} m)", d)
    _stance(plan, geometry, front_x, geometry.home[geometry.rear[0]][0] + front_tuck, y, H)
    _drive(plan, geometry.front, -d / 2 - g - r)
    side_z = -H + h + params.side_clearance_m
    if not _pair_steps(plan, geometry.front, "StepOver", front_x, -H, front_x + length, -H, apex, side_z, y, geometry,
                       slack):
        return None
    _stance(plan, geometry, front_x + length, rear_x, y, H)
    _drive(plan, geometry.rear, -d / 2 - g - r)
    beyond = rear_x + r + g + d + r + params.landing_gap_m  # the front wheels roll back no nearer the far face
    if not _front_tucked(plan, geometry, front_x + length, beyond, rear_tuck, y, lambda: _pair_steps(
            plan, geometry.rear, "StepOver", rear_x, -H, rear_x + length, -H, apex, side_z, y, geometry, slack)):
        return None
    _home(plan, geometry, params, d, rear_x + length, y)
    return plan


def step_on(box, geometry, params, H, front_tuck, rear_tuck, back_m=0.0, all_on_top=False):
    """The StepOn ... StepDown plan with the pelvis ``H`` (m) above the ground (front pair, then
    rear pair; all four on top when the box is longer than the wheelbase allows for), the rear
    wheels rolled ``front_tuck`` (m) forward of home while the front pair steps on and the front
    wheels ``rear_tuck`` back while the rear pair steps, or None when the legs cannot do it.
    ``back_m``: the front wheels, driven to the far edge, roll this far back on the top and
    are driven to the edge again before they step down, so they step on from farther out (a
    raised pelvis shortens the reach, and a leg lifts a wheel high only away from its hip).
    ``all_on_top``: on a box too short for all four wheels on top at the widest wheelbase, the
    rear pair steps on from nearer the pelvis, so that the front wheels are still on top when
    it does (their support then lies nearer the centre of mass); None when that needs nothing
    new."""
    d, h, r, g, e = (box.depth_m, box.height_m, geometry.radius, params.approach_gap_m, params.edge_margin_m)
    y = min(params.step_half_track_m, box.width_m / 2 - params.wheel_width_m / 2 - params.side_margin_m)
    if h > params.max_step_height_m or d < 2 * e + back_m or y < 0.2:
        return None
    up, down = g + r + e, e + r + params.landing_gap_m  # stepping distances: onto the top past its edge, off it
    apex = -H + h + params.step_on_clearance_m  # paper: clearance = estimated height + 7 cm
    front_max = geometry.reach_x(geometry.front[0], y, -H)[1] - params.reach_margin_m
    rear_min = geometry.reach_x(geometry.rear[0], y, -H)[0] + params.reach_margin_m
    front_x = min(front_max - up - down + back_m, geometry.home[geometry.front[0]][0])
    down_x = front_x + up - back_m  # where the front wheels step down from
    rear_x = rear_min
    if front_x < params.min_front_x_m:
        return None
    slack, top = g - 0.01, -H + h
    side_z = top + params.side_clearance_m
    wheelbase = front_x - rear_x
    plan = Plan([], [], f"{h:.3f} m high: step on (clearance {params.step_on_clearance_m} m above the top)", d)
    if back_m:
        plan.reason += f"; the front wheels roll {back_m:.2f} m back on the top to step down"
    _stance(plan, geometry, front_x, geometry.home[geometry.rear[0]][0] + front_tuck, y, H)
    near, far = -d / 2 - g - r, d / 2 - e
    front, rear = geometry.front, geometry.rear
    steps = [lambda: _drive(plan, front, near),
             lambda: _pair_steps(plan, front, "StepOn", front_x, -H, front_x + up, top, apex, side_z, y, geometry, slack)]
    front_down = [lambda: _drive(plan, front, far)]
    if back_m:  # roll back on the top, and to the far edge again with the body
        front_down += [lambda: _pair_stance(plan, geometry, front, down_x, y), lambda: _drive(plan, front, far)]
    front_down.append(lambda: _pair_steps(plan, front, "StepDown", down_x, top, down_x + down, -H, apex, side_z, y,
                                          geometry, slack))
    long = far - (near + up) > wheelbase  # the rear pair reaches the near face before the front one the far edge
    if all_on_top:
        if long:
            return None
        rear_x, long = front_x + up - (far - near), True  # the front wheels at the far edge when the rear step on
    # while the rear pair steps, the front wheels stand on top (long box) or beyond the far face
    front_at, lowest = ((front_x + up, rear_x + r + g + e) if long else
                        (down_x + down, rear_x + r + g + d + r + params.landing_gap_m))
    rear_up = [lambda: _pair_stance(plan, geometry, rear, rear_x, y),
               lambda: _drive(plan, rear, near),
               lambda: _front_tucked(plan, geometry, front_at, lowest, rear_tuck, y, lambda: _pair_steps(
                   plan, rear, "StepOn", rear_x, -H, rear_x + up, top, apex, side_z, y, geometry, slack))]
    if long:
        plan.reason += "; long: all four wheels on top"
        if all_on_top:
            plan.reason += f" (the rear pair steps on from x {rear_x:.2f} m, so the front wheels are still on top)"
        steps += rear_up + front_down
    else:
        # the front pair's drive to the far edge leaves the rear wheels at the near face at most
        clear_x = down_x - (far - near)
        if clear_x < geometry.home[rear[0]][0] + front_tuck - 1e-6:
            steps.append(lambda: _pair_stance(plan, geometry, rear, clear_x, y))
        steps += front_down + rear_up
    steps += [lambda: _drive(plan, rear, far),
              lambda: _front_tucked(plan, geometry, down_x + down, rear_x + up + e + r + params.landing_gap_m,
                                    rear_tuck, y, lambda: _pair_steps(plan, rear, "StepDown", rear_x + up, top,
                                                                 rear_x + up + down, -H, apex, side_z, y, geometry,
                                                                 slack))]
    if any(step() is False for step in steps):
        return None
    _home(plan, geometry, params, d, rear_x + up + down, y)
    return plan


def _least_tucked(planner, box, geometry, params, height, start_q, rejected):
    """The executable plan of ``planner`` (step_over or step_on) with the pelvis ``height`` (m)
    up and the least tucks of ``params.tucks_m``, and the last rejected plan (``rejected`` when
    none was built). A front wheel's lift without support margin asks for more front tuck, a
    rear wheel's for more rear tuck (the two pairs step apart), any other failure for both."""
    tucks, front, rear = params.tucks_m, 0, 0
    while front < len(tucks) and rear < len(tucks):
        build = functools.partial(planner, box, geometry, params, height, tucks[front], tucks[rear])
        plan = geometry.prefetch(build)  # the plan's leg searches run together
        if plan is None:  # the searches and the reach do not depend on the tucks: no tuck has a plan
            return None, rejected
        failure = first_failure(plan, geometry, params, start_q)
        if failure is None:
            shortened = f"{tucks[front]:.2f} m"
            if front != rear:
                shortened += f" while the front pair steps, {tucks[rear]:.2f} m while the rear pair does"
            plan.reason += f"; pelvis {height:.3f} m up, support polygon shortened by {shortened}"
            return plan, rejected
        rejected, leg = plan, failure.unsupported
        front += leg is None or leg in geometry.front
        rear += leg is None or leg in geometry.rear
    return None, rejected


def plan_crossing(box, geometry, params, disabled, around_possible, start_q=None):
    """The Plan for one obstacle ``box`` (a segmentation Box) without the primitives in
    ``disabled``, executable from the legs' joint angles ``start_q`` (leg -> angles; default
    the IK's first choice at home). ``around_possible()`` says whether an A* detour exists.
    Raises UserError when every usable primitive fails."""
    disabled = set(disabled)
    geometry.forget()  # every plan starts cold: its planning time is the whole search
    if box.height_m < params.drive_max_height_m and "Drive" not in disabled:
        return Plan(["Drive"], [], f"{box.height_m:.3f} m is below {params.drive_max_height_m} m: drive over",
                    box.depth_m)
    prefer_around = box.width_m <= params.around_max_width_m or box.height_m > params.max_step_height_m
    tried = []
    if prefer_around and "DriveAround" not in disabled:
        if around_possible():
            return Plan(["DriveAround"], [Action("around", "DriveAround")],
                        f"{box.width_m:.3f} m wide / {box.height_m:.3f} m high: drive around", box.depth_m)
        tried.append("DriveAround: no path on the occupancy grid")
    # StepOn variants, the plainest first: the rear pair stepping on from its farthest reach, then from
    # nearer (all four on top), each without and with a roll back on the top
    step_ons = [functools.partial(step_on, back_m=back, all_on_top=on) for on in (False, True)
                for back in params.top_rollbacks_m]
    for name, planners, needs in (("StepOver", [step_over], {"StepOver", "Reshape"}),
                                  ("StepOn/StepDown", step_ons, {"StepOn", "StepDown", "Reshape"})):
        if needs & disabled:
            continue
        rejected = None
        # the searches most likely to fail (the first swings) of every pelvis height, in one set of IK rounds
        first = params.tucks_m[0]
        geometry.speculate([functools.partial(planners[0], box, geometry, params, height, first, first)
                            for height in params.body_heights_m])
        # the pelvis height and the support polygon are regulated too: the lowest, least reshaped that works
        for planner in planners:
            for height in params.body_heights_m:
                plan, rejected = _least_tucked(planner, box, geometry, params, height, start_q, rejected)
                if plan is not None:
                    return plan
        why = "no swing of the legs clears it" if rejected is None else unexecutable(rejected, geometry, params, start_q)
        tried.append(f"{name}: {why} at pelvis heights {list(params.body_heights_m)} m")
    if not prefer_around and "DriveAround" not in disabled and around_possible():
        return Plan(["DriveAround"], [Action("around", "DriveAround")], "no stepping plan: drive around",
                    box.depth_m)
    raise UserError(f"controller centauro: no plan crosses the obstacle {box.depth_m:.2f} x {box.width_m:.2f} x "
                    f"{box.height_m:.2f} m at ({box.center_xy[0]:.2f}, {box.center_xy[1]:.2f}) with disabled "
                    f"primitives [{', '.join(sorted(disabled))}]: {'; '.join(tried) or 'all disabled'}")
