"""The method's perception + planning time per control step, from a log's /controller/timing.

That channel exists only when the scenario set ``recording.timing`` (wall-clock time differs
between runs, so it is off by default); each message is one controller step call's duration.
"""

import numpy as np

from legbot.recording import channels
from legbot.recording.reader import open_log


def step_timing(log_path):
    """{"n", "mean_s", "median_s", "p95_s", "max_s"} of the controller step times of the run at
    ``log_path``, or None when the log has no timing channel."""
    steps = [payload["step_s"] for _, _, payload in open_log(log_path).messages([channels.TIMING.topic])]
    if not steps:
        return None
    steps = np.asarray(steps, dtype=float)
    return {"n": int(len(steps)), "mean_s": float(steps.mean()), "median_s": float(np.median(steps)),
            "p95_s": float(np.percentile(steps, 95)), "max_s": float(steps.max())}
