"""The titan8 actions' lengths fitted to a robot's legs.

c1 (eq 19: a 200 mm step with 50 mm lifts) and the actions' margins are TITAN-VIII's. A robot
whose legs cannot make that step in its crawl (a smaller quadruped) gets every length of
ActionParams shrunk by one factor: the largest, in steps of ``SCALE_STEP``, at which a default
cycle from the standing pose reaches every foot target. The detour's sideways step
(``max_crab_m``) is then shrunk the same way on its own, until a crab cycle each way reaches:
hips that abduct less than TITAN-VIII's limit it more than the forward reach does. The legbot
titan8 robot reaches the full steps, so its parameters stay the paper's.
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


def _reaches(executor, *vectors):
    try:
        for vector in vectors:
            phases = plan_cycle(executor.planning_state, vector, executor.geometry, executor.timing)
            check_phases(phases, executor.legs, executor.timing)
    except UnreachableError:
        return False
    return True


def _largest(make, fits):
    """The first of make(s) for s = 1, 1 - SCALE_STEP, ..., MIN_SCALE that fits; None if none does."""
    steps = round((1.0 - MIN_SCALE) / SCALE_STEP)
    for k in range(steps + 1):
        candidate = make(1.0 - k * SCALE_STEP)
        if fits(candidate):
            return candidate
    return None


def fitted_params(executor, params):
    """``params`` scaled down (see the module docstring) until a default cycle and a crab
    cycle each way from the executor's standing pose are reachable; raises UnreachableError
    naming the robot's limit when not even ``MIN_SCALE`` of either is."""
    fitted = _largest(lambda s: scaled_params(params, s), lambda p: _reaches(executor, p.default))
    if fitted is None:
        raise UnreachableError(f"the legs cannot make a default crawl step of even {MIN_SCALE:.0%} of c1 "
                               f"({MIN_SCALE * params.default.dx_m * 1000:.0f} mm)")

    def crabs_reach(dy):
        return _reaches(executor, *(dataclasses.replace(fitted.default, dx_m=0.0, dy_m=d) for d in (dy, -dy)))

    crab = _largest(lambda s: fitted.max_crab_m * s, crabs_reach)
    if crab is None:
        raise UnreachableError(f"the legs cannot make a sideways crawl step of even {MIN_SCALE:.0%} of "
                               f"{fitted.max_crab_m * 1000:.0f} mm")
    return dataclasses.replace(fitted, max_crab_m=crab)
