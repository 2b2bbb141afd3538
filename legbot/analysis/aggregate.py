"""Many runs at once: group analyses by their swept parameters and summarise each metric."""

import math

import numpy as np

from legbot.errors import one_line

# The per-run numbers that are summarised, as (label, getter on Analysis.to_json()).
METRICS = (
    ("relative_error", lambda r: r["relative_error"]),
    ("distance_m", lambda r: r["final_error"] and r["final_error"]["distance_m"]),
    ("dx_m", lambda r: r["final_error"] and r["final_error"]["dx_m"]),
    ("dy_m", lambda r: r["final_error"] and r["final_error"]["dy_m"]),
    ("dyaw_deg", lambda r: r["final_error"] and r["final_error"]["dyaw_deg"]),
    ("path_length_m", lambda r: r["path_length_m"]),
    ("duration_s", lambda r: r["duration_s"]),
    ("mean_speed_mps", lambda r: r["mean_speed_mps"]),
    ("contact_events", lambda r: r["contact_events"]),
    ("falls", lambda r: r["falls"]),
)


def stats(values):
    """{n, mean, std, min, max} of the finite numbers in ``values`` (std: population, ddof 0)."""
    finite = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if finite.size == 0:
        return {"n": 0, "mean": None, "std": None, "min": None, "max": None}
    return {"n": int(finite.size), "mean": float(finite.mean()), "std": float(finite.std()),
            "min": float(finite.min()), "max": float(finite.max())}


def group_runs(reports, keys=None):
    """Group `analyze --json` dicts by the values of their ``overrides`` at ``keys``.

    ``keys`` defaults to every override key seen. Returns a list of {"group": {key: value},
    "runs": n, "statuses": {status: count}, "metrics": {name: stats}} in first-seen order.
    """
    if keys is None:
        keys = list(dict.fromkeys(k for r in reports for k in r.get("overrides", {})))
    groups = {}
    for report in reports:
        label = tuple((k, report.get("overrides", {}).get(k)) for k in keys)
        groups.setdefault(label, []).append(report)
    summary = []
    for label, members in groups.items():
        statuses = {}
        for member in members:
            statuses[member["status"]] = statuses.get(member["status"], 0) + 1
        summary.append({"group": dict(label), "runs": len(members), "statuses": statuses,
                        "metrics": {name: stats([get(m) for m in members]) for name, get in METRICS}})
    return summary


def _cell(value, fmt):
    return "-" if value is None else format(value, fmt)


def format_groups(summary):
    """A plain-text table: one block per group, one row per metric with mean, std, min, max."""
    lines = []
    for entry in summary:
        label = ", ".join(f"{k}={v}" for k, v in entry["group"].items()) or "all runs"
        statuses = ", ".join(f"{s} {n}" for s, n in entry["statuses"].items())
        lines.append(one_line(f"{label}  ({entry['runs']} runs: {statuses})"))  # values from the logs
        lines.append(f"  {'metric':16s} {'mean':>10s} {'std':>10s} {'min':>10s} {'max':>10s}")
        for name, s in entry["metrics"].items():
            lines.append(f"  {name:16s} " + " ".join(f"{_cell(s[k], '10.4f')}" for k in ("mean", "std", "min", "max")))
        lines.append("")
    return "\n".join(lines)
