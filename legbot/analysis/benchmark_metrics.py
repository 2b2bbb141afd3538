"""The benchmark's metrics of one run and of one (method, robot, course) cell over its seeds,
each from the logs alone.

Per run: success and time to goal (legbot.analysis.outcome), final position error, falls and
collisions (legbot.analysis.analyze / collisions: frontal foot, shin + upper leg as "leg",
body), cost of transport over the body's net displacement (legbot.analysis.cost_of_transport)
and the controller's time per control step (legbot.analysis.step_timing, only in logs that
recorded it). Per cell: the success rate, means over the runs that have the value, summed falls.
"""

import numpy as np

from legbot.analysis.analyze import analyze
from legbot.analysis.cost_of_transport import cost_of_transport
from legbot.analysis.outcome import outcome
from legbot.analysis.step_timing import step_timing
from legbot.recording.reader import shared_readers

COLLISION_KINDS = {"frontal_foot": ("frontal_foot",), "leg": ("shin", "upper_leg"), "body": ("body",)}


def run_metrics(log_path):
    """The benchmark metrics of the run at ``log_path`` (a dict; None where a value is missing)."""
    with shared_readers():  # analyze, the cost of transport and the timing read the log once
        a = analyze(log_path)
        displacement = float(np.hypot(*(a.trajectory.xy[-1] - a.trajectory.xy[0])))
        cot = cost_of_transport(log_path, displacement) or {}
        timing = step_timing(log_path) or {}
    metrics = outcome(a)
    counts = (a.collisions or {}).get("counts")
    metrics.update(
        falls=a.falls, displacement_m=displacement, duration_s=a.duration_s,
        collisions={kind: sum(counts[c] for c in parts) for kind, parts in COLLISION_KINDS.items()}
        if counts is not None else None,
        cost_of_transport=cot.get("cost_of_transport"), work_j=cot.get("work_j"), mass_kg=cot.get("mass_kg"),
        step_time_s=timing.get("mean_s"), step_time_p95_s=timing.get("p95_s"))
    return metrics


def _mean(values):
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def cell_metrics(runs):
    """Aggregate of a cell's run metrics (dicts of ``run_metrics``): {"n", "success_rate",
    "time_to_goal_s" (mean over successful runs), "final_error_m", "falls" (sum), "collisions"
    (mean per run, by kind), "cost_of_transport", "step_time_s"}; None for an empty cell."""
    if not runs:
        return None
    with_collisions = [r["collisions"] for r in runs if r["collisions"] is not None]
    return {
        "n": len(runs),
        "success_rate": sum(r["success"] for r in runs) / len(runs),
        "time_to_goal_s": _mean(r["time_to_goal_s"] for r in runs if r["success"]),
        "final_error_m": _mean(r["final_error_m"] for r in runs),
        "falls": int(sum(r["falls"] for r in runs)),
        "collisions": {kind: _mean(c[kind] for c in with_collisions) for kind in COLLISION_KINDS}
        if with_collisions else None,
        "cost_of_transport": _mean(r["cost_of_transport"] for r in runs),
        "step_time_s": _mean(r["step_time_s"] for r in runs),
    }


def representative(runs):
    """The run standing for a cell: the lowest seed whose success is the cell's majority outcome."""
    if not runs:
        return None
    majority = sum(r["success"] for r in runs) * 2 >= len(runs)
    return min((r for r in runs if r["success"] == majority), key=lambda r: r["seed"])
