"""What the centauro planner asks of the wheeled legs (paper sec. 2.2: the primitives'
parameters are regulated from the obstacle estimate; here each is also checked on the leg IK):
the reach of each leg, the joint angles of its home IK branch at a point, a swing over the
obstacle and the Reshape roll of a partner wheel, each followed on one joint configuration.

The searches are generators: each yields a list of paths, (leg, points or Polyline, start
angles), and receives per path the joint angles along the part the leg follows and whether that
is all of it. ``Geometry.run`` drives many searches side by side and evaluates all the paths
they yield in one round (``Geometry.follow``: one vectorised IK evaluation of all their points,
then the branch following, legbot.legs.wheeled.track_branches), so the searches of a candidate
plan cost a few numpy calls instead of thousands of IK calls. Body frame: x forward, y left, z up
(m)."""

import collections
import functools
import math
import typing

import numpy as np

from legbot.legs.wheeled import branches, reach_ranges, start_angles, track_branches
from legbot.locomotion.wheeled_motion import Stance, polyline_points

PENDING = object()  # what a search not yet run returns while Geometry.prefetch collects the searches


class Polyline(typing.NamedTuple):
    """A path given by its corner points (body frame, m): Geometry.follow builds its points."""

    corners: object


class Roll(typing.NamedTuple):
    """A grounded wheel's roll given by its points (n, 3) (body frame, m) and its direction (rad):
    Geometry.follow answers how many of its leading points it rolls along (``roll_prefixes``)."""

    points: object
    direction: float


class Geometry:
    """What the planner needs of a wheeled robot card: front/rear leg pairs (left first), the
    side of each leg (``sides``: +1 left, -1 right), the standing height, the wheel radius, the
    IK-checked reach of each leg and the searches of this module, remembered per plan
    (``forget``)."""

    def __init__(self, card):
        self.card = card
        legs = sorted(card.legs, key=lambda leg: (-leg.neutral_foot_xyz[0], -leg.neutral_foot_xyz[1]))
        self.front = tuple(leg.name for leg in legs[:2])
        self.rear = tuple(leg.name for leg in legs[2:])
        self.height = card.standing_height_m
        self.radius = card.legs[0].wheel_radius_m
        self.home = {leg.name: tuple(leg.neutral_foot_xyz[:2]) for leg in card.legs}
        self.sides = {name: math.copysign(1.0, xy[1]) for name, xy in self.home.items()}  # side_y: asked often
        self._legs = {leg.name: leg for leg in card.legs}
        self.stance = Stance(card)  # its centre-of-mass model checks each lift's support margin
        # the legs and the home stance never change: their IK at home is the start of every branch search
        self.home_q = {leg.name: leg.ik((*self.home[leg.name], -self.height), heading=None) for leg in card.legs}
        self._reach, self._robot_reach, self._heights = {}, {}, ()
        self._branch = {}
        self._memo, self._keys = {}, {}
        self._collecting, self._doomed = None, False

    def forget(self):
        """Drop what the last plan remembered (the reach scans of ``precompute`` stay: they depend on
        the robot alone; those at a box's own wheel y do not)."""
        self._branch, self._memo, self._keys = {}, {}, {}
        self._reach = dict(self._robot_reach)

    def run(self, searches):
        """The results of the search generators ``searches``, run side by side (``together``),
        the paths of each round followed together (``follow``)."""
        driver = together(searches)
        try:
            paths = next(driver)
            while True:
                paths = driver.send(self.follow(paths))
        except StopIteration as done:
            return done.value

    def follow(self, paths):
        """Per (leg, points, start angles) of ``paths`` (points: an (n, 3) array, a Roll, or a
        Polyline: its points at 2 cm steps, all built in one ``polyline_points`` call), the joint
        angles (n, 4) along the part of the points the leg follows
        (legbot.legs.wheeled.track_branches) and whether that is all of them (of a Polyline that
        is not followed to its end, no angles: its searches ask only whether it is; of a Roll,
        instead of the angles, how many of its leading points the wheel rolls along, all rolls in
        one ``roll_prefixes`` call). One vectorised IK evaluation of all points, then each path
        followed up to its first point that no IK branch reaches (the leg stops there or before);
        a Polyline with such a point is not followed at all. The paths are packed once."""
        if not paths:
            return []
        given = [k for k, (_, p, _) in enumerate(paths) if not isinstance(p, Polyline)]
        drawn = [k for k, (_, p, _) in enumerate(paths) if isinstance(p, Polyline)]
        order, paths = given + drawn, [paths[k] for k in given + drawn]  # the given points first, then the drawn
        parts = [np.asarray(p.points if isinstance(p, Roll) else p, float).reshape(-1, 3) for _, p, _ in
                 paths[:len(given)]]
        lengths = [len(p) for p in parts]
        if drawn:
            flat, ends = polyline_points([p.corners for _, p, _ in paths[len(given):]], spacing_m=0.02)
            parts.append(flat)
            ends = ends.tolist()
            lengths += [b - a for a, b in zip([0, *ends], ends)]
        names = list(dict.fromkeys(name for name, _, _ in paths))
        legs = [self._legs[name] for name in names]
        slot = {name: k for k, name in enumerate(names)}
        points = np.concatenate(parts)
        lengths = np.array(lengths)
        starts = np.cumsum(lengths) - lengths
        which = np.repeat(np.array([slot[name] for name, _, _ in paths]), lengths)
        begins, rows = {}, []  # most paths of a round start from the same angles: each is built once
        for (name, _, q), s in zip(paths, starts.tolist()):
            key = ("first", s) if q is None else id(q)
            if key not in begins:
                begins[key] = len(begins), start_angles(self._legs[name], points[s:s + 1], q)
            rows.append(begins[key][0])
        near = np.array([angles for _, angles in begins.values()])[rows]
        local = np.arange(len(points)) - np.repeat(starts, lengths)
        q, valid = branches(legs, which, points)
        unreached = np.flatnonzero(~valid.any(axis=0))
        path_of = np.repeat(np.arange(len(paths)), lengths)
        cap = lengths.copy()  # the first point no branch reaches, per path: the leg stops there or before
        hit = path_of[unreached]  # ascending
        first = np.ones(len(hit), bool)  # the first of each path's
        first[1:] = hit[1:] != hit[:-1]
        cap[hit[first]] = local[unreached[first]]
        cap[len(given):][cap[len(given):] < lengths[len(given):]] = 0  # a Polyline: only whether it is followed
        angles = [np.empty((0, 4))] * len(paths)
        going = np.flatnonzero(cap > 0)
        if len(going):
            if len(unreached):  # only the points up to each path's cap
                keep = np.flatnonzero(local < np.repeat(cap, lengths))
                q, valid = q[:, :, keep], valid[:, keep]
            offsets = np.cumsum(cap[going]) - cap[going]
            tracks = track_branches(q, valid, offsets, cap[going], near[going])
            for k, s, n in zip(going.tolist(), offsets.tolist(), tracks.reached.tolist()):
                angles[k] = tracks.q[s:s + n]
        answers = [(q, len(q) == n) for q, n in zip(angles, lengths.tolist())]
        rolls = [k for k, (_, p, _) in enumerate(paths[:len(given)]) if isinstance(p, Roll)]
        if rolls:  # of a Roll, how far its wheel rolls instead of the angles: all rolls of the round in one call
            counts = roll_prefixes([self._legs[paths[k][0]] for k in rolls], [angles[k][:, 0] for k in rolls],
                                   [paths[k][1].direction for k in rolls])
            for k, count in zip(rolls, counts):
                answers[k] = (count, answers[k][1])
        ordered = [None] * len(paths)  # in the order asked
        for k, answer in zip(order, answers):
            ordered[k] = answer
        return ordered

    def memo(self, search, *args):
        """``search(self, *args)`` run (``run``) and remembered for this plan; while ``prefetch``
        collects, a search not yet run is noted and PENDING returned instead."""
        key = self._keys.get((search, args))
        if key is None:  # the arguments rounded (a plan asks for the same ones again and again)
            key = self._keys[search, args] = (search.__name__, *(round(float(a), 4) if isinstance(a, float) else a
                                                                 for a in args))
        if key not in self._memo:
            if self._collecting is not None:
                self._collecting.setdefault(key, (search, args))
                return PENDING
            self._memo[key] = self.run([search(self, *args)])[0]
        if self._collecting is not None and self._memo[key] is None:
            self._doomed = True  # a search an earlier candidate ran has failed: this one fails too
        return self._memo[key]

    def prefetch(self, build):
        """What ``build()`` returns, its searches run together: ``build()`` is called once to
        collect the searches it asks ``memo`` for, they run together, and it is called again to
        find them remembered (unless it asked for none: then its first result is the answer).
        None when one fails, or at once when ``build`` asks for one that failed before (run by
        ``speculate`` or an earlier build): ``build`` then fails too (it needs all of them, and
        which it asks for does not depend on their results), so it need not be called again."""
        first, collected = self._collect(build)
        if collected is None:
            return None
        if not collected:
            return first  # every search it needs was remembered: this is the plan
        results = self.run([search(self, *args) for _, (search, args) in collected])
        self._memo.update(zip((key for key, _ in collected), results))
        return None if any(result is None for result in results) else build()

    def speculate(self, builds, size=2):
        """Run the first ``size`` searches that each of ``builds`` asks for (``_collect``'s order:
        those that fail most) and that are not remembered, of all builds together in one set of
        IK rounds, and remember them: ``prefetch`` of a build whose first searches failed then
        fails at once, without its other searches. The results are those each search has alone;
        the order changes only how soon a failure shows. The default: the first swings of a
        front and a rear leg (the rear one at the edge of its reach)."""
        group = {}
        for build in builds:
            collected = self._collect(build)[1]
            group.update((collected or [])[:size])
        results = self.run([search(self, *args) for search, args in group.values()])
        self._memo.update(zip(group, results))

    def _collect(self, build):
        """What ``build()`` returns while the searches it asks ``memo`` for are collected, and
        those not remembered as (key, (search, args)), or None when it asks for one that failed
        before. The swings come first (they fail most: a leg that cannot lift over the box),
        each leg's first swing before any second one and the left legs' first."""
        self._collecting, self._doomed = {}, False
        try:
            first = build()
        finally:
            collected, self._collecting = list(self._collecting.items()), None
        if self._doomed:
            return first, None
        swings, rank = collections.Counter(), []
        for _, (search, args) in collected:  # (swing first, its leg's how manyth swing, right leg)
            rank.append((0, swings[args[0]], side_y(self, args[0]) < 0) if search is swing_path else (1, 0, False))
            swings[args[0]] += search is swing_path
        return first, [item for _, item in sorted(zip(rank, collected), key=lambda pair: pair[0])]  # stable

    def branch_search(self, items):
        """Search: the joint angles of each (leg, point) of ``items`` (body frame) on the IK
        branch of the leg's home stance (reached from home straight up or down, then across at
        2 cm steps), or None; remembered per point."""
        keys = [self._point_key(name, point) for name, point in items]
        missing = {}
        for key, (name, point) in zip(keys, items):
            if key not in self._branch:
                home = (*self.home[name], -self.height)
                x, y, z = (float(v) for v in point)
                missing[key] = (name, (home, (home[0], home[1], z), (x, y, z)))
        if missing:
            followed = yield [(name, Polyline(corners), self.home_q[name]) for name, corners in missing.values()]
            for key, (q, whole) in zip(missing, followed):
                self._branch[key] = q[-1] if whole else None
        return [self._branch[key] for key in keys]

    def _point_key(self, name, point):
        """(leg ``name``, ``point`` rounded to 0.1 mm), remembered for this plan per point tuple (the
        searches ask for the same few points again and again)."""
        key = self._keys.get((name, point)) if isinstance(point, tuple) else None
        if key is None:
            key = (name, *(round(float(v), 4) for v in point))
            if isinstance(point, tuple):
                self._keys[name, point] = key
        return key

    def follow_search(self, name, start, paths):
        """Search: per point sequence of ``paths`` (each beginning at the point ``start``), whether
        leg ``name`` follows it on one joint configuration from the home branch at ``start``
        (``branch_search``)."""
        (q,) = yield from self.branch_search([(name, start)])
        if q is None or not paths:
            return [False] * len(paths)
        followed = yield [(name, points, q) for points in paths]
        return [whole for _, whole in followed]

    def precompute(self, params):
        """Scan the ground-level reach of both leg pairs at every stepping height at the stepping
        wheel y once (``forget`` keeps it), so that planning itself only looks it up, and note the
        heights for the scans at another y (``reach_x``)."""
        self._heights = tuple(-height for height in params.body_heights_m)
        pairs = (self.front[0], self.rear[0])
        self._scan([(name, params.step_half_track_m, z) for z in self._heights for name in pairs])
        self._robot_reach = dict(self._reach)

    def reach_x(self, name, y, z):
        """(min, max) body x (m) that leg ``name`` reaches at (y, z) (some IK solution within the
        limits), scanned at 5 mm steps (remembered per leg, y and z). A y not scanned yet is
        scanned for both leg pairs at every stepping height of ``precompute`` at once (a plan
        asks for them all)."""
        key = (name, round(y, 4), round(z, 4))
        if key not in self._reach:
            legs = (name, self.front[0], self.rear[0])
            self._scan([(leg, y, height) for leg in legs for height in (z, *self._heights)])
        return self._reach[key]

    def _scan(self, items):
        """Scan the reach (``reach_x``) at each (leg, y, z) of ``items`` not scanned yet, all in one
        IK evaluation (legbot.legs.wheeled.reach_ranges)."""
        todo = {}
        for name, y, z in items:
            key = (name, round(y, 4), round(z, 4))
            if key not in self._reach:
                todo.setdefault(key, (name, y, z))
        if not todo:
            return
        ranges = reach_ranges([(self._legs[name], y, z) for name, y, z in todo.values()])
        self._reach.update(zip(todo, ranges))


def together(searches):
    """Search: run the search generators ``searches`` side by side, yielding each round the
    paths all of them ask for and handing each its share of the answers; returns their results."""
    results, asked = [None] * len(searches), {}

    def advance(k, answer):
        try:
            while True:
                paths = searches[k].send(answer)
                if paths:
                    asked[k] = paths
                    return
                answer = []  # a search that asks for nothing goes on at once
        except StopIteration as done:
            results[k] = done.value

    for k in range(len(searches)):
        advance(k, None)
    while asked:
        order = list(asked)
        answers = yield [path for k in order for path in asked[k]]
        shares, start = {}, 0
        for k in order:
            shares[k], start = answers[start:start + len(asked[k])], start + len(asked[k])
        asked = {}
        for k in order:
            advance(k, shares[k])
    return results


def side_y(geometry, name):
    """+1 for a left leg, -1 for a right one."""
    return geometry.sides[name]


def first_in_order(search, count, options):
    """Search helper: the index of the first of ``count`` point sequences (``options(ks)``: those
    of the indices ``ks``) that the follow search ``search(list) -> generator`` follows, or None:
    the first alone (mostly it is followed), then all the others together (one IK round instead
    of one per chunk: a round costs as much as hundreds of points, and Geometry.follow drops
    each sequence where it stops)."""
    start, size = 0, 1
    while start < count:
        chunk = range(start, min(count, start + size))
        followed = yield from search(options(chunk))
        hit = next((k for k, ok in zip(chunk, followed) if ok), None)
        if hit is not None:
            return hit
        start, size = chunk.stop, count
    return None


def swing_path(geometry, leg, x_from, z_from, x_to, z_to, y, apex_z, side_z, slack_m, free_m=0.10):
    """Search: the body-frame waypoints (after the start, ending at the target) of a swing of
    ``leg`` from (x_from, z_from) to (x_to, z_to) at y = +-``y``: straight up to ``apex_z``
    beside the obstacle when the leg reaches that, else up to the highest z no lower than
    ``side_z`` and on to ``apex_z`` over the middle (a knee cannot fold a wheel high right under
    its hip, nor the ankle keep the steering axis vertical there), over and down the same way.
    The lift and set-down points may shift along x, at most ``slack_m`` towards the obstacle
    (the wheel must not touch a face) or ``free_m`` away; every point is followed on one joint
    configuration (2 cm steps). None when no such swing exists."""
    side = side_y(geometry, leg) * y
    shifts = _shifts(free_m)
    heights = np.arange(apex_z, min(side_z, apex_z) - 1e-9, -0.01)

    def corners(x, z, toward):
        """Search: per height (highest first), the nearest-x lift point the leg reaches from (x, z):
        the first shift of ``usable`` whose line the leg follows, the nearest shift first, then all
        the others, all heights side by side (``first_in_order`` for all heights at once)."""
        start = (x, side, z)
        usable = [dx for dx in shifts if toward * dx <= slack_m]
        found, todo, tried, size = [None] * len(heights), list(range(len(heights))), 0, 1
        while todo and tried < len(usable):
            ks = range(tried, min(len(usable), tried + size))
            ends = np.empty((len(todo), len(ks), 2, 3))  # per height and shift: from the start to the corner
            ends[:, :, 0] = start
            ends[:, :, 1, 0] = x + np.array(usable)[ks.start:ks.stop]
            ends[:, :, 1, 1] = side
            ends[:, :, 1, 2] = heights[todo][:, None]
            lines = [Polyline(line) for line in ends.reshape(-1, 2, 3)]
            followed = yield from geometry.follow_search(leg, start, lines)
            for i, h in enumerate(todo):
                found[h] = next((k for j, k in enumerate(ks) if followed[i * len(ks) + j]), None)
            todo = [h for h in todo if found[h] is None]
            tried, size = ks.stop, len(usable)
        return [(float(x + usable[k]), side, float(height)) for k, height in zip(found, heights) if k is not None]

    yield from geometry.branch_search([(leg, (x_from, side, z_from)), (leg, (x_to, side, z_to))])  # once for all lines
    ups, overs = yield from together([corners(x_from, z_from, 1.0), corners(x_to, z_to, -1.0)])

    def candidate(k):
        """The waypoints of swing ``k``: the highest set-down corner first, then the highest lift
        corner (built only when asked: mostly the first is followed)."""
        up, over = ups[k % len(ups)], overs[k // len(ups)]
        path = [up]
        if min(up[2], over[2]) < apex_z - 1e-9:
            path.append(((up[0] + over[0]) / 2, side, float(apex_z)))
        return tuple(path + [over, (float(x_to), side, float(z_to))])

    hit = yield from first_in_order(lambda paths: geometry.follow_search(leg, (x_from, side, z_from), paths),
                                    len(ups) * len(overs), lambda ks: (
        [Polyline(((x_from, side, z_from), *candidate(k))) for k in ks]))
    return None if hit is None else candidate(hit)


def roll_prefixes(card_legs, hip_yaws, directions):
    """Per roll, how many of its leading points keep one steering within the ankle-yaw limits
    from its first point to each (WheeledLeg.roll_heading of every prefix): ``hip_yaws`` (rad)
    along each roll, of the leg ``card_legs[k]``, rolling along ``directions[k]`` (rad) or its
    reverse."""
    lengths = [len(yaws) for yaws in hip_yaws]
    if not any(lengths):
        return [0] * len(lengths)
    # each roll's last yaw repeated up to the longest (the extremes stay), an empty roll all zeros
    padded = np.zeros((len(lengths), max(lengths)))
    for row, yaws, n in zip(padded, hip_yaws, lengths):
        if n:
            row[:n] = yaws
            row[n:] = yaws[-1]
    steps = np.remainder(padded[:, 1:] - padded[:, :-1] + math.pi, math.tau) - math.pi  # the yaw turns continuously
    unwrapped = np.empty(padded.shape)
    unwrapped[:, 0] = 0.0
    np.cumsum(steps, axis=1, out=unwrapped[:, 1:])
    unwrapped += padded[:, :1]
    low = np.minimum.accumulate(unwrapped, axis=1) - unwrapped[:, :1]
    high = np.maximum.accumulate(unwrapped, axis=1) - unwrapped[:, :1]
    lower, upper = np.array([(leg.limits[4].lower, leg.limits[4].upper) for leg in card_legs]).T[:, :, None]
    # the start steering along each direction (turn 0) or against it (turn pi), both turns at once
    start = np.array([[math.remainder(direction + turn, math.tau) for direction in directions]
                      for turn in (0.0, math.pi)])
    start -= unwrapped[:, 0]
    start = (start - math.tau * np.rint(start / math.tau))[:, :, None]  # np.round's rounding, half to even
    fits = (np.minimum(start - high - lower, upper - (start - low)) >= 0).any(axis=0)
    fits[:, 0] &= np.array(lengths) > 0
    counts = np.where(fits.all(axis=1), fits.shape[1], fits.argmin(axis=1))
    return [int(min(c, n)) for c, n in zip(counts.tolist(), lengths)]


@functools.lru_cache(maxsize=None)
def _fractions(n):
    """``np.linspace(0, 1, n)`` (the same few n come up again and again; do not modify it)."""
    return np.linspace(0.0, 1.0, n)


@functools.lru_cache(maxsize=None)
def _shifts(free_m):
    """The x shifts (m) -``free_m`` ... ``free_m`` in 1 cm steps, the smallest first (a tuple)."""
    return tuple(sorted(np.arange(-free_m, free_m + 1e-9, 0.01), key=abs))


def _rolls(x, y, z, dxs):
    """Per shift of ``dxs``: the points (1 cm steps) of the roll from (x, y, z) to (x + dx, 0, z)."""
    fractions = [_fractions(max(2, int(math.hypot(dx, y) / 0.01) + 1)) for dx in dxs]
    f = np.concatenate(fractions)
    points = np.empty((len(f), 3))
    points[:, 0] = x + np.repeat(dxs, [len(part) for part in fractions]) * f
    points[:, 1] = y * (1 - f)
    points[:, 2] = z
    return np.split(points, np.cumsum([len(part) for part in fractions[:-1]]))


def reshape_target(geometry, leg, x, y, z, slack_m, toward=1.0, free_m=0.08):
    """Search: where the Reshape rolls wheel ``leg`` from (x, y) (body frame): towards under the
    pelvis (y = 0), along the straight roll that gets nearest to it followed on one joint
    configuration (1 cm steps, as finely as the executor checks) with the steering inside its
    limits (the hip-yaw axis and the joint limits leave holes in the workspace), ending at most
    ``slack_m`` towards the obstacle (``toward`` +1: it lies ahead, -1: behind) or ``free_m``
    away from it; the start itself when the wheel cannot roll inwards (whether the support
    triangle is large enough is checked on the whole plan); None when the leg cannot stand at
    the start."""
    (start,) = yield from geometry.branch_search([(leg, (x, y, z))])
    if start is None:
        return None
    dxs = [dx for dx in _shifts(free_m) if toward * dx <= slack_m + 1e-9]
    rolls = _rolls(x, y, z, dxs)
    best = None
    for chunk in (range(0, 1), range(1, len(dxs))):  # the straight roll first: it may reach under the pelvis
        followed = yield [(leg, Roll(rolls[k], math.atan2(-y, dxs[k])), start) for k in chunk]
        for k, (count, _) in zip(chunk, followed):
            if count and (best is None or abs(rolls[k][count - 1][1]) < abs(best[1]) - 1e-9):
                best = rolls[k][count - 1]
            if best is not None and abs(best[1]) < 1e-9:
                return (float(best[0]), float(best[1]))
    best = (x, y, z) if best is None else best
    return (float(best[0]), float(best[1]))
