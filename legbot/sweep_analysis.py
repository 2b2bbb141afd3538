"""A sweep run's `legbot analyze --json` result, kept beside its log as ``<log>.analysis.json``.

The worker that ran the scenario analyses its log right away, so the analyses of a sweep run in
parallel on its workers instead of one after another in the sweep process when it writes the
summary, and a resumed sweep decides which runs are done without re-reading every log. The file
records the log's size and modification time: a log written again (a re-run) is analysed again.
"""

import json
import os

from legbot.errors import UserError


def analysis_path(log_path):
    """Where the analysis of ``log_path`` (a pathlib.Path to an .mcap) is kept."""
    return log_path.with_name(log_path.stem + ".analysis.json")


def _stamp(log_path):
    stat = log_path.stat()
    return {"log_bytes": stat.st_size, "log_mtime_ns": stat.st_mtime_ns}


def store_analysis(log_path):
    """Analyse ``log_path`` and keep the result beside it; returns the result as plain JSON
    values. Raises UserError when the log cannot be analysed (nothing is kept then)."""
    from legbot.analysis.analyze import analyze

    stamp = _stamp(log_path)
    result = json.loads(json.dumps(analyze(log_path).to_json(), default=str))
    target = analysis_path(log_path)
    partial = target.with_name(target.name + ".partial")
    partial.write_text(json.dumps({**stamp, "analysis": result}))
    os.replace(partial, target)  # a run killed while writing leaves no half file behind
    return result


def load_analysis(log_path):
    """The analysis of ``log_path``: the kept one when it belongs to this very log, else a new
    one (kept for next time). Raises UserError when the log cannot be analysed."""
    try:
        kept = json.loads(analysis_path(log_path).read_text())
        if {key: kept.get(key) for key in ("log_bytes", "log_mtime_ns")} == _stamp(log_path):
            return kept["analysis"]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return store_analysis(log_path)


def analyse_after_run(log_path):
    """Keep the analysis of a run's fresh log; a log that cannot be analysed is left for the
    summary to report."""
    try:
        store_analysis(log_path)
    except (UserError, OSError):
        pass
