"""A benchmark run's metrics kept beside its log, and the suite's ``keep_logs: representative``
rule, which removes the logs a cell's report does not link to: the full suite's logs do not fit
one disk (an AQuRo run with its four ToF sensors writes ~0.8 GB).

``<log>.metrics.json`` holds legbot.analysis.benchmark_metrics.run_metrics of the log, stamped
with the log's size and modification time like its analysis (legbot.sweep_analysis); the worker
that ran the scenario writes it. Per cell, ``prune`` keeps the logs of the lowest seed that
succeeded and of the lowest seed that did not, so the representative run (the lowest seed with
the majority outcome, legbot.analysis.benchmark_metrics.representative) keeps its log whatever
the other seeds give; every other finished run keeps its analysis and metrics but loses its log.
"""

import json

from legbot.errors import UserError
from legbot.sweep_analysis import drop_log, log_dropped, log_stamp, made_from, write_kept


def metrics_path(log_path):
    """Where the benchmark metrics of ``log_path`` (a pathlib.Path to an .mcap) are kept."""
    return log_path.with_name(log_path.stem + ".metrics.json")


def store_metrics(log_path):
    """Measure ``log_path``'s benchmark metrics and keep them beside it; returns them. Raises
    UserError when the log cannot be measured (nothing is kept then)."""
    from legbot.analysis.benchmark_metrics import run_metrics

    stamp = log_stamp(log_path)
    metrics = json.loads(json.dumps(run_metrics(log_path), default=float))
    write_kept(metrics_path(log_path), {**stamp, "metrics": metrics})
    return metrics


def load_metrics(log_path):
    """The benchmark metrics of ``log_path``: the kept ones when they belong to this very log or
    the log was dropped, else measured now (and kept). Raises UserError when neither works."""
    try:
        kept = json.loads(metrics_path(log_path).read_text())
        if isinstance(kept, dict) and made_from(kept, log_path) and _well_formed(kept.get("metrics")):
            return kept["metrics"]
    except (OSError, ValueError, RecursionError):  # a damaged or edited file: measured again
        pass
    if log_dropped(log_path):
        raise UserError(f"{log_path}: the log was dropped (keep_logs) and its metrics are missing")
    return store_metrics(log_path)


#: what the cell table reads of a run's metrics (legbot.analysis.benchmark_metrics.cell_metrics)
READ_METRICS = ("success", "falls", "final_error_m", "time_to_goal_s", "cost_of_transport", "collisions",
                "step_time_s")


def _well_formed(metrics):
    """Whether kept ``metrics`` have the shape store_metrics writes (an edited file may not)."""
    return (isinstance(metrics, dict) and all(key in metrics for key in READ_METRICS)
            and isinstance(metrics["collisions"], dict))


def keep_metrics(log_path):
    """Keep a fresh log's metrics (in the worker, after its run); a log that cannot be
    measured is left for the cell table to report."""
    try:
        store_metrics(log_path)
    except (UserError, OSError):
        pass


def prune(runs):
    """Drop the logs of ``runs`` (RunSpecs of one cell) that ``keep_logs: representative`` does
    not keep: of the finished runs, every log but the lowest seed's per outcome (success or
    not). Unfinished runs, and runs whose metrics cannot be read, keep their logs."""
    from legbot.sweep import run_is_done

    lowest = {}
    for run in sorted(runs, key=lambda r: r.seed):
        if not run_is_done(run.log_path):
            continue
        try:
            success = bool(load_metrics(run.log_path)["success"])
        except (UserError, KeyError, OSError):
            continue
        if success not in lowest:
            lowest[success] = run
        elif run.log_path.is_file():
            drop_log(run.log_path)
