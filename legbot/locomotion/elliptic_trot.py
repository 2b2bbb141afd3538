"""Elliptical foot trajectories of a reactive trot whose origins shift by foothold corrections.

The hyq paper's Reactive Controller Framework (sec. VI-A, after Barasuol et al. 2013) drives
every foot with an oscillator that traces an ellipse around an origin: during swing the foot
follows the upper half of the ellipse (semi-axes L/2 along the stroke, the step height h up),
during stance it returns on the ground along the stroke. A foothold correction moves the
ellipse's origin by Delta_O = (dx, dy, dz); the origin follows its target through a first-order
filter whose time constant is one eighth of the swing time (sec. VI-D), so corrections never
jump. Frames: the base frame (x forward, y left, z up), lengths in m, times in s.

Each leg's stroke length is fixed at its lift-off from the commanded forward velocity
(L = v T_stance), so a step never changes length mid-air; only the origin moves.

A swing may be *shaped* (``correct(..., shaped=True)``, for a step over an obstacle or with a
correction): the paper does not say where along the swing the origin shift is applied, and
applying it at once moved a foot that was still low horizontally into bar faces. A shaped
swing lifts first and shifts after: the foot rises to its apex (which may be raised above the
step height) over the first RISE_FRACTION of the swing, moves horizontally (stroke and origin
shift) between SHIFT_START and 1 - SHIFT_START, and comes down over the last RISE_FRACTION; a
rise of the origin (stepping up) is taken during the lift, a fall (stepping down) during the
descent; a foot that lifts off just in front of a face backs off from it while it lifts.
"""

import dataclasses
import math

import numpy as np

RISE_FRACTION = 0.3  # share of a shaped swing spent lifting to the apex (and coming down)
SHIFT_START = 0.2  # a shaped swing moves horizontally only between this share and 1 minus it


def smoothstep(x):
    """0 below 0, 1 above 1 and 3 x^2 - 2 x^3 between (zero slope at both ends)."""
    x = min(1.0, max(0.0, x))
    return x * x * (3.0 - 2.0 * x)


@dataclasses.dataclass
class _LegState:
    neutral: np.ndarray
    origin: np.ndarray  # the filtered Delta_O (m)
    target: np.ndarray  # the Delta_O the filter moves towards (m)
    length: float = 0.0
    lateral: float = 0.0  # the stroke's y component (m), from the turn
    swinging: bool = False
    step: int = 0
    start_origin: np.ndarray = None  # the origin at this swing's lift-off (m)
    apex_m: float | None = None  # this swing's apex height above its origin (None: the step height)
    shaped: bool = False  # lift first, shift after (see the module docstring)
    retreat_m: float = 0.0  # how far a shaped swing backs off while it lifts (m)


class EllipticTrot:
    """Foot targets of ``gait`` at step frequency ``frequency_hz`` around ``neutral_feet``.

    ``neutral_feet``: leg -> neutral foot point (m, base frame). ``step_height_m``: h.
    ``filter_speedup``: how many times faster than the swing the origin filter responds
    (the paper: 8). The gait clock starts at ``start_t`` (s).
    """

    def __init__(self, gait, neutral_feet, frequency_hz, step_height_m, filter_speedup=8.0, start_t=0.0):
        self.gait = gait
        self.period_s = 1.0 / frequency_hz
        self.step_height_m = step_height_m
        self.swing_s = gait.swing_fraction * self.period_s
        self.stance_s = gait.duty_factor * self.period_s
        self.tau_s = self.swing_s / filter_speedup  # sec. VI-D: eight times faster than the swing
        self.start_t = start_t
        self.velocity_mps = 0.0
        self.turn_rad = 0.0  # body yaw per stance
        self.height_scale = 1.0  # the controller may ramp the step height up at the start
        self._last_t = start_t
        self.legs = {name: _LegState(np.asarray(xyz, dtype=float), np.zeros(3), np.zeros(3))
                     for name, xyz in neutral_feet.items()}

    def cycles(self, t):
        """Gait cycles since the start at time ``t`` (s)."""
        return (t - self.start_t) / self.period_s

    def phase(self, leg, t):
        """(in swing, progress in [0, 1) of the current swing or stance) of ``leg`` at ``t``."""
        phase = self.gait.leg_phase(leg, self.cycles(t))
        swing = self.gait.swing_fraction
        if phase < swing:
            return True, phase / swing
        return False, (phase - swing) / (1.0 - swing)

    def command(self, velocity_mps, turn_rad=0.0):
        """Set the commanded forward velocity (m/s) and body yaw per stance (rad, counter-clockwise);
        each leg takes them up at its next lift-off."""
        self.velocity_mps = float(velocity_mps)
        self.turn_rad = float(turn_rad)

    def correct(self, leg, offset_xyz, apex_m=None, shaped=False, retreat_m=0.0):
        """Move ``leg``'s ellipse origin towards ``offset_xyz`` (m, base frame) through the filter;
        for the current swing, ``apex_m`` (m above the origin; None: the step height), whether it
        is ``shaped`` (lift first, shift after) and, if so, how far it backs off while lifting."""
        state = self.legs[leg]
        state.target = np.asarray(offset_xyz, dtype=float)
        state.apex_m = apex_m
        state.shaped = bool(shaped)
        state.retreat_m = float(retreat_m)

    def retarget_xy(self, leg, offset_xy):
        """Move ``leg``'s origin target in x and y only (m, base frame), keeping its swing's shape."""
        self.legs[leg].target[:2] = np.asarray(offset_xy, dtype=float)

    def stroke_m(self, velocity_mps):
        """Stroke L (m) that moves the body at ``velocity_mps`` during one stance."""
        return velocity_mps * self.stance_s

    def lift_off_offset(self, leg):
        """Where ``leg``'s current swing lifted off, from its neutral point (m, base frame): its
        origin at lift-off plus the rear end of the stroke."""
        state = self.legs[leg]
        start = state.origin if state.start_origin is None else state.start_origin
        return start + np.array([-state.length / 2.0, -state.lateral / 2.0, 0.0])

    def touchdown_offset(self, leg):
        """Where ``leg``'s current (or next) swing lands, from its neutral point, with no
        correction (m, base frame): the front end of the stroke."""
        return np.array([self.legs[leg].length / 2.0, self.legs[leg].lateral / 2.0, 0.0])

    def update(self, t):
        """Every leg's foot target (m, base frame) at time ``t`` (s); advance the filters."""
        dt = max(0.0, t - self._last_t)
        self._last_t = t
        blend = 1.0 - math.exp(-dt / self.tau_s) if dt > 0 else 0.0
        feet = {}
        for name, leg in self.legs.items():
            swinging, s = self.phase(name, t)
            if swinging and not leg.swinging:  # the stroke is fixed for the whole step
                # turning by theta moves a stance foot at (x, y) by (theta y, -theta x) in the body
                leg.length = self.stroke_m(self.velocity_mps) - self.turn_rad * leg.neutral[1]
                leg.lateral = self.turn_rad * leg.neutral[0]
                leg.step += 1
                leg.start_origin, leg.apex_m, leg.shaped, leg.retreat_m = leg.origin.copy(), None, False, 0.0
            leg.swinging = swinging
            half = np.array([leg.length, leg.lateral]) / 2.0
            apex = self.height_scale * (self.step_height_m if leg.apex_m is None else leg.apex_m)
            if swinging and leg.shaped:
                feet[name] = self._shaped_swing(leg, s, half, apex, blend)
                continue
            leg.origin = leg.origin + (leg.target - leg.origin) * blend  # first-order filter (sec. VI-D)
            if swinging:  # upper half of the ellipse, rear to front end
                offset = np.array([*(-half * math.cos(math.pi * s)), apex * math.sin(math.pi * s)])
            else:  # stance: back along the stroke on the ground
                offset = np.array([*(half * (1.0 - 2.0 * s)), 0.0])
            feet[name] = leg.neutral + leg.origin + offset
        return feet

    @staticmethod
    def _shaped_swing(leg, s, half, apex, blend):
        """The foot target of a shaped swing at progress ``s`` (see the module docstring); the
        scheduled origin still goes through the first-order filter (sec. VI-D)."""
        shift = smoothstep((s - SHIFT_START) / (1.0 - 2.0 * SHIFT_START))
        rise = leg.target[2] >= leg.start_origin[2]
        vertical = smoothstep(s / RISE_FRACTION) if rise else smoothstep((s - 1.0 + RISE_FRACTION) / RISE_FRACTION)
        scheduled = leg.start_origin + (leg.target - leg.start_origin) * np.array([shift, shift, vertical])
        leg.origin = leg.origin + (scheduled - leg.origin) * blend
        lift = smoothstep(min(s, 1.0 - s) / RISE_FRACTION)  # up, hold at the apex, down
        back = leg.retreat_m * smoothstep(s / RISE_FRACTION) * (1.0 - shift)  # off a face while lifting
        return leg.neutral + leg.origin + np.array([*(-half * math.cos(math.pi * shift)), apex * lift]) - [back, 0, 0]

    def status(self, t):
        """leg -> {"swing", "progress", "step", "origin_m"} for the controller's state log."""
        result = {}
        for name, leg in self.legs.items():
            swinging, s = self.phase(name, t)
            result[name] = {"swing": swinging, "progress": round(s, 4), "step": leg.step,
                            "origin_m": [round(float(v), 4) for v in leg.origin]}
            if swinging and leg.shaped and leg.apex_m is not None:
                result[name]["apex_m"] = round(float(leg.apex_m), 4)
        return result
