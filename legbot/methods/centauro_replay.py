"""Whether a centauro plan can be executed: its rolls, height changes and swings replayed on
the legs' IK at 1 cm steps from the real joint angles, with the quasi-static support rule
(paper sec. 2.2). Pure: no simulator; the planner (legbot.methods.centauro_plan) calls it on
every candidate plan before it accepts one.

The replay is done per leg, not action by action: where the wheels go follows from the plan
alone, so each leg's moves are chained into one path and all four legs are followed in one
vectorised IK call (legbot.legs.wheeled.track_paths); the support margins and the drives
against the box are checked first, as they need no IK. A failure's place (action, then its step) orders the failures, so that the
reason given is the one of the first action that fails, as when replaying in order."""

import math
from typing import NamedTuple

import numpy as np

from legbot.legs.wheeled import track_paths
from legbot.locomotion.wheeled_motion import polyline_points, polylines, swing_margin


class Failure(NamedTuple):
    """Why a plan cannot be executed: ``place`` (action index, step in it) orders failures as
    replaying in order would; ``unsupported`` names the lifted leg when the failure is a lift or
    swing without support margin, else None."""

    place: tuple
    reason: str
    unsupported: str | None = None


def _lines(pairs, spacing_m=0.01):
    """Per (a, b) of ``pairs`` (3-tuples), the points (n + 1, 3) from a to b in n = ceil(|b - a| /
    spacing) equal steps (a + (b - a) k / n), all built together."""
    a, b = np.array([pair[0] for pair in pairs]), np.array([pair[1] for pair in pairs])
    delta = b - a
    length = np.sqrt(delta[:, 0] * delta[:, 0] + delta[:, 1] * delta[:, 1] + delta[:, 2] * delta[:, 2])  # as a norm
    n = np.maximum(1, np.ceil(length / spacing_m).astype(int))
    line = np.repeat(np.arange(len(pairs)), n + 1)
    k = np.arange(len(line)) - np.repeat(np.cumsum(n + 1) - (n + 1), n + 1)
    points = a[line] + delta[line] * k[:, None] / n[line][:, None]
    return np.split(points, np.cumsum(n + 1)[:-1])


def _line_end(a, b, spacing_m=0.01):
    """The last point of ``_lines([(a, b)])`` (the same arithmetic, in floats: a, b 3-tuples) and
    the length of the move from ``a`` to it."""
    d0, d1, d2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    n = max(1, int(math.ceil(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) / spacing_m)))  # as delta.dot(delta)
    end = (a[0] + d0 * n / n, a[1] + d1 * n / n, a[2] + d2 * n / n)
    e0, e1, e2 = end[0] - a[0], end[1] - a[1], end[2] - a[2]
    return end, math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)  # as np.linalg.norm


def _moves(plan, geometry):
    """The plan's leg motions in order: ((action index, place in the action), leg, its corners
    (a roll or height change: from, to; a swing: every waypoint), whether the wheel rolls,
    whether it is a swing), the wheel positions at each step action, as (action index, action,
    leg -> position), and at each drive action, as (action index, action, leg -> position, the
    ground's z) (the points are
    built only for the leg checks, after the support checks, by ``_points``). Wheel positions
    are float 3-tuples here: a plan has tens of actions of one to four legs."""
    feet = {n: (float(xy[0]), float(xy[1]), -geometry.height) for n, xy in geometry.home.items()}
    moves, lifts, drives, ground = [], [], [], -geometry.height
    for a, action in enumerate(plan.actions):
        kind = action.kind
        if kind == "drive":
            drives.append((a, action, dict(feet), ground))
            continue
        if kind == "height":
            ground = -action.u
            lines = [(n, f, (f[0], f[1], -action.u), False) for n, f in feet.items()]
        elif kind == "stance":
            lines = [(n, feet[n], (float(xy[0]), float(xy[1]), feet[n][2]), True) for n, xy in action.feet.items()]
        elif kind == "reshape":
            target = action.target
            lines = [(action.leg, feet[action.leg], (float(target[0]), float(target[1]), feet[action.leg][2]), True)]
        elif kind == "step":
            lifts.append((a, action, dict(feet)))
            first, last = feet[action.leg], tuple(float(v) for v in action.path[-1])
            d0, d1, d2 = last[0] - first[0], last[1] - first[1], last[2] - first[2]
            if math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) >= 1e-4:  # as np.linalg.norm
                moves.append(((a, 1), action.leg, (first, *action.path), False, True))
                feet[action.leg] = last
            continue
        else:
            continue
        for k, (name, first, b, roll) in enumerate(lines):
            last, length = _line_end(first, b)
            if length < 1e-4:
                continue
            moves.append(((a, k + 1), name, (first, b), roll, False))
            feet[name] = last
    return moves, lifts, drives


def _drive_failures(drives, depth_m, radius_m):
    """The Failure of every drive (``_moves``) that rolls a grounded wheel into the box of depth
    ``depth_m`` (its rim past a face, wheel radius ``radius_m``) or a wheel standing on top off
    it. Drive targets are in the box frame (u along its depth, 0 at its centre); the first drive
    starts far before the box."""
    body_u = -math.inf
    for a, action, feet, ground in drives:
        to_u = action.u - sum(feet[n][0] for n in action.legs) / len(action.legs)
        for name, (x, _, z) in feet.items():
            start, end = sorted((body_u + x, to_u + x))
            on_top = z > ground + 1e-6
            if on_top and (start < -depth_m / 2 - 1e-6 or end > depth_m / 2 + 1e-6):
                yield Failure((a, 0), f"the drive to u {action.u:.3f} m rolls wheel {name} off the top "
                              f"(to u {end:.3f} m; the box ends at +-{depth_m / 2:.3f} m)")
            elif not on_top and start < depth_m / 2 + radius_m - 1e-6 and end > -depth_m / 2 - radius_m + 1e-6:
                yield Failure((a, 0), f"the drive to u {action.u:.3f} m rolls wheel {name} into the box "
                              f"(its centre to u {end:.3f} m; the faces at +-{depth_m / 2:.3f} m)")
        body_u = to_u


def _support_failures(lifts, geometry, params):
    """The Failure of every lift that leaves the centre of mass less than the planner's
    margins inside the other wheels' support triangle, at the lift or during the swing: the
    failures at the lifts first, then those only along the swings."""
    margins, swings = _lift_margins(geometry.stance, lifts)
    order = sorted(range(len(lifts)), key=lambda k: margins[k] >= params.min_support_margin_m)  # stable
    for k in order:
        if margins[k] < params.min_support_margin_m or swings[k] < params.min_swing_margin_m:
            # quasi-static: the CoM stays inside the support polygon (sec. 2.2)
            leg = lifts[k][1].leg
            yield Failure((lifts[k][0], 0), f"lifting {leg} leaves the centre of mass {margins[k]:.3f} m "
                          f"(during the swing {swings[k]:.3f} m) inside the support triangle", leg)


def _lift_margins(stance, lifts, spacing_m=0.05):
    """Per lift (action index, step action, wheel positions) of ``_moves``: the support margin
    (m) of the other wheels at the lift (Stance.margin) and the smallest along the swing
    (swing_margin at ``spacing_m``), all lifts at once with the same arithmetic."""
    names = list(stance.legs)
    others = [sorted(set(feet) - {action.leg}) for _, action, feet in lifts]
    if not lifts or len({len(o) for o in others}) > 1 or len(others[0]) < 3:  # no polygon of one size: one by one
        margins, swings = [], []
        for _, action, feet in lifts:
            stance.feet, stance.grounded = feet, set(feet)
            margins.append(stance.margin(set(feet) - {action.leg}))
            swings.append(swing_margin(stance, action.leg, [feet[action.leg], *action.path], spacing_m))
        return margins, swings
    polygon = np.array([[feet[n][:2] for n in o] for o, (_, _, feet) in zip(others, lifts)], float)  # (L, K, 2)
    centre = polygon.sum(axis=1) / polygon.shape[1]  # np.mean's arithmetic, without its overhead
    turn = np.argsort(np.arctan2(polygon[:, :, 1] - centre[:, None, 1], polygon[:, :, 0] - centre[:, None, 0]), axis=1)
    a = polygon[np.arange(len(lifts))[:, None], turn]  # counter-clockwise, as wheeled_motion._around
    edge = a[:, (np.arange(a.shape[1]) + 1) % a.shape[1]] - a  # to the next corner (np.roll)
    length = np.sqrt(edge[:, :, 0] * edge[:, :, 0] + edge[:, :, 1] * edge[:, :, 1])  # as np.linalg.norm

    def margin(com, lift):
        """support_margin of each centre of mass ``com`` (P, 2) over the polygon of lift ``lift`` (P,),
        all edges at once."""
        corner, side = a[lift], edge[lift]  # (P, edges, 2)
        cross = side[:, :, 0] * (com[:, 1:] - corner[:, :, 1]) - side[:, :, 1] * (com[:, :1] - corner[:, :, 0])
        return (cross / length[lift]).min(axis=1)

    feet = np.array([[feet[n][:2] for n in names] for _, _, feet in lifts], float)  # (L, legs, 2)
    lifted = np.array([names.index(action.leg) for _, action, _ in lifts])
    points, ends = polyline_points([[feet_[action.leg], *action.path] for _, action, feet_ in lifts], spacing_m)
    starts = np.concatenate([[0], ends[:-1]])
    lift = np.repeat(np.arange(len(lifts)), ends - starts)
    hips = np.array([stance.legs[name].hip_xyz[:2] for name in names], float)
    masses = np.array([[stance.leg_mass[name]] for name in names], float)
    at_rest = masses * (hips + feet) / 2  # (L, legs, 2): each leg's moment of Stance.com_xy at the lift
    moved = at_rest[lift]  # (P, legs, 2): and with the lifted wheel at each point of the swing
    swung = lifted[lift]
    moved[np.arange(len(points)), swung] = masses[swung] * (hips[swung] + points[:, :2]) / 2
    still, moving = np.zeros((len(lifts), 2)), np.zeros((len(points), 2))
    for j in range(len(names)):  # summed leg by leg, as Stance.com_xy
        still += at_rest[:, j]
        moving += moved[:, j]
    at_lift = margin(still / stance.total_mass, np.arange(len(lifts)))
    along = margin(moving / stance.total_mass, lift)
    return at_lift.tolist(), np.minimum.reduceat(along, starts).tolist()


def _leg_failures(moves, geometry, start_q):
    """The Failure of the first move of each leg that it cannot follow on one joint
    configuration from its joint angles ``start_q``, and of every roll before it whose steering
    would pass its limits."""
    legs = {n: [m for m in moves if m[1] == n] for n in geometry.home}
    legs = {n: m for n, m in legs.items() if m}
    if not legs:
        return
    points = iter(_points([m for leg_moves in legs.values() for m in leg_moves]))
    paths = {n: [next(points) for _ in leg_moves] for n, leg_moves in legs.items()}
    tracks = track_paths([(geometry.card.leg(n), np.concatenate(paths[n]), start_q[n]) for n in legs])
    for k, (name, leg_moves) in enumerate(legs.items()):
        yaws, offset = tracks.q[tracks.starts[k]:tracks.starts[k] + tracks.reached[k], 0].tolist(), 0  # floats: faster
        for (place, _, _, roll, _), points in zip(leg_moves, paths[name]):
            if offset + len(points) > len(yaws):
                yield Failure(place, f"leg {name} cannot follow {_span(points)}")
                break
            delta = points[-1] - points[0]
            if roll and geometry.card.leg(name).roll_heading(yaws[offset:offset + len(points)],
                                                              math.atan2(delta[1], delta[0])) is None:
                yield Failure(place, f"leg {name}: no steering rolls {_span(points)}")
            offset += len(points)


def _points(moves):
    """The body-frame points of each move of ``_moves``: 1 cm steps along a roll or height
    change (``_lines``), ``swing_points`` along a swing (built together by ``polylines``)."""
    out = [None] * len(moves)
    for swing, build in ((False, _lines), (True, polylines)):
        ks = [k for k, m in enumerate(moves) if m[4] == swing]
        if ks:
            for k, points in zip(ks, build([moves[k][2] for k in ks])):
                out[k] = points
    return out


def _span(points):
    """'[x, y, z] -> [x, y, z]' (mm) of a move's first and last point."""
    return f"{np.round(points[0], 3).tolist()} -> {np.round(points[-1], 3).tolist()}"


def failures(plan, geometry, params, start_q=None):
    """Every reason why ``plan`` cannot be executed from the home stance with joint angles
    ``start_q`` (leg -> angles; default the IK's first choice at home), as Failures, the cheap
    checks first: the centre of mass is at least ``params.min_support_margin_m`` inside the
    other wheels' support triangle when a wheel lifts and ``params.min_swing_margin_m`` all
    along its swing (wheeled_motion checks the same before it lifts), no drive rolls a wheel into
    the box or off its top, every roll, height change and swing is followed on one joint
    configuration (no flip between IK branches) and every rolling wheel keeps its steering
    inside the limits. After a leg's first failure its later moves are not checked."""
    moves, lifts, drives = _moves(plan, geometry)
    yield from _support_failures(lifts, geometry, params)
    yield from _drive_failures(drives, plan.depth_m, geometry.radius)
    start = {n: (start_q or {}).get(n) for n in geometry.home}
    start = {n: geometry.home_q[n] if q is None else q for n, q in start.items()}
    yield from _leg_failures(moves, geometry, start)


def first_failure(plan, geometry, params, start_q=None):
    """The first Failure that ``failures`` finds (it stops there), or None when ``plan`` can be
    executed."""
    return next(failures(plan, geometry, params, start_q), None)


def unexecutable(plan, geometry, params, start_q=None):
    """Why ``plan`` cannot be executed (the reason of the first action in the plan that fails,
    ``failures``), or None."""
    found = min(failures(plan, geometry, params, start_q), key=lambda f: (f.place, f.reason), default=None)
    return None if found is None else found[1]
