"""Sudden obstacles and swing redirects from the log alone: when each obstacle appeared (a
/scene update after the start that adds obstacles), each ``swing_redirect`` decision, its
latency from the latest appearance before it, and whether its new landing point is clear of
every obstacle footprint in the scene; and, for sudden-obstacle trials, when a blind run's
paws fly and where they aim (``swing_aims``)."""

import math

from legbot.recording import channels

# The paper drops its obstacle "0.1 S after the leg starts swinging" and redirects the swing
# 0.11 s later, so its swing lasted more than 0.21 s; it gives no swing duration. A trial here
# drops the block a third of the way through the paw's flight, as 0.1 s is of a 0.3 s swing
# (0.1 s after this robot's measured lift-off left seed 1's paws 0.000-0.034 s of flight).
FLIGHT_FRACTION = 1 / 3


def _inside(xy, obstacle, margin=0.0):
    """True when world point ``xy`` lies within an obstacle's footprint grown by ``margin`` (m)."""
    x, y = xy[0] - obstacle["position"][0], xy[1] - obstacle["position"][1]
    c, s = math.cos(-obstacle["yaw"]), math.sin(-obstacle["yaw"])
    u, v = c * x - s * y, s * x + c * y
    return abs(u) <= obstacle["size"][0] / 2 + margin and abs(v) <= obstacle["size"][1] / 2 + margin


def analyze_redirects(log):
    """{"appearances": [{t, n_obstacles}], "redirects": [{t, leg, from_xy, to_xy, latency_s,
    clear}]} or None when the run had neither."""
    from legbot.analysis.analyze import _obstacles_and_goal  # analyze imports this module
    appearances, redirects, obstacles, count = [], [], [], None
    for topic, t, payload in log.messages([channels.SCENE.topic, channels.DECISIONS.topic]):
        if topic == channels.SCENE.topic:
            obstacles = _obstacles_and_goal(payload)[0]
            if count is not None and len(obstacles) > count:
                appearances.append({"t": t, "n_obstacles": len(obstacles)})
            count = len(obstacles)
        elif payload.get("kind") == "swing_redirect":
            since = [a["t"] for a in appearances if a["t"] <= t]
            redirects.append({"t": t, "leg": payload["leg"], "from_xy": payload["from_xy"], "to_xy": payload["to_xy"],
                              "latency_s": t - since[-1] if since else None,
                              "clear": not any(_inside(payload["to_xy"], o) for o in obstacles)})
    if not appearances and not redirects:
        return None
    return {"appearances": appearances, "redirects": redirects}


def swing_aims(log, leg, first_s, count, fraction=FLIGHT_FRACTION):
    """Up to ``count`` swings of ``leg`` starting (``swing_start`` decision) at or after
    ``first_s`` in an open ``log``: dicts of start, lift and land (s: the paw's planned flight,
    the decision's ``flight_s``), appear (``fraction`` of the flight after its lift-off,
    ms-rounded: the paper drops its obstacle 0.1 s into the swing, see FLIGHT_FRACTION), aim
    (world xy: the controller state's predicted ``landing`` of the leg then) and yaw (rad, the
    heading then)."""
    starts = [(t, p["flight_s"]) for _, t, p in log.messages([channels.DECISIONS.topic])
              if p.get("kind") == "swing_start" and p["leg"] == leg and t >= first_s]
    states = [(t, p) for _, t, p in log.messages([channels.STATE.topic])]
    poses = [(t, p) for _, t, p in log.messages([channels.POSE.topic])]
    found = []
    for start, (lift, land) in starts[:count]:
        appear = round(lift + fraction * (land - lift), 3)
        aim = next((p["landing"][leg] for t, p in states if t >= appear and leg in p.get("landing", {})), None)
        if aim is None:
            continue
        q = min(poses, key=lambda a: abs(a[0] - appear))[1].pose.orientation
        found.append({"start": start, "lift": lift, "land": land, "appear": appear, "aim": [float(v) for v in aim],
                      "yaw": math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))})
    return found
