"""The legged-robot keys of `legbot analyze --json`: gaits from foot contacts and the swing
redirects after sudden obstacles, ladder-rung detection errors (one entry point for analyze)."""

from legbot.analysis.gaits import analyze_gaits
from legbot.analysis.ladder import analyze_ladder
from legbot.analysis.redirects import analyze_redirects


def legged_metrics(log):
    """{"gaits": ..., "swing_redirects": ..., "ladder": ...} of an open log; each None when the
    run has none."""
    return {"gaits": analyze_gaits(log), "swing_redirects": analyze_redirects(log), "ladder": analyze_ladder(log)}
