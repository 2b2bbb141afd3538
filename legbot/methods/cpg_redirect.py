"""The cpg controller's sudden-obstacle swing redirect (AQuRo paper, Avoiding a Sudden Obstacle
While Moving): judging a swing's landing area by the DD-GNG nodes around it, and the redirected
foot's path over the obstacle to its new landing point.

Frames: the map's nodes are world points (z up); a leg's offsets (dx, dy, dz) are metres from
its neutral foot point in the base frame (legbot.methods.cpg).
"""

import math

import numpy as np

from legbot.legs.common import reaches
from legbot.perception.affordance import SAFE, UNKNOWN, UNSAFE, safe_foothold
from legbot.perception.heightmap import to_horizontal


def judge_landing(nodes, labels, target, params, seen_before, reachable=None):
    """(unsafe now, new landing point or None, obstacle height m) for a swing aiming at world
    ``target`` (3,). Only nodes standing ``obstacle_min_height_m`` above the ground (the median
    node height within ``max_redirect_m``) count: a steep facet among flat-ground nodes (a sliver
    of the growing gas) is no obstacle. A redirect needs an unsafe raised node (by its facet
    normals, eqs 1-2) closer than ``redirect_clearance_m`` in the last update (``seen_before``)
    and a raised node of any label there now (the top of a small block is flat, and the gas may
    put its one node there); the new point is the nearest safe node clear of every raised or
    unsafe node, raised nodes being no foothold, and (given ``reachable``, world xy (K, 2) ->
    bool (K,)) one the paw can reach."""
    dist = np.linalg.norm(nodes[:, :2] - target[:2], axis=1)
    near = dist <= params.max_redirect_m
    ground_z = float(np.median(nodes[near, 2])) if near.any() else float(target[2])
    raised = near & (nodes[:, 2] > ground_z + params.obstacle_min_height_m)
    close = raised & (dist < params.redirect_clearance_m)
    unsafe_now = bool((close & (labels == UNSAFE)).any())
    if not (seen_before and close.any()):
        return unsafe_now, None, 0.0
    marked = np.where(raised, UNSAFE, labels)
    if reachable is not None:  # a safe node out of the leg's reach is no choice (nor an obstacle)
        safe = np.flatnonzero(near & (marked == SAFE))
        marked[safe[~reachable(nodes[safe, :2])]] = UNKNOWN
    keep = near | (marked == UNSAFE)
    choice = safe_foothold(nodes[keep], marked[keep], target[:2], params.redirect_clearance_m)
    return unsafe_now, choice, float(nodes[raised, 2].max()) - ground_z


def land_offset(leg, pose, xy, shift):
    """Landing offsets (dx, dy) from ``leg``'s neutral point that put its paw on world points
    ``xy`` ((2,) or (K, 2)) with the feet's balance ``shift`` (base x-y) and the body at
    body_pose ``pose``; (2,) or (K, 2) as ``xy``."""
    xy = np.asarray(xy, dtype=float)
    flat = np.column_stack([xy.reshape(-1, 2), np.zeros(xy.size // 2)])
    base = to_horizontal(flat, pose.values["position"], pose.values["yaw"])[:, :2]
    land = base - np.asarray(leg.neutral_foot_xyz[:2]) - np.asarray(shift)
    return land.reshape(xy.shape)


def reachable(leg, pose, points_xy, shift):
    """Per world point (K, 2): can ``leg`` land there with the balance ``shift`` now and once it
    has faded out (one array IK test over all points, legbot.legs.common.reaches)."""
    land = land_offset(leg, pose, points_xy, shift).reshape(-1, 2)
    neutral = np.asarray(leg.neutral_foot_xyz, dtype=float)
    ok = np.ones(len(land), dtype=bool)
    for s in (shift, (0.0, 0.0)):
        feet = np.column_stack([neutral[0] + (land[:, 0] + s[0]), neutral[1] + (land[:, 1] + s[1]),
                                np.full(len(land), neutral[2] + 0.0)])
        ok &= reaches(leg, feet)
    return ok


def ease(u, start, end):
    """Cosine ease 0..1 of ``u`` between ``start`` and ``end``."""
    return (1 - math.cos(math.pi * min(1.0, max(0.0, (u - start) / (end - start))))) / 2


def over_obstacle(leg, lift, nominal_dz):
    """(x-y blend 0..1, dz) of a redirected swing at lift phase ``lift`` (not in the paper, whose
    robot steps high): from where the redirect found it, the foot rises to ``leg.over_dz`` in
    the first 30 % of the rest of the lift, moves over to the new landing point between 20 %
    and 80 % while it stays up, and comes down in the last 20 %; ``nominal_dz`` is the lift
    without a redirect."""
    u = min(1.0, max(0.0, (lift - leg.redirect_lift) / max(1.0 - leg.redirect_lift, 1e-9)))
    up = max(nominal_dz, leg.over_dz)
    return ease(u, 0.2, 0.8), nominal_dz + (up - nominal_dz) * ease(u, 0.0, 0.3) * (1.0 - ease(u, 0.8, 1.0))


def slow_swing(leg, t, lift, phase, obstacle_m, params):
    """Re-plan leg state ``leg``'s redirected swing from time ``t`` (at ``lift`` and swing
    ``phase``): its x-y path starts where the foot is now, it keeps ``redirect_lift_m`` above an
    obstacle ``obstacle_m`` high (at least the step height, at most twice that) until over the
    new landing point, and the rest of the swing slows down so that the lift takes ``redirect_swing_s`` more."""
    leg.swing_from_dx, leg.swing_from_dy, leg.redirect_lift = leg.dx, leg.dy, lift
    leg.over_dz = min(max(obstacle_m + params.redirect_lift_m, params.step_height_m), 2 * params.step_height_m)
    left = (1.0 - lift) * (1.0 - 2 * params.sway_fraction) * leg.swing_duration
    if 0 < left < params.redirect_swing_s:
        leg.swing_duration *= params.redirect_swing_s / left  # the same phase now, the rest stretched
        leg.swing_start_t = t - phase * leg.swing_duration


def touch_down(leg, lift, phase, down, sway_fraction):
    """A redirected paw measured on the ground (``down``: loaded, not the contact switch, which
    the force noise flips in the air) after it was up in this lift and has risen over the
    obstacle since the redirect (before, a paw against the block's edge: seed 0, RF from 2.98 s) lands
    where it is (not in the paper; its swing phase ends at the paw's contact, eq 3): leg state
    ``leg`` then holds its x-y and the lift it had, which fades out over the closing sway
    (``sway_fraction`` of the swing; swing ``phase`` 0..1). A body tilted towards the swinging
    leg puts the ground under a paw still lifted in the base frame (seed 0, RF's swing from
    5.54 s: 5.7 cm short of its new point, the lift not over), and moving on over and down to the
    planned point then pushed the body back off its only loaded paw (a fall)."""
    leg.airborne = leg.airborne or (lift > 0 and not down)
    risen = (lift - leg.redirect_lift) / max(1.0 - leg.redirect_lift, 1e-9) >= 0.3  # over_obstacle's rise
    if leg.touch_dz is None and leg.airborne and risen and down:
        leg.touch_dz, leg.land_dx, leg.land_dy = leg.dz, leg.dx, leg.dy
        leg.swing_from_dx, leg.swing_from_dy = leg.dx, leg.dy
    if leg.touch_dz is not None:
        leg.dz = leg.touch_dz * (min(1.0, (1.0 - phase) / sway_fraction) if sway_fraction > 0 else 0.0)
