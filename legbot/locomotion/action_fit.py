"""The titan8 actions' lengths fitted to a robot's legs.

c1 (eq 19: a 200 mm step with 50 mm lifts) and the actions' margins are TITAN-VIII's. A robot
whose legs cannot make that step in its crawl (a smaller quadruped) gets every length of
ActionParams shrunk by one factor: the largest, in steps of ``SCALE_STEP``, at which a default
cycle from the standing pose reaches every foot target. The legbot titan8 robot reaches the
full step, so its parameters stay the paper's.
"""

import dataclasses

from legbot.locomotion.crawl import check_phases, plan_cycle
from legbot.robots import UnreachableError

SCALE_STEP = 0.05
MIN_SCALE = 0.2
_LENGTHS = ("swing_clearance_m", "edge_margin_m", "body_clearance_m", "max_stride_m", "max_crab_m",
            "min_step_m", "detour_gap_m", "max_body_rise_m")


def scaled_params(params, scale):
    """``params`` (ActionParams) with c1 and every length multiplied by ``scale``."""
    c1 = params.default
    default = dataclasses.replace(c1, dx_m=c1.dx_m * scale, dy_m=c1.dy_m * scale, dz_m=c1.dz_m * scale,
                                  up_m=tuple(u * scale for u in c1.up_m),
                                  down_m=tuple(d * scale for d in c1.down_m))
    return dataclasses.replace(params, default=default, **{f: getattr(params, f) * scale for f in _LENGTHS})


def _reaches(executor, params):
    try:
        phases = plan_cycle(executor.planning_state, params.default, executor.geometry, executor.timing)
        check_phases(phases, executor.legs, executor.timing)
    except UnreachableError:
        return False
    return True


def fitted_params(executor, params):
    """``params`` scaled down (see the module docstring) until a default cycle from the
    executor's standing pose is reachable; raises UnreachableError naming the robot's limit
    when not even ``MIN_SCALE`` of c1 is."""
    steps = round((1.0 - MIN_SCALE) / SCALE_STEP)
    for k in range(steps + 1):
        scale = 1.0 - k * SCALE_STEP
        candidate = params if k == 0 else scaled_params(params, scale)
        if _reaches(executor, candidate):
            return candidate
    raise UnreachableError(f"the legs cannot make a default crawl step of even {MIN_SCALE:.0%} of c1 "
                           f"({MIN_SCALE * params.default.dx_m * 1000:.0f} mm)")
