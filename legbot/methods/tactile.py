"""The ``tactile`` controller: open-loop walking with per-leg obstacle steps on a plate signal.

Tactile hexapod paper, sec. 2.4 and 3.3. The robot walks straight along its start heading with
the wave or the tripod gait for the number of steps that covers the start-goal distance, then
stops with every foot down. It uses no pose feedback (the paper names heading correction as
future work). When the tactile plate on the front of leg i reports a contact, leg i's NEXT step
uses the obstacle-overcoming parameters l_k = 2 l_i (eq 6) and h_k = H + 2 cm (eq 7); the step
after that is a normal one again (l_i, h_i) unless the plate fires again. The Walker fixes a
step's length and height at lift-off, so a switch never happens mid-swing (eq 5 and the text
after eq 7). With ``enabled: false`` the plates are ignored: the blind baseline with the same
gait.

What a "step" is (sec. 3.3: "20 steps were needed to travel 1 m" at 0.013 m/s with the wave
gait, 13 steps at 0.036 m/s with the tripod gait): one gait cycle, in which every leg swings
once. Reading it as one leg's swing would make the wave gait's strokes 30 cm per cycle, far
beyond l_max = 10 cm (eq 15); reading a tripod step as one half cycle would make l_k = 15 cm
> l_max. So the body advances 1/N m per cycle of period T = (1/N) / v s. In legbot's Walker (as
in eqs 2-3) a support foot moves back by the stroke l relative to the body during the support
phase, duty x T, so the body advances l / duty per cycle and l_i = duty / N:
wave (duty 5/6): T = 3.846 s, l_i = 4.17 cm; tripod (duty 1/2): T = 2.137 s, l_i = 3.85 cm.
Both satisfy l_k = 2 l_i <= l_max = 10 cm.

Reach: h_k reaches 10 cm for the large class (H = 8 cm), near the hind legs' limit. A foot
target out of reach is lowered towards the leg's stance height until the IK solves (counted
in the state as ``lowered``); the gait_start decision lists each leg's reachable apex.
"""

import dataclasses
import math

import numpy as np

from legbot.config import MAX_DURATION_S, field
from legbot.errors import UserError
from legbot.locomotion.gaits import GAITS
from legbot.locomotion.walker import Walker
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.readings import first_of_kind
from legbot.robots import UnreachableError

# sec. 3.3: (speed m/s, steps per metre) of each gait in the paper's experiments
PAPER_GAITS = {"wave": (0.013, 20.0), "tripod": (0.036, 13.0)}
OBSTACLE_CLEARANCE_M = 0.02  # eq 7: h_k = H + 2 cm
LENGTH_FACTOR = 2.0  # eq 6: l_k = 2 l_i


@dataclasses.dataclass(frozen=True)
class TactileParams:
    """Parameters of the tactile obstacle-overcoming controller."""

    gait: str = field("wave", doc="gait schedule (the paper's: wave or tripod; any other registered gait, e.g. "
                                  "intermittent_crawl on a quadruped, needs speed_mps and steps_per_m)",
                      choices=tuple(GAITS.names()))
    speed_mps: float | None = field(None, doc="nominal body speed; null: the paper's for the gait "
                                              "(wave 0.013, tripod 0.036)", unit="m/s", gt=0, max=0.2)
    steps_per_m: float | None = field(None, doc="gait cycles (steps) per metre of body travel; null: the "
                                                "paper's (wave 20, tripod 13)", unit="1/m", gt=0, max=100)
    step_height_m: float = field(0.02, doc="initial step height h_i (eq 5); the paper sets it 'to minimum' "
                                           "without a number", unit="m", gt=0, max=0.12)
    max_obstacle_height_m: float = field(0.05, doc="known maximum obstacle height H of the terrain class "
                                                   "(small 0.05, large 0.08); h_k = H + 2 cm (eq 7)",
                                         unit="m", gt=0, max=0.10)
    enabled: bool = field(True, doc="react to the plates; false: the blind baseline with the same gait")


def paper_gait(params):
    """(speed m/s, steps per metre) of ``params``, the paper's values where left null (UserError
    for a gait the paper did not use with either left null)."""
    if params.gait not in PAPER_GAITS and (params.speed_mps is None or params.steps_per_m is None):
        raise UserError(f"controller.params.gait: the paper gives no speed and steps per metre for gait "
                        f"{params.gait!r}; set speed_mps and steps_per_m")
    speed, steps = PAPER_GAITS.get(params.gait, (None, None))
    return (params.speed_mps or speed, params.steps_per_m or steps)


def step_geometry(gait, speed_mps, steps_per_m):
    """(period T s, stroke l_i m) for ``gait`` advancing 1 / steps_per_m m per cycle at speed_mps.

    The body advances l / duty per cycle in the Walker (a support foot covers the stroke l in
    duty x T), so l_i = duty / steps_per_m; see the module docstring.
    """
    advance = 1.0 / steps_per_m
    return advance / speed_mps, gait.duty_factor * advance


@CONTROLLERS.register("tactile")
class TactileController(Controller):
    """Open-loop walk of a whole number of steps; obstacle steps on plate contacts (eqs 5-7)."""

    Params = TactileParams
    required_sensors = ("tactile",)
    read_sensors = ("tactile",)

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        self.gait = GAITS.get(params.gait, where="controller.params.gait").for_robot(robot)
        speed, steps_per_m = paper_gait(params)
        self.period_s, self.l_i = step_geometry(self.gait, speed, steps_per_m)
        if self.period_s > MAX_DURATION_S:  # speed_mps 1e-300: a gait cycle of 1e298 s, a run that never stepped
            raise UserError(f"controller.params.speed_mps: expected a speed that completes a gait cycle within "
                            f"{MAX_DURATION_S:,.0f} s (the longest run) at {steps_per_m:g} steps per metre, "
                            f"at least {1.0 / (steps_per_m * MAX_DURATION_S):.3g} m/s, found {speed:g} m/s")
        self.h_i = params.step_height_m
        self.l_k = LENGTH_FACTOR * self.l_i  # eq 6
        self.h_k = params.max_obstacle_height_m + OBSTACLE_CLEARANCE_M  # eq 7
        distance = math.dist(context.start_xy, context.goal_xy)
        self.n_steps = max(1, round(distance * steps_per_m))
        self.plate_leg = {leg.tactile_link: leg.name for leg in robot.legs if leg.tactile_link}
        if params.enabled and not self.plate_leg:
            raise UserError(f"controller.params.enabled: robot {robot.name!r} has no tactile_link on any leg")
        self._check_normal_reach()
        self.walker = None
        self.pending = {leg.name: False for leg in robot.legs}  # obstacle step requested, not lifted yet
        self.obstacle_step = {leg.name: False for leg in robot.legs}  # the current step is an obstacle step
        self.lowered = 0

    def _check_normal_reach(self):
        """UserError unless every leg reaches the normal step's apex and both stroke ends."""
        for leg in self.robot.legs:
            neutral = np.asarray(leg.neutral_foot_xyz, dtype=float)
            for point in ((-self.l_i / 2, 0, 0), (self.l_i / 2, 0, 0), (0, 0, self.h_i)):
                try:
                    leg.ik(neutral + point)
                except UnreachableError as exc:
                    raise UserError(f"controller.params: the normal step (l_i {self.l_i:.3f} m, h_i "
                                    f"{self.h_i:.3f} m) is beyond robot {self.robot.name!r}'s reach: "
                                    f"{exc}") from None

    def _apex(self, leg):
        """Highest reachable lift (m, <= h_k) at the obstacle step's mid-swing point of ``leg``."""
        neutral = np.asarray(leg.neutral_foot_xyz, dtype=float)
        mid = neutral + np.array([(self.l_k - self.l_i) / 4, 0.0, 0.0])
        for lift in np.arange(self.h_k, 0.0, -0.005):
            try:
                leg.ik(mid + np.array([0.0, 0.0, lift]))
                return round(float(lift), 3)
            except UnreachableError:
                continue
        return 0.0

    def _start(self, t):
        feet = {leg.name: leg.neutral_foot_xyz for leg in self.robot.legs}
        self.walker = Walker(self.gait, feet, self.period_s, self.l_i, self.h_i, start_t=t)
        return {"kind": "gait_start", "gait": self.gait.name, "period_s": self.period_s, "l_i_m": self.l_i,
                "h_i_m": self.h_i, "l_k_m": self.l_k, "h_k_m": self.h_k, "n_steps": self.n_steps,
                "advance_per_step_m": self.l_i / self.gait.duty_factor,
                "swing_s": self.gait.swing_fraction * self.period_s,
                "enabled": self.params.enabled,
                "reachable_apex_m": {leg.name: self._apex(leg) for leg in self.robot.legs}}

    def _plates(self, readings):
        """Leg names whose plate is touched in the latest tactile reading."""
        plates = first_of_kind(readings, "tactile")
        if plates is None:
            return ()
        return tuple(self.plate_leg[link] for link, on in plates.values["touched"].items()
                     if on and link in self.plate_leg)

    def _react(self, t, touched):
        """Request the obstacle step for each touched leg's next step (eqs 5-7); the decisions."""
        decisions = []
        status = self.walker.status() if touched else None
        for leg in touched:
            if self.pending[leg]:
                continue
            self.walker.request_step(leg, self.l_k, self.h_k)
            self.pending[leg] = True
            decisions.append({"kind": "obstacle_step", "leg": leg, "step_index": status[leg]["step"] + 1,
                              "reason": "tactile", "l_m": self.l_k, "h_m": self.h_k,
                              "sensed_during": "swing" if status[leg]["swing"] else "support"})
        return decisions

    def _lift_offs(self):
        """Decisions for the legs that lifted off in the last update: back to normal steps."""
        decisions = []
        status = self.walker.status() if self.walker.last_lift_offs else None
        for leg in self.walker.last_lift_offs:
            was_obstacle = self.obstacle_step[leg]
            self.obstacle_step[leg] = self.pending[leg] and not self.walker.stopping
            self.pending[leg] = False
            if was_obstacle and not self.obstacle_step[leg] and not self.walker.stopping:
                decisions.append({"kind": "normal_step", "leg": leg, "step_index": status[leg]["step"],
                                  "reason": "no plate contact during the obstacle step", "l_m": self.l_i,
                                  "h_m": self.h_i})
        return decisions

    def _ik(self, leg, foot):
        """Joint angles for ``foot``; an unreachable target is lowered towards stance height."""
        try:
            return leg.ik(foot)
        except UnreachableError:
            pass
        ground = float(leg.neutral_foot_xyz[2])
        for fraction in np.linspace(0.95, 0.0, 20):
            try:
                angles = leg.ik(np.array([foot[0], foot[1], ground + fraction * (foot[2] - ground)]))
                self.lowered += 1
                return angles
            except UnreachableError:
                continue
        raise RuntimeError(f"leg {leg.name}: foot target {np.round(foot, 3).tolist()} m is out of reach "
                           "even on the ground")

    def step(self, t, readings):
        """Joint targets from the IK of the walker's foot targets; see the module docstring."""
        decisions = []
        if self.walker is None:
            decisions.append(self._start(t))
        touched = self._plates(readings)
        if self.walker.cycles(t) >= self.n_steps and not self.walker.stopping:
            self.walker.stop()
            decisions.append({"kind": "gait_stop", "reason": f"walked the planned {self.n_steps} steps"})
        if self.params.enabled and not self.walker.stopping:
            decisions += self._react(t, touched)
        was_stopped = self.walker.stopped
        feet = self.walker.advance(t)
        decisions += self._lift_offs()
        if self.walker.stopped and not was_stopped:
            decisions.append({"kind": "standing", "reason": "every foot down on its neutral point"})
        legs = self.walker.status()
        for name, leg in legs.items():
            leg["obstacle_step"] = self.obstacle_step[name]
            leg["pending"] = self.pending[name]
            leg["plate"] = name in touched
        targets = {}
        for leg in self.robot.legs:
            targets.update(zip(leg.joints, self._ik(leg, feet[leg.name])))
        state = {"cycle": round(self.walker.cycles(t), 4), "steps_planned": self.n_steps,
                 "lowered": self.lowered, "legs": legs}
        return Command(joint_positions=targets, decisions=decisions, state=state, finished=self.walker.stopped)
