"""Ladder-rung detection errors from the log alone: the true rungs are the elevated horizontal
bars of /scene (boxes or cylinders resting above the ground, at least three times as wide in y
as deep in x), the detections every ``ladder_rungs`` decision (the controller sends one whenever the count of
rungs it sees changes). In each decision a true rung is matched to the detection nearest in
height (within 10 cm); its error there is the x-z distance from the detection to the rung's
axis (a hook paw grips the axis line). Per rung: the median error over the decisions that found
it and the fraction of decisions that did."""

import numpy as np

import math

from legbot.recording import channels


def true_rungs(obstacles):
    """The rung-like obstacles of a /scene obstacle list: [{x, z, y_min, y_max}], lowest first."""
    rungs = []
    for o in obstacles:
        sx, sy, sz = o["size"]
        if o["position"][2] - sz / 2 > 0.01 and sy >= 3 * sx and sy >= 3 * sz:
            rungs.append({"x": o["position"][0], "z": o["position"][2], "y_min": o["position"][1] - sy / 2,
                          "y_max": o["position"][1] + sy / 2})
    return sorted(rungs, key=lambda r: r["z"])


def analyze_ladder(log):
    """{"true_rungs", "detected" (the latest), "n_decisions", "errors": [{z_true, error_m or None,
    found_fraction}], "max_error_m"} or None without ladder_rungs decisions."""
    from legbot.analysis.analyze import _obstacles_and_goal  # analyze imports this module
    obstacles, decisions = [], []
    for topic, t, payload in log.messages([channels.SCENE.topic, channels.DECISIONS.topic]):
        if topic == channels.SCENE.topic:
            obstacles = _obstacles_and_goal(payload)[0]
        elif payload.get("kind") == "ladder_rungs":
            decisions.append(payload["rungs"])
    if not decisions:
        return None
    errors = []
    for rung in true_rungs(obstacles):
        found = []
        for detected in decisions:
            near = min(detected, key=lambda d: abs(d["z"] - rung["z"]), default=None)
            error = math.hypot(near["x"] - rung["x"], near["z"] - rung["z"]) if near else math.inf
            if error < 0.1:
                found.append(error)
        errors.append({"z_true": rung["z"], "error_m": float(np.median(found)) if found else None,
                       "found_fraction": len(found) / len(decisions)})
    found = [e["error_m"] for e in errors if e["error_m"] is not None]
    return {"true_rungs": true_rungs(obstacles), "detected": decisions[-1], "n_decisions": len(decisions),
            "errors": errors, "max_error_m": max(found) if found else None}
