"""Whether a centauro plan can be executed: its rolls, height changes and swings replayed on
the legs' IK at 1 cm steps from the real joint angles, with the quasi-static support rule
(paper sec. 2.2). Pure: no simulator; the planner (legbot.methods.centauro_plan) calls it on
every candidate plan before it accepts one."""

import math

import numpy as np

from legbot.locomotion.wheeled_motion import swing_margin, swing_points


def _line(a, b, spacing_m=0.01):
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(1, int(math.ceil(np.linalg.norm(b - a) / spacing_m)))
    return [a + (b - a) * k / n for k in range(n + 1)]


def unexecutable(plan, geometry, params, start_q=None):
    """Why ``plan`` cannot be executed from the home stance with joint angles ``start_q`` (leg
    -> angles; default the IK's first choice at home), or None: every roll, height change and
    swing is followed on one joint configuration (no flip between IK branches), every rolling
    wheel keeps its steering inside the limits, and the centre of mass is at least
    ``params.min_support_margin_m`` inside the other wheels' support triangle when a wheel
    lifts and ``params.min_swing_margin_m`` all along its swing (wheeled_motion checks the same
    before it lifts)."""
    feet = {n: np.array([*xy, -geometry.height]) for n, xy in geometry.home.items()}
    legs = {n: geometry.card.leg(n) for n in feet}
    q = {n: (start_q or {}).get(n) for n in feet}
    for n in feet:
        if q[n] is None:
            q[n] = legs[n].ik(feet[n], heading=None)

    def follow(name, points, roll=False):
        path = geometry.track(name, points, q[name])
        if path is None:
            return f"leg {name} cannot follow {np.round(points[0], 3).tolist()} -> {np.round(points[-1], 3).tolist()}"
        if roll:
            delta = points[-1] - points[0]
            if legs[name].roll_heading([a[0] for a in path], math.atan2(delta[1], delta[0])) is None:
                return f"leg {name}: no steering rolls {np.round(points[0], 3).tolist()} -> {np.round(points[-1], 3).tolist()}"
        q[name], feet[name] = path[-1], np.asarray(points[-1], float)
        return None

    for action in plan.actions:
        moves = []
        if action.kind == "height":
            moves = [(n, _line(f, (*f[:2], -action.u)), False) for n, f in feet.items()]
        elif action.kind == "stance":
            moves = [(n, _line(feet[n], (*xy, feet[n][2])), True) for n, xy in action.feet.items()]
        elif action.kind == "reshape":
            moves = [(action.leg, _line(feet[action.leg], (*action.target, feet[action.leg][2])), True)]
        elif action.kind == "step":
            moves = [(action.leg, swing_points([feet[action.leg], *action.path]), False)]
            geometry.stance.feet = {n: f.copy() for n, f in feet.items()}
            geometry.stance.grounded = set(feet)
            lift = geometry.stance.margin(set(feet) - {action.leg})
            swing = swing_margin(geometry.stance, action.leg, [feet[action.leg], *action.path])
            if lift < params.min_support_margin_m or swing < params.min_swing_margin_m:
                # quasi-static: the CoM stays inside the support polygon (sec. 2.2)
                return (f"lifting {action.leg} leaves the centre of mass {lift:.3f} m (during the swing "
                        f"{swing:.3f} m) inside the support triangle")
        for name, points, roll in moves:
            if np.linalg.norm(points[-1] - points[0]) < 1e-4:
                continue
            why = follow(name, points, roll)
            if why:
                return why
    return None
