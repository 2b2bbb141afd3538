"""Obstacle-box estimation errors and plans of a centauro run, from its log alone.

The estimates are the messages {"obstacles": [{depth_m, width_m, height_m, center_xy,
yaw_deg}]} on /sensors/centauro_obstacles; the true boxes are the log's /scene. Each estimate
is scored against the nearest true box (by centre): depth is the true extent along the
estimate's depth axis (the box side closer to it), width the other, as in the paper's Table 1
(errors are absolute, m). Plans are the /controller/decisions of kind "plan".
"""

import math

from legbot.recording import channels
from legbot.recording.reader import open_log

ESTIMATES_TOPIC = "/sensors/centauro_obstacles"


def match_errors(estimate, boxes):
    """Errors of one estimate against the nearest of the true ``boxes`` (scene obstacle dicts
    of type box), or None when there is no true box."""
    if not boxes:
        return None
    cx, cy = estimate["center_xy"]
    true = min(boxes, key=lambda b: math.hypot(b["position"][0] - cx, b["position"][1] - cy))
    sx, sy, sz = true["size"]
    along = abs(math.cos(math.radians(estimate["yaw_deg"]) - true["yaw"]))
    depth, width = (sx, sy) if along >= math.sqrt(0.5) else (sy, sx)
    return {"estimate": estimate, "true_size": [depth, width, sz],
            "true_center_xy": true["position"][:2],
            "depth_error_m": abs(estimate["depth_m"] - depth), "width_error_m": abs(estimate["width_m"] - width),
            "height_error_m": abs(estimate["height_m"] - sz),
            "center_error_m": math.hypot(true["position"][0] - cx, true["position"][1] - cy)}


def estimation(log_path, obstacles):
    """{"estimation": [errors per estimated obstacle], "plans": [{t, primitives, planning_ms}]}
    of the run at ``log_path``, or None when the log has no centauro estimates; ``obstacles``
    are the scene obstacles of legbot.analysis.analyze."""
    log = open_log(log_path)
    boxes = [o for o in obstacles if o["type"] == "box"]
    errors, plans, seen = [], [], False
    for topic, t, payload in log.messages((ESTIMATES_TOPIC, channels.DECISIONS.topic)):
        if topic == ESTIMATES_TOPIC:
            seen = True
            for estimate in payload["obstacles"]:
                matched = match_errors(estimate, boxes)
                if matched is not None:
                    errors.append({"t": t, **matched})
        elif payload.get("kind") == "plan":
            plans.append({"t": t, "primitives": payload["primitives"], "planning_ms": payload["planning_ms"],
                          "obstacle": payload["obstacle"]})
    if not seen:
        return None
    return {"estimation": errors, "plans": plans}
