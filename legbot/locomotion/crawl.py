"""The intermittent crawl gait of the titan8 paper, one unit cycle per movement vector.

Paper (titan8-vision-ultrasonic-behaviors.txt), sec. 4: the gait is an intermittent crawl
(Tsukagoshi et al., 1996) with the leg order 4, 2, 3, 1 in one cycle; TITAN-VIII numbers its
legs 1 = LF, 2 = RF, 3 = LH, 4 = RH, so the order is RH, RF, LH, LF. A unit cycle moves every leg
once (sec. 6). Each cycle executes one movement parameter vector c = [dx dy dz | (up_j, down_j)]
(eq 17): the body translates by (dx, dy, dz) and leg j rises by up_j when it leaves the ground
and descends by down_j before it lands, so its foot ends up_j - down_j higher than it started.

Schedule of one cycle (the intermittent crawl: the body moves only while all four feet are
down; one leg swings at a time):

    swing RH | transfer | swing RF | transfer + body shift dp/2 | swing LH | transfer |
    swing LF | transfer + body shift dp/2

Each transfer also sways the body (all feet down) so that the body origin, taken as the centre
of mass, lies at least ``sway_margin_m`` inside the triangle of the three feet that stay down
during the next swing; this keeps straight walking, crab steps and uneven footholds statically
stable, and it does not change any foothold. The first cycle after standing still is preceded
by one transfer that sways for RH.

Footholds: every foot moves by the cycle's (dx, dy) over the ground, as the body does ("the
traveling distance", eq 17), so each foot keeps its offset from the nominal body at cycle
boundaries (the neutral point, from a standing start). A right foot swings from neutral to dx
ahead of it, a left foot (after the half shift) from dx/2 behind to dx/2 ahead. This lets the
front (or rear) feet of both sides step over an obstacle in the same cycle of dx > its depth.

Frames: the plan frame is the body frame at the executor's start (x forward, y left, z up, its
origin the base link origin standing on flat ground; the ground is at z = -standing height).
The body keeps its start heading (the paper's actions do not turn). Foot targets returned to a
controller are in the body frame. Lengths in m, times in s. The executor that plays planned cycles
over time is legbot.locomotion.crawl_executor.
"""

import dataclasses
import math

import numpy as np

from legbot.robots import UnreachableError

# Leg order of one unit cycle (sec. 4: "4th leg, 2nd leg, 3rd leg and 1st leg").
CRAWL_ORDER = ("RH", "RF", "LH", "LF")


@dataclasses.dataclass(frozen=True)
class CrawlTiming:
    """Durations of one cycle's phases (s) and the shape of a swing.

    A swing rises vertically for ``lift_fraction`` of ``swing_s``, moves horizontally at the
    apex, and descends vertically for the last ``lift_fraction``. A transfer (all feet down)
    lasts ``transfer_s``. A unit cycle takes 4 (swing_s + transfer_s).
    """

    swing_s: float = 0.8
    transfer_s: float = 0.6
    lift_fraction: float = 0.3

    def __post_init__(self):
        if self.swing_s <= 0 or self.transfer_s <= 0:
            raise ValueError(f"swing_s and transfer_s must be positive, got {self.swing_s}, {self.transfer_s}")
        if not 0.0 < self.lift_fraction < 0.5:
            raise ValueError(f"lift_fraction must be in (0, 0.5), got {self.lift_fraction}")

    @property
    def cycle_s(self):
        """Duration of one unit cycle (s)."""
        return 4 * (self.swing_s + self.transfer_s)


@dataclasses.dataclass(frozen=True)
class CrawlGeometry:
    """What the crawl needs of the robot, from its card (m, body frame).

    ``neutral``: leg -> neutral foot point; ``standing_height_m``: base origin above flat
    ground in neutral stance; ``foot_radius_m``: radius of the foot spheres;
    ``body_half_extents_m``: half of the base box (x, y, z); ``sway_margin_m``: least distance
    of the body origin inside the support triangle during a swing.
    """

    neutral: dict
    standing_height_m: float
    foot_radius_m: float
    body_half_extents_m: tuple
    sway_margin_m: float = 0.05

    @classmethod
    def from_card(cls, card, sway_margin_m=0.05):
        """The geometry of a four-legged RobotCard with legs LF, RF, LH, RH and a base box."""
        missing = [leg for leg in CRAWL_ORDER if leg not in card.leg_names]
        if missing:
            raise ValueError(f"robot {card.name!r} has no leg(s) {', '.join(missing)}; the crawl needs "
                             f"LF, RF, LH, RH")
        if card.base_box_m is None:
            raise ValueError(f"robot {card.name!r}: the crawl needs the base link's collision box size")
        neutral = {leg: np.array(card.leg(leg).neutral_foot_xyz, dtype=float) for leg in CRAWL_ORDER}
        foot_radius = card.standing_height_m + float(np.mean([n[2] for n in neutral.values()]))
        return cls(neutral=neutral, standing_height_m=card.standing_height_m, foot_radius_m=foot_radius,
                   body_half_extents_m=tuple(s / 2 for s in card.base_box_m), sway_margin_m=sway_margin_m)


@dataclasses.dataclass(frozen=True)
class CrawlState:
    """The robot at a phase boundary, in the plan frame (m).

    ``body``: nominal body origin (x, y, z) without sway; ``sway``: horizontal body offset
    (x, y) added to it; ``feet``: leg -> foot centre; ``ground``: leg -> height of the surface
    under that foot above the start ground. ``prepared``: the body is swayed for RH's swing.
    """

    body: tuple
    sway: tuple
    feet: dict
    ground: dict
    prepared: bool = False

    @classmethod
    def standing(cls, geometry):
        """Standing still in neutral stance at the plan-frame origin."""
        return cls(body=(0.0, 0.0, 0.0), sway=(0.0, 0.0),
                   feet={leg: tuple(float(v) for v in geometry.neutral[leg]) for leg in CRAWL_ORDER},
                   ground={leg: 0.0 for leg in CRAWL_ORDER})

    def body_xyz(self):
        """Actual (swayed) body origin (m, plan frame)."""
        return np.array(self.body) + np.array([self.sway[0], self.sway[1], 0.0])


@dataclasses.dataclass(frozen=True)
class Phase:
    """One phase of a cycle: a swing of ``leg`` or a transfer (``leg`` None) with all feet down.

    Body points are swayed body origins and foot points foot centres, in the plan frame (m);
    ``apex_z`` is the swing's top (m). ``start``/``end`` are CrawlStates at its boundaries.
    """

    kind: str
    leg: str | None
    duration_s: float
    start: CrawlState
    end: CrawlState
    apex_z: float = 0.0


def _smooth(s):
    """Smoothstep of s in [0, 1]: zero velocity at both ends."""
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


def _edge_margin(point, a, b, inside):
    """Signed distance (m) of ``point`` from line a-b, positive on the side of ``inside``."""
    edge = b - a
    normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
    if np.dot(inside - a, normal) < 0:
        normal = -normal
    return float(np.dot(point - a, normal)), normal


def stability_margin(point, triangle):
    """Least signed distance (m) of xy ``point`` inside the triangle of three xy points."""
    tri = [np.asarray(v, dtype=float) for v in triangle]
    return min(_edge_margin(np.asarray(point, dtype=float), tri[i], tri[(i + 1) % 3], tri[(i + 2) % 3])[0]
               for i in range(3))


def _closest_in_triangle(point, tri):
    """The point of triangle ``tri`` (three xy arrays) nearest to xy ``point``."""
    if stability_margin(point, tri) >= 0:
        return point
    best, best_d = None, math.inf
    for i in range(3):
        a, b = tri[i], tri[(i + 1) % 3]
        s = float(np.clip(np.dot(point - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0))
        candidate = a + s * (b - a)
        d = float(np.linalg.norm(point - candidate))
        if d < best_d:
            best, best_d = candidate, d
    return best


def sway_for(leg, state, geometry):
    """Body sway (x, y) in m so the body origin is ``sway_margin_m`` inside the support triangle
    of the three feet other than ``leg``: the smallest offset from the nominal body that does.

    Raises UnreachableError when the triangle is too small for the margin.
    """
    tri = [np.array(state.feet[other][:2]) for other in CRAWL_ORDER if other != leg]
    margin = geometry.sway_margin_m
    lengths = [np.linalg.norm(tri[(i + 1) % 3] - tri[(i + 2) % 3]) for i in range(3)]
    incentre = sum(lengths[i] * tri[i] for i in range(3)) / sum(lengths)
    inradius = stability_margin(incentre, tri)
    if inradius <= margin:
        raise UnreachableError(f"support triangle of the feet other than {leg} has an inradius of "
                               f"{inradius:.3f} m, less than the sway margin {margin:.3f} m")
    # shrinking the triangle about its incentre moves every edge in by the same distance
    scale = (inradius - margin) / inradius
    inset = [incentre + (v - incentre) * scale for v in tri]
    nominal = np.array(state.body[:2])
    target = _closest_in_triangle(nominal, inset)
    return tuple(float(v) for v in target - nominal)


def _replace(state, **changes):
    return dataclasses.replace(state, **changes)


def _transfer(state, geometry, timing, next_leg, shift):
    """A transfer phase: shift the nominal body by ``shift`` (dx, dy, dz) and sway for ``next_leg``."""
    moved = _replace(state, body=tuple(float(v) for v in np.array(state.body) + np.asarray(shift)))
    end = _replace(moved, sway=sway_for(next_leg, moved, geometry), prepared=next_leg == CRAWL_ORDER[0])
    return Phase("transfer", None, timing.transfer_s, state, end)


def _swing(state, geometry, timing, leg, vector, dp):
    """A swing phase of ``leg``: up by vector.up(leg), to its foothold, down by vector.down(leg)."""
    start = np.array(state.feet[leg])
    landing_xy = start[:2] + np.asarray(dp[:2])
    up, down = vector.up(leg), vector.down(leg)
    apex = start[2] + up
    end_xyz = (float(landing_xy[0]), float(landing_xy[1]), float(apex - down))
    feet = dict(state.feet)
    feet[leg] = end_xyz
    ground = dict(state.ground)
    ground[leg] = state.ground[leg] + up - down
    return Phase("swing", leg, timing.swing_s, state, _replace(state, feet=feet, ground=ground, prepared=False),
                 apex_z=float(apex))


def plan_cycle(state, vector, geometry, timing):
    """The phases of one unit cycle executing ``vector`` from ``state`` (see the module docstring).

    ``vector`` has ``dx_m``, ``dy_m``, ``dz_m`` and ``up(leg)``/``down(leg)`` in m (a
    legbot.locomotion.actions.MovementVector). Returns the list of Phases; the last one's
    ``end`` is the state after the cycle. A state not yet swayed for RH gets a leading transfer.
    """
    dp = np.array([vector.dx_m, vector.dy_m, vector.dz_m])
    phases = []
    if not state.prepared:
        phases.append(_transfer(state, geometry, timing, "RH", (0.0, 0.0, 0.0)))
    for leg in CRAWL_ORDER:
        current = phases[-1].end if phases else state
        phases.append(_swing(current, geometry, timing, leg, vector, dp))
        following = CRAWL_ORDER[(CRAWL_ORDER.index(leg) + 1) % 4]
        shift = dp / 2 if leg in ("RF", "LF") else np.zeros(3)  # half shift after each pair
        phases.append(_transfer(phases[-1].end, geometry, timing, following, shift))
    return phases


def phase_pose(phase, s, timing):
    """(body xyz, leg -> foot xyz) in the plan frame at progress ``s`` in [0, 1] of ``phase``."""
    start, end = phase.start, phase.end
    if phase.kind == "transfer":
        k = _smooth(s)
        body = start.body_xyz() * (1 - k) + end.body_xyz() * k
        return body, {leg: np.array(start.feet[leg]) for leg in CRAWL_ORDER}
    feet = {leg: np.array(start.feet[leg]) for leg in CRAWL_ORDER}
    a, b = np.array(start.feet[phase.leg]), np.array(end.feet[phase.leg])
    f = timing.lift_fraction
    if s < f:
        foot = np.array([a[0], a[1], a[2] + (phase.apex_z - a[2]) * _smooth(s / f)])
    elif s <= 1 - f:
        k = _smooth((s - f) / (1 - 2 * f))
        foot = np.array([a[0] + (b[0] - a[0]) * k, a[1] + (b[1] - a[1]) * k, phase.apex_z])
    else:
        foot = np.array([b[0], b[1], phase.apex_z + (b[2] - phase.apex_z) * _smooth((s - (1 - f)) / f)])
    feet[phase.leg] = foot
    return start.body_xyz(), feet


def body_frame_feet(body, feet):
    """Leg -> foot xyz (m) in the body frame from plan-frame points (the body keeps its heading)."""
    return {leg: np.asarray(xyz) - body for leg, xyz in feet.items()}


def check_phases(phases, legs, timing, where="", samples=6):
    """UnreachableError (naming ``where``, the phase and the leg) unless every leg of ``legs``
    (leg name -> LegCard) reaches its foot target at ``samples`` points of every phase."""
    for phase in phases:
        for s in np.linspace(0.0, 1.0, samples):
            body, feet = phase_pose(phase, s, timing)
            for leg, xyz in body_frame_feet(body, feet).items():
                try:
                    legs[leg].ik(xyz)
                except UnreachableError as exc:
                    what = f"swing of {phase.leg}" if phase.kind == "swing" else "transfer"
                    raise UnreachableError(f"{where}{what} at {s:.2f}: {exc}") from None


@dataclasses.dataclass(frozen=True)
class PlannedCycle:
    """One unit cycle of an action: the movement vector and what it is for.

    ``action``: the action's symbol (A1..A4); ``step``: which step of the action's process
    sequence (sec. 4.2-4.4); ``index``: the cycle's number within its action (0-based);
    ``count``: the action's number of cycles; ``action_id``: a number distinguishing successive
    actions of the same symbol in a queue.
    """

    action: str
    step: str
    vector: object
    index: int = 0
    count: int = 1
    action_id: int = 0
