"""The cpg controller's scenario parameters (``controller.params`` of ``controller: cpg``) and
the speed stimulus S_STIM they describe (the AQuRo paper, Table 6 and sec. 3)."""

import dataclasses

from legbot.config import MAX_DURATION_S, MIN_RATE_HZ, PERIOD_LIMIT_DOC, RATE_LIMIT_DOC, field
from legbot.locomotion.cpg_network import CpgConstants


@dataclasses.dataclass(frozen=True)
class StimulusParams:
    """S_STIM over time: ``start`` plus ``per_step`` per CPG step, capped at ``max``."""

    start: float = field(1.5, doc="S_STIM at CPG step 0", min=0)
    per_step: float = field(0.0, doc="S_STIM added per CPG step (the paper's ramp: 1/1200 = 0.000833)", min=0)
    max: float = field(4.0, doc="largest S_STIM of a ramp, at least start", gt=0)

    def __post_init__(self):
        if self.per_step and self.max < self.start:  # the ramp began at max: start was ignored
            raise ValueError(f"max: expected a value >= start ({self.start:g}) for a ramp, found {self.max:g}")


MAX_INJURY_STEP = round(MAX_DURATION_S / CpgConstants.dt)  # the CPG steps of the longest run


@dataclasses.dataclass(frozen=True)
class InjuryParams:
    """One leg injured from a CPG step on."""

    leg: str = field(doc="leg name of the robot card (the paper: RF at step 1380, LH at 1400)")
    # a step past the longest run never came: an injury experiment without the injury, exit 0
    at_step: int = field(doc=f"CPG step (0.01 s each) at which the leg is injured, at most {MAX_INJURY_STEP:,} "
                             f"(the longest run)", min=0, max=MAX_INJURY_STEP)


@dataclasses.dataclass(frozen=True)
class CpgParams:
    """Parameters of the cpg controller."""

    stimulus: StimulusParams = field(factory=StimulusParams, doc="speed stimulus S_STIM, constant or a ramp")
    injured: tuple[InjuryParams, ...] = field((), doc="legs injured during the run: [{leg, at_step}]")
    step_length_m: float = field(0.08, doc="stride: the foot lands this far ahead of where stance ends",
                                 unit="m", gt=0, max=0.2)
    step_height_m: float = field(0.04, doc="swing lift of the foot", unit="m", gt=0, max=0.1)
    swing_s: float = field(1.2, doc=f"longest swing duration, sways included, {PERIOD_LIMIT_DOC}", unit="s", gt=0,
                           max=MAX_DURATION_S)
    swing_fraction: float = field(0.4, doc="a swing takes at most this fraction of the leg's last cycle",
                                  gt=0, max=0.9)
    sway_m: float = field(0.1, doc="static balance: before a foot lifts, every foot shifts so that the body moves "
                                    "over the support of the feet that stay down; at most this far",
                          unit="m", min=0, max=0.2)
    balance_margin_m: float = field(0.05, doc="the body's centre is moved this far inside a support triangle "
                                              "(held back this far from a two-foot line towards the lifted feet)",
                                    unit="m", min=0)
    # 0.1 s: the shift follows the default 0.48 s sway ramp to 79 % by lift-off (0.2 s: 62 %, and the
    # pace, whose shift is half the track, then rocks its stance paws off the ground)
    sway_tau_s: float = field(0.1, doc=f"time constant of the balance shift's low-pass, {PERIOD_LIMIT_DOC}", unit="s",
                              gt=0, max=MAX_DURATION_S)
    sway_fraction: float = field(0.4, doc="part of a swing at its start spent swaying before the foot lifts "
                                          "(and at its end swaying back after it lands)", min=0, max=0.45)
    contact_sensor: str = field("", doc="name of the foot_contact sensor; empty: the first one")
    perception_hz: float = field(0.0, doc=f"DD-GNG map updates per second from the tof sensors (merged), "
                                          f"{RATE_LIMIT_DOC}; 0: off",
                                 unit="Hz", min=0)
    redirect_clearance_m: float = field(0.04, doc="a swing lands at least this far (x-y) from unsafe nodes",
                                        unit="m", gt=0)
    detect_rungs: bool = field(False, doc="find vertical-ladder rungs in the map (a ladder_rungs decision "
                                          "whenever the rung count changes)")
    obstacle_min_height_m: float = field(0.01, doc="unsafe nodes lower than this above the ground around a landing "
                                                   "point do not redirect its swing", unit="m", min=0)
    max_redirect_m: float = field(0.08, doc="farthest a swing's landing point may move", unit="m", gt=0)
    redirect_swing_s: float = field(0.15, doc="after a redirect the rest of the lift takes at least this long (the "
                                              f"swing slows down), {PERIOD_LIMIT_DOC}", unit="s", gt=0,
                                    max=MAX_DURATION_S)
    redirect_lift_m: float = field(0.02, doc="after a redirect the foot keeps this far above the obstacle's highest "
                                             "node until it is over its new landing point", unit="m", min=0)
    stop_at_goal: bool = field(True, doc="stop stepping at the goal (from the body_pose sensor, if any) and "
                                         "finish once every paw is down")
    goal_stop_fraction: float = field(0.5, doc="stop once closer to the goal than this fraction of its tolerance "
                                               "(the swings under way still carry the body on)", gt=0, max=1)

    def __post_init__(self):
        if 0 < self.perception_hz < MIN_RATE_HZ:
            raise ValueError(f"perception_hz: expected 0 (off) or a rate {RATE_LIMIT_DOC}, found {self.perception_hz!r}")


def stimulus(params, cpg_step):
    """S_STIM at CPG step ``cpg_step``."""
    return min(params.max, params.start + params.per_step * cpg_step) if params.per_step else params.start
