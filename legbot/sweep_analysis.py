"""A sweep run's `legbot analyze --json` result, kept beside its log as ``<log>.analysis.json``.

The worker that ran the scenario analyses its log right away, so the analyses of a sweep run in
parallel on its workers instead of one after another in the sweep process when it writes the
summary, and a resumed sweep decides which runs are done without re-reading every log. The file
records the log's size and modification time: a log written again (a re-run) is analysed again.
A log removed on purpose to save disk (``drop_log``, `legbot benchmark`'s ``keep_logs``) leaves its
analysis marked ``log_dropped``: the run counts as done and its analysis still stands.
"""

import json
import os

from legbot.errors import UserError


def analysis_path(log_path):
    """Where the analysis of ``log_path`` (a pathlib.Path to an .mcap) is kept."""
    return log_path.with_name(log_path.stem + ".analysis.json")


def log_stamp(log_path):
    """The size and modification time of ``log_path``: what a kept result is checked against."""
    stat = log_path.stat()
    return {"log_bytes": stat.st_size, "log_mtime_ns": stat.st_mtime_ns}


def write_kept(target, data):
    """Write ``data`` as JSON to ``target`` through a temporary file: a run killed while writing
    leaves no half file behind."""
    partial = target.with_name(target.name + ".partial")
    partial.write_text(json.dumps(data))
    os.replace(partial, target)


def made_from(kept, log_path):
    """True when the kept result ``kept`` (a mapping with the log's stamp) was made from this very
    log, or the log was dropped (``drop_log``)."""
    if log_dropped(log_path):
        return True
    try:
        return {key: kept.get(key) for key in ("log_bytes", "log_mtime_ns")} == log_stamp(log_path)
    except (OSError, AttributeError):
        return False


def store_analysis(log_path):
    """Analyse ``log_path`` and keep the result beside it; returns the result as plain JSON
    values. Raises UserError when the log cannot be analysed (nothing is kept then)."""
    from legbot.analysis.analyze import analyze

    stamp = log_stamp(log_path)
    result = json.loads(json.dumps(analyze(log_path).to_json(), default=str))
    write_kept(analysis_path(log_path), {**stamp, "analysis": result})
    return result


def _kept(log_path):
    """The kept file of ``log_path`` as a mapping, or None when it is missing, unreadable or not
    of the shape written here (an analysis mapping with its complete and status fields): a
    damaged or tampered file counts as absent, so the log is analysed again."""
    try:
        kept = json.loads(analysis_path(log_path).read_text())
    except (OSError, ValueError, RecursionError):
        return None
    analysis = kept.get("analysis") if isinstance(kept, dict) else None
    return kept if isinstance(analysis, dict) and {"complete", "status"} <= analysis.keys() else None


def log_dropped(log_path):
    """True when ``log_path`` was removed by ``drop_log`` (its analysis is kept)."""
    if log_path.is_file():
        return False
    kept = _kept(log_path)
    return bool(kept and kept.get("log_dropped"))


def has_result(log_path):
    """True when the run of ``log_path`` left a log, or a dropped log's kept analysis."""
    return log_path.is_file() or log_dropped(log_path)


def drop_log(log_path):
    """Remove the log ``log_path`` after making sure its analysis is kept, marked
    ``log_dropped`` (the analysis stands for the run from then on)."""
    load_analysis(log_path)
    write_kept(analysis_path(log_path), {**_kept(log_path), "log_dropped": True})
    log_path.unlink()


def load_analysis(log_path):
    """The analysis of ``log_path``: the kept one when it belongs to this very log (or the log
    was dropped), else a new one (kept for next time). Raises UserError when the log cannot be
    analysed."""
    kept = _kept(log_path)
    if kept is not None and made_from(kept, log_path):
        return kept["analysis"]
    return store_analysis(log_path)


def analyse_after_run(log_path):
    """Keep the analysis of a run's fresh log; a log that cannot be analysed is left for the
    summary to report."""
    try:
        store_analysis(log_path)
    except (UserError, OSError):
        pass
