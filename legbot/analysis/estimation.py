"""Obstacle-estimation errors from the log alone: what a method estimated vs the true obstacles.

Any method that estimates obstacles logs, in the values of a reading on /sensors/<name> (a
derived reading is fine), the key ``obstacle_estimate`` (docs/channels.md, "Obstacle
estimates"), in one of two forms:

- seen from a sensor (the titan8 camera, eqs 1-14): ``origin`` [x, y, z] m (world) and
  ``heading`` rad (world yaw of the viewing direction), plus any of ``distance_m`` (from the
  origin to the near face, horizontally along the heading), ``width_m`` (across the heading),
  ``height_m`` (top above the ground), ``depth_m`` (along the heading); ``lateral_m`` (the
  obstacle's offset to the left of the heading, default 0). Its obstacle is the first one the
  horizontal ray from origin + lateral (left normal) along the heading enters.
- a box in the world (a LiDAR segmentation): ``center`` [x, y] or [x, y, z] m and ``size``
  [sx, sy, sz] m (full extents, sx along ``yaw`` rad); its obstacle is the one with the
  nearest centre (in xy), and the errors are ``center_m`` (distance, in xy when the centre has
  no z), ``size_x_m``, ``size_y_m`` and ``size_z_m``, the true x and y extents taken along the
  estimate's axes (a box estimated turned by 90 deg compares its x with the true y).

Null quantities are not scored. True sizes come from /scene: a box's footprint is its rotated
rectangle; an ellipsoid or cylinder is scored by its bounding box (an approximation).
"""

import math

import numpy as np

RAY_QUANTITIES = ("width_m", "height_m", "depth_m", "distance_m")
BOX_QUANTITIES = ("center_m", "size_x_m", "size_y_m", "size_z_m")


def _axes(obstacle):
    yaw = obstacle.get("yaw", 0.0)
    return np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])


def ray_entry(obstacle, origin_xy, heading):
    """Horizontal distance (m) along ``heading`` from ``origin_xy`` to where the ray enters the
    obstacle's footprint rectangle, or None when it misses (slab method)."""
    direction = np.array([math.cos(heading), math.sin(heading)])
    centre = np.asarray(obstacle["position"][:2], dtype=float)
    near, far = -math.inf, math.inf
    for axis, half in zip(_axes(obstacle), np.asarray(obstacle["size"][:2], dtype=float) / 2):
        offset = float(axis @ (np.asarray(origin_xy, dtype=float) - centre))
        speed = float(axis @ direction)
        if abs(speed) < 1e-12:
            if abs(offset) > half:
                return None
            continue
        t1, t2 = sorted(((-half - offset) / speed, (half - offset) / speed))
        near, far = max(near, t1), min(far, t2)
    if near > far or far < 0:
        return None
    return max(near, 0.0)


def true_view(obstacle, origin_xy, heading):
    """The true (width, height, depth, distance) in m of ``obstacle`` seen along ``heading``."""
    sx, sy, sz = (float(v) for v in obstacle["size"])
    relative = obstacle.get("yaw", 0.0) - heading
    c, s = abs(math.cos(relative)), abs(math.sin(relative))
    top = float(obstacle["position"][2]) + sz / 2
    return {"width_m": s * sx + c * sy, "height_m": top, "depth_m": c * sx + s * sy,
            "distance_m": ray_entry(obstacle, origin_xy, heading)}


def _ray_match(estimate, obstacles):
    """(obstacle, true view) first entered by the estimate's ray, or None."""
    heading = float(estimate["heading"])
    left = np.array([-math.sin(heading), math.cos(heading)])
    origin = np.asarray(estimate["origin"][:2], dtype=float) + float(estimate.get("lateral_m") or 0.0) * left
    hits = [(ray_entry(o, origin, heading), o) for o in obstacles]
    hits = [(d, o) for d, o in hits if d is not None]
    if not hits:
        return None
    _, obstacle = min(hits, key=lambda hit: hit[0])
    truth = true_view(obstacle, estimate["origin"][:2], heading)
    if truth["distance_m"] is None:  # the unshifted ray misses: distance along the heading to the entry
        truth["distance_m"] = min(d for d, o in hits if o is obstacle)
    return obstacle, truth


def _box_errors(estimate, obstacles):
    """Errors of a box-form estimate against the obstacle with the nearest centre in xy."""
    centre = np.asarray(estimate["center"], dtype=float)
    if not obstacles:
        return None
    obstacle = min(obstacles, key=lambda o: float(np.linalg.norm(np.asarray(o["position"][:2]) - centre[:2])))
    offset = np.asarray(obstacle["position"][:len(centre)], dtype=float) - centre
    sx, sy, sz = (float(v) for v in obstacle["size"])
    turned = abs(math.cos(float(estimate.get("yaw") or 0.0) - obstacle.get("yaw", 0.0))) < math.sqrt(0.5)
    truth = (sy, sx, sz) if turned else (sx, sy, sz)
    found = {"center_m": (float(np.linalg.norm(offset)), None)}
    for key, est, true in zip(BOX_QUANTITIES[1:], estimate.get("size") or (), truth):
        if est is not None:
            found[key] = (float(est) - true, None)
    return found


def errors(estimate, obstacles):
    """(quantity -> (estimated - true, true distance m or None)) for one estimate, or None when
    it matches no obstacle."""
    if "center" in estimate:
        return _box_errors(estimate, obstacles)
    match = _ray_match(estimate, obstacles)
    if match is None:
        return None
    _, truth = match
    return {key: (float(estimate[key]) - truth[key], truth["distance_m"])
            for key in RAY_QUANTITIES if estimate.get(key) is not None and truth[key] is not None}


def summarise(estimates, obstacles):
    """The ``estimation`` object of `legbot analyze --json` from [(t s, sensor, estimate)].

    {"n_estimates", "n_matched", "sources": [sensor names], "quantities": {quantity: {"n",
    "mean_error_m", "mean_abs_error_m", "worst_error_m", "worst_t_s", "worst_at_distance_m"}}};
    None when the log holds no estimate.
    """
    if not estimates:
        return None
    per_quantity, matched = {}, 0
    for t, _, estimate in estimates:
        found = errors(estimate, obstacles)
        if found is None:
            continue
        matched += 1
        for key, (error, distance) in found.items():
            per_quantity.setdefault(key, []).append((error, t, distance))
    quantities = {}
    for key, rows in per_quantity.items():
        values = np.array([r[0] for r in rows])
        worst = max(rows, key=lambda r: abs(r[0]))
        quantities[key] = {"n": len(rows), "mean_error_m": float(values.mean()),
                           "mean_abs_error_m": float(np.abs(values).mean()), "worst_error_m": worst[0],
                           "worst_t_s": worst[1], "worst_at_distance_m": worst[2]}
    return {"n_estimates": len(estimates), "n_matched": matched,
            "sources": sorted({sensor for _, sensor, _ in estimates}), "quantities": quantities}
