"""The live line of a sweep on a terminal: runs done, failed and running, elapsed time and ETA
(a `rich` progress bar); failures are printed above it as they happen."""

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.progress import TimeRemainingColumn

from legbot.errors import one_line


class SweepProgress:
    """A rich progress display on stderr, refreshed from the sweep's own thread (no refresh
    thread, so forking a run never copies a lock held by one)."""

    def __init__(self, console=None):
        self.console = console or Console(stderr=True)
        self.failed = 0
        self.running = 0
        self._progress = Progress(
            TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TextColumn("runs"),
            TextColumn("[red]{task.fields[failed]} failed[/]  {task.fields[running]} running"),
            TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
            console=self.console, auto_refresh=False, speed_estimate_period=3600.0, transient=False)
        self._task = None

    def start(self, total, done):
        """``done`` of ``total`` runs are already complete (a re-run)."""
        self._progress.start()
        self._task = self._progress.add_task("sweep", total=total, completed=done, failed=0, running=0)
        self._progress.refresh()

    def started(self, run):
        """A run began."""
        self.running += 1
        self._update()

    def finished(self, run, error):
        """A run ended, with its failure text or None."""
        self.running -= 1
        if error:
            self.failed += 1
            self._progress.console.print(one_line(f"{run.log_path.name}: failed: {error}"), markup=False,
                                         highlight=False)
        self._progress.advance(self._task)
        self._update()

    def tick(self):
        """Redraw (elapsed time and ETA move on)."""
        self._progress.refresh()

    def close(self):
        """Leave the last state of the line on the terminal."""
        self._progress.stop()

    def _update(self):
        self._progress.update(self._task, failed=self.failed, running=self.running)
        self._progress.refresh()


class FailurePrinter:
    """Without a terminal: nothing but one line per failed run (the final line comes from the
    CLI)."""

    def __init__(self, echo):
        self.echo = echo

    def start(self, total, done):
        """Nothing to show."""

    def started(self, run):
        """Nothing to show."""

    def finished(self, run, error):
        """Print a failure."""
        if error:
            self.echo(f"{run.log_path.name}: failed: {error}")

    def tick(self):
        """Nothing to show."""

    def close(self):
        """Nothing to show."""
