"""The progress bar of `legbot run` on a terminal (rich): towards the goal or the time limit.

A run ends at the goal or at its duration, whichever comes first, so the bar shows the larger
of the two fractions: simulated time over the duration, and the distance covered towards the
goal (1 - remaining / start distance). The ETA is rich's, from the rate the bar fills.
"""

import math

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn


def run_fraction(t, duration_s, xy, start_xy, goal_xy):
    """The part of the run done, 0..1: the larger of t / duration and the goal distance covered."""
    by_time = min(t / duration_s, 1.0) if duration_s > 0 else 1.0
    span = math.dist(start_xy, goal_xy)
    by_goal = 0.0 if span <= 0 else min(max(1.0 - math.dist(xy, goal_xy) / span, 0.0), 1.0)
    return max(by_time, by_goal)


class RunProgress:
    """A context manager whose ``update(t, duration_s, wall_s, position)`` redraws the bar on
    stderr (the signature of run_scenario's ``progress``)."""

    def __init__(self, scenario):
        start = scenario.robot.start
        self.start_xy = (start.x, start.y)
        self.goal_xy = tuple(scenario.goal.position)
        self._bar = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                             TextColumn("{task.fields[detail]}"), TimeElapsedColumn(), TextColumn("ETA"),
                             TimeRemainingColumn(), console=Console(stderr=True), transient=True)
        self._task = self._bar.add_task(scenario.name, total=1.0, detail="")

    def __enter__(self):
        self._bar.start()
        return self

    def __exit__(self, *exc):
        self._bar.stop()

    def update(self, t, duration_s, wall_s, position):
        """Redraw for simulated time ``t`` (s) and body ``position`` (m, world)."""
        xy = tuple(position[:2])
        rtf = t / wall_s if wall_s > 0 else 0.0
        detail = (f"sim {t:6.1f}/{duration_s:g} s, {math.dist(xy, self.goal_xy):5.2f} m to the goal, "
                  f"{rtf:4.1f}x real time")
        self._bar.update(self._task, completed=run_fraction(t, duration_s, xy, self.start_xy, self.goal_xy),
                         detail=detail)
