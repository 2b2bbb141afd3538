"""Sudden obstacles and swing redirects from the log alone: when each obstacle appeared (a
/scene update after the start that adds obstacles), each ``swing_redirect`` decision, its
latency from the latest appearance before it, and whether its new landing point is clear of
every obstacle footprint in the scene."""

import math

from legbot.recording import channels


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
