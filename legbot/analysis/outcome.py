"""Whether a run succeeded, from its analysis (legbot.analysis.analyze): goal reached, no fall.

Goal reached: the run ended with status "goal", or its final body position lies inside the
goal tolerance. Time to goal: from the first pose to the first pose inside the tolerance.
"""

import numpy as np


def first_time_inside(t, xy, goal_xy, tolerance_m):
    """Seconds from ``t[0]`` to the first sample of ``xy`` (N, 2) within ``tolerance_m`` of
    ``goal_xy``, or None when it never gets there."""
    inside = np.hypot(*(np.asarray(xy, dtype=float) - np.asarray(goal_xy, dtype=float)).T) <= tolerance_m
    if not inside.any():
        return None
    return float(t[int(np.argmax(inside))] - t[0])


def outcome(analysis):
    """{"success", "goal_reached", "fell", "time_to_goal_s", "final_error_m", "status"} of an
    Analysis; time and error are None without a goal, the time also when it was never reached."""
    a, goal = analysis, analysis.goal
    final_error = a.final_error.distance_m if a.final_error is not None else None
    reached, time_to_goal = False, None
    if goal is not None:
        reached = a.status == "goal" or final_error <= goal["tolerance_m"]
        if reached:  # the last pose is inside, so the trajectory enters the tolerance somewhere
            time_to_goal = first_time_inside(a.trajectory.t, a.trajectory.xy, (goal["x_m"], goal["y_m"]),
                                             goal["tolerance_m"])
    fell = a.falls > 0 or a.status == "fall"
    return {"success": bool(reached and not fell), "goal_reached": bool(reached), "fell": bool(fell),
            "time_to_goal_s": time_to_goal, "final_error_m": final_error, "status": a.status}
