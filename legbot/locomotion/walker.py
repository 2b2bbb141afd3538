"""The gait engine: every leg's foot target in the body frame over time.

Frames: the body frame is the robot's base frame, x forward, y left, z up; lengths in m,
times in s, angles in rad. Each leg's foot moves around its neutral point: in support it
moves backwards with the commanded body motion, in swing it follows eqs 2-4 of the tactile
hexapod paper (legbot.locomotion.trajectory) from where it lifted off to its next foothold.

Step parameters follow the paper's rule (eqs 5-7): a step's length and height are fixed at
that leg's lift-off and never change during the swing; a request for a leg takes effect at its
next lift-off. The stroke direction and turn change the support motion at once and the swing
targets from each leg's next lift-off.
"""

import dataclasses
import math

import numpy as np

from legbot.locomotion.trajectory import swing_xyz


def mean_speed(gait, period_s, step_length_m):
    """Mean body speed (m/s) of ``gait`` with cycle ``period_s`` (s) and stroke ``step_length_m`` (m).

    A support foot covers the stroke while it moves relative to the body: the whole support
    phase, or only the all-feet-down time of an intermittent gait, when the body rests otherwise.
    """
    moving = gait.stance_motion_fraction()
    return step_length_m / (moving * period_s) * (moving if gait.intermittent else 1.0)


def _rotate(xy, angle):
    c, s = math.cos(angle), math.sin(angle)
    return c * xy[0] - s * xy[1], s * xy[0] + c * xy[1]


@dataclasses.dataclass
class _Leg:
    # points are tuples of floats: scalar maths, the same operations as elementwise numpy
    neutral: tuple
    xy: tuple
    step: int = 0
    swinging: bool = False
    start_xy: tuple | None = None
    target_xy: tuple | None = None
    length: float = 0.0
    height: float = 0.0
    z: float = 0.0
    request: tuple | None = None
    last_step: bool = False
    resting: bool = False


class Walker:
    """Foot targets for ``gait`` around the neutral foot points ``neutral_feet`` (leg -> xyz, m).

    ``period_s`` is the gait cycle (s); ``step_length_m`` the stroke l of a foot relative to the
    body during one support phase and ``step_height_m`` the swing height h (m). The gait clock
    starts at ``start_t`` (s) with every foot on its neutral point.
    """

    def __init__(self, gait, neutral_feet, period_s, step_length_m, step_height_m, start_t=0.0):
        missing = [leg for leg in neutral_feet if leg not in dict(gait.offsets)]
        if missing:
            raise ValueError(f"gait {gait.name!r} has no phase for leg(s) {', '.join(missing)}")
        if period_s <= 0:
            raise ValueError(f"the gait period must be positive, got {period_s} s")
        self.gait = gait
        self.period_s = period_s
        self.step_length_m = step_length_m
        self.step_height_m = step_height_m
        self.direction_rad = 0.0
        self.turn_rad = 0.0
        self.stopping = False
        self.last_lift_offs = ()
        self._legs = {}
        for name, xyz in neutral_feet.items():
            neutral = tuple(float(v) for v in xyz)
            self._legs[name] = _Leg(neutral, neutral[:2], z=neutral[2])
        self._motion_fraction = gait.stance_motion_fraction()
        self._start_t = start_t
        self._t = start_t
        self._phases = (None, {})  # (t, leg -> phase) of the last advance()

    @property
    def legs(self):
        """Leg names, in the order given."""
        return tuple(self._legs)

    @property
    def stopped(self):
        """True once stop() was called and every foot is down on its neutral point."""
        return self.stopping and all(leg.resting for leg in self._legs.values())

    def cycles(self, t):
        """Gait cycles since the start at time ``t`` (s)."""
        return (t - self._start_t) / self.period_s

    @property
    def start_t(self):
        """Time (s) at which the gait clock started."""
        return self._start_t

    def steer(self, step_length_m, direction_rad=0.0, turn_rad=0.0):
        """Set the stroke: length (m), direction (rad, body frame) and body turn per stroke (rad).

        The support motion changes at once; swing targets change from each leg's next lift-off.
        """
        self.step_length_m = step_length_m
        self.direction_rad = direction_rad
        self.turn_rad = turn_rad

    def request_step(self, leg, length_m, height_m):
        """Use step length (m) and height (m) for ``leg``'s next step only, from its next lift-off."""
        if leg not in self._legs:
            raise KeyError(f"no leg {leg!r}; legs are {', '.join(self._legs)}")
        self._legs[leg].request = (length_m, height_m)

    def stop(self):
        """Stop cleanly: support feet stand still and each leg steps back to its neutral point."""
        self.stopping = True

    def _target(self, leg, length):
        # the foothold half a stroke ahead: turned by half the turn, shifted by half the length
        x, y = _rotate(leg.neutral, self.turn_rad / 2)
        return (x + math.cos(self.direction_rad) * length / 2, y + math.sin(self.direction_rad) * length / 2)

    def _lift_off(self, leg):
        leg.start_xy = leg.xy
        if self.stopping:
            leg.length, leg.height, leg.last_step = 0.0, self.step_height_m, True
            leg.target_xy = leg.neutral[:2]
        else:
            leg.length, leg.height = leg.request or (self.step_length_m, self.step_height_m)
            leg.target_xy = self._target(leg, leg.length)
        leg.request = None
        leg.step += 1
        leg.swinging = True

    def update(self, t):
        """Advance to time ``t`` (s) and return leg -> foot target xyz (m, body frame, arrays).

        Call at least a few times per swing; ``last_lift_offs`` then lists the legs that lifted
        off during this call.
        """
        self.advance(t)
        return self.feet()

    def advance(self, t):
        """update() with the foot targets as (x, y, z) float tuples, for a control loop."""
        dt = t - self._t
        if dt < 0:
            raise ValueError(f"time went backwards: {t} s after {self._t} s")
        self._t = t
        cycles = self.cycles(t)
        swing_fraction = self.gait.swing_fraction
        swing_s = swing_fraction * self.period_s
        phases = {name: self.gait.leg_phase(name, cycles) for name in self._legs}
        self._phases = (t, phases)  # status() at this t reuses them
        swing_now = {name: phase < swing_fraction for name, phase in phases.items()}  # Gait.in_swing
        moving = not self.stopping and not (self.gait.intermittent and any(
            swing_now[name] and not leg.resting for name, leg in self._legs.items()))
        speed = self.step_length_m / (self._motion_fraction * self.period_s)
        turn_rate = self.turn_rad / (self._motion_fraction * self.period_s)
        if moving:
            turned = -turn_rate
            shift_x, shift_y = -math.cos(self.direction_rad) * speed, -math.sin(self.direction_rad) * speed
        else:
            turned, shift_x, shift_y = 0.0, 0.0, 0.0

        def support(leg, duration, turn=None):
            # a support foot stays put on the ground while the body moves and turns
            c, s = turn or (math.cos(turned * duration), math.sin(turned * duration))
            x, y = leg.xy
            leg.xy = (c * x - s * y + shift_x * duration, s * x + c * y + shift_y * duration)

        turn_dt = (math.cos(turned * dt), math.sin(turned * dt))  # the turn of a whole step, shared

        lifted = []
        for name, leg in self._legs.items():
            if leg.resting:
                continue
            since = phases[name] * self.period_s  # time since this leg's lift-off
            if swing_now[name] and not leg.swinging:
                support(leg, max(0.0, dt - since))  # the support motion up to the lift-off instant
                if self.stopping and np.linalg.norm(np.subtract(leg.xy, leg.neutral[:2])) < 1e-3:
                    leg.resting = True
                    continue
                self._lift_off(leg)
                lifted.append(name)
            elif leg.swinging and not swing_now[name]:
                leg.xy, leg.z, leg.swinging = leg.target_xy, leg.neutral[2], False
                leg.resting = leg.last_step
                support(leg, min(dt, since - swing_s))  # since touchdown
                continue
            if leg.swinging:
                x, y, lift = swing_xyz(leg.start_xy, leg.target_xy, leg.height, since / swing_s)
                leg.xy, leg.z = (x, y), leg.neutral[2] + lift
            else:
                support(leg, dt, turn_dt)
        self.last_lift_offs = tuple(lifted)
        return {name: (leg.xy[0], leg.xy[1], leg.z) for name, leg in self._legs.items()}

    def feet(self):
        """Leg -> current foot target xyz (m, body frame)."""
        return {name: np.array([leg.xy[0], leg.xy[1], leg.z]) for name, leg in self._legs.items()}

    def status(self):
        """Leg -> {step, phase, swing, length_m, height_m}: step index (lift-offs so far), phase
        in [0, 1) since the last lift-off, and the current step's length and height."""
        t, phases = self._phases
        if t != self._t:
            cycles = self.cycles(self._t)
            phases = {name: self.gait.leg_phase(name, cycles) for name in self._legs}
        return {name: {"step": leg.step, "phase": round(phases[name], 4),
                       "swing": leg.swinging, "length_m": leg.length, "height_m": leg.height}
                for name, leg in self._legs.items()}
