"""The plans of a primitive planner (the centauro controller), from the log alone.

A plan is a /controller/decisions message of kind "plan" {"t", "primitives", "planning_ms",
"obstacle"}; the obstacle estimates themselves are scored by legbot.analysis.estimation.
"""

from legbot.recording import channels


def plans(log):
    """[{t, primitives, planning_ms, obstacle}] of every plan decision in ``log`` (a legbot
    log opened with legbot.recording.reader.open_log), or None when it has none."""
    found = [{"t": t, "primitives": d["primitives"], "planning_ms": d["planning_ms"], "obstacle": d["obstacle"]}
             for _, t, d in log.messages((channels.DECISIONS.topic,)) if d.get("kind") == "plan"]
    return found or None
