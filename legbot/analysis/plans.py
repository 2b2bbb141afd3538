"""The plans of a primitive planner (the centauro controller), from the log alone.

A plan is a /controller/decisions message of kind "plan" {"t", "primitives", "planning_ms",
"obstacle"}; the obstacle estimates themselves are scored by legbot.analysis.estimation.
"""

import math

from legbot.recording import channels

#: how far (m) outside a true box's footprint a plan's estimated centre may lie and still be its plan
MATCH_MARGIN_M = 0.1


def plans(log):
    """[{t, primitives, planning_ms, obstacle}] of every plan decision in ``log`` (a legbot
    log opened with legbot.recording.reader.open_log), or None when it has none."""
    found = [{"t": t, "primitives": d["primitives"], "planning_ms": d["planning_ms"], "obstacle": d["obstacle"]}
             for _, t, d in log.messages((channels.DECISIONS.topic,)) if d.get("kind") == "plan"]
    return found or None


def crossing(primitives):
    """How a plan crosses its obstacle, from its primitive names: "DriveAround", "StepOver",
    "StepOn all four" (four StepOns before the first StepDown: every wheel on top at once),
    "StepOn", "Drive", or "none" for an empty plan."""
    for name in ("DriveAround", "StepOver"):
        if name in primitives:
            return name
    if "StepOn" in primitives:
        before_down = primitives[:primitives.index("StepDown")] if "StepDown" in primitives else primitives
        return "StepOn all four" if before_down.count("StepOn") >= 4 else "StepOn"
    return "Drive" if "Drive" in primitives else "none"


def _inside(obstacle, xy, margin):
    """Whether ``xy`` lies in the footprint of the /scene box ``obstacle`` grown by ``margin`` (m)."""
    c, s = math.cos(obstacle["yaw"]), math.sin(obstacle["yaw"])
    dx, dy = xy[0] - obstacle["position"][0], xy[1] - obstacle["position"][1]
    return (abs(c * dx + s * dy) <= obstacle["size"][0] / 2 + margin
            and abs(-s * dx + c * dy) <= obstacle["size"][1] / 2 + margin)


def crossings(found, obstacles):
    """Which true obstacle each plan of ``found`` (``plans``) was for, and how it crossed it:
    (per obstacle of ``obstacles`` (/scene dicts), the crossings of its plans in time order;
    the plans whose estimated centre lies on no box, as [{t, center_xy}]). A plan belongs to
    the nearest box (by centre) whose footprint, grown by MATCH_MARGIN_M, holds its estimate's
    centre."""
    boxes = [o for o in obstacles if o["type"] == "box"]
    per_box, unmatched = [[] for _ in boxes], []
    for plan in found or ():
        xy = plan["obstacle"]["center_xy"]
        holding = [k for k, box in enumerate(boxes) if _inside(box, xy, MATCH_MARGIN_M)]
        if not holding:
            unmatched.append({"t": plan["t"], "center_xy": xy})
            continue
        k = min(holding, key=lambda i: math.dist(boxes[i]["position"][:2], xy))
        per_box[k].append(crossing(plan["primitives"]))
    return list(zip(boxes, per_box)), unmatched
