"""The `legbot sweep` and `legbot benchmark` commands: many runs through legbot.sweep's
backends, with the same progress line, Ctrl-C handling and exit codes."""

import json
import pathlib
import sys

import click

from legbot.cli_paths import NonEmptyPath, echo
from legbot.errors import UserError


@click.command()
@click.argument("sweep_file", type=NonEmptyPath(dir_okay=False, path_type=pathlib.Path))
@click.option("--jobs", "-j", type=click.IntRange(min=1), default=2, show_default=True,
              help="parallel runs (processes, or the CPUs of a local Ray instance)")
@click.option("--out", type=NonEmptyPath(file_okay=False, path_type=pathlib.Path),
              help="directory for the logs and summary (default sweeps/<sweep file name>); on a Ray "
                   "cluster a path every node sees")
@click.option("--backend", type=click.Choice(["processes", "ray"]), default="processes", show_default=True,
              help="run each run as a local process or as a Ray task (needs legbot[cluster])")
@click.option("--address", help="Ray cluster to join: HEAD_IP:6379 (as `ray start --head` printed) or auto on a "
                                "node of the cluster (default: start a local "
                                "Ray instance with --jobs CPUs)")
def sweep(sweep_file, jobs, out, backend, address):
    """Run a grid of overrides x seeds over a base scenario; skips runs already logged.

    Writes one log per run plus summary.csv and summary.json into the output directory. Every
    run is checked before the first starts (a mistake: one line, exit 2). Ctrl-C or SIGTERM
    stops the sweep: running runs end "interrupted" with complete logs, queued runs do not
    start, the summary is written, exit code 130; run it again to redo those. Exit code 1 when
    runs failed. File format: docs/sweep.md.

    \b
    Example:
      legbot sweep scenarios/hexapod/sweep.yaml --jobs 2 --out sweeps/hexapod
      legbot sweep scenarios/hexapod/sweep.yaml --backend ray --address auto --out /shared/hexapod
    """
    from legbot.sweep import load_sweep, run_sweep

    _check_address(backend, address)
    loaded = load_sweep(sweep_file)
    out = out or pathlib.Path("sweeps") / sweep_file.stem
    rows, interrupted = _with_progress(
        lambda progress: run_sweep(loaded, out, jobs=jobs, progress=progress, backend=backend, address=address))
    failed = sum(1 for row in rows if row.get("error"))
    stopped_runs = sum(1 for row in rows if row.get("status") == "interrupted")
    ending = f"interrupted ({stopped_runs} runs stopped, run it again to finish); " if interrupted else ""
    echo(f"{ending}{len(rows)} runs ({failed} failed); summary in {out / 'summary.csv'}", err=True)
    echo(out)
    _exit_for(interrupted, failed)


def _check_address(backend, address):
    if address and backend != "ray":
        raise UserError("--address: only with --backend ray")


def _with_progress(run):
    """(rows, interrupted) of ``run(progress)``, a sweep or benchmark shown with the sweep's
    progress line on a terminal (only failed runs otherwise)."""
    from legbot.sweep import SweepInterrupted
    from legbot.sweep_progress import FailurePrinter, SweepProgress

    progress = SweepProgress() if sys.stderr.isatty() else FailurePrinter(lambda line: echo(line, err=True))
    try:
        return run(progress), False
    except SweepInterrupted as stopped:
        return stopped.rows, True


def _exit_for(interrupted, failed):
    """Exit 130 after Ctrl-C, 1 when some run failed (sweeps and benchmarks alike)."""
    if interrupted:
        sys.exit(130)
    if failed:
        sys.exit(1)


@click.command()
@click.argument("suite_file", type=NonEmptyPath(dir_okay=False, path_type=pathlib.Path))
@click.option("--jobs", "-j", type=click.IntRange(min=1), default=2, show_default=True,
              help="parallel runs (processes, or the CPUs of a local Ray instance)")
@click.option("--out", type=NonEmptyPath(file_okay=False, path_type=pathlib.Path),
              help="directory for the logs, summary and cells.json (default sweeps/<suite file name>)")
@click.option("--backend", type=click.Choice(["processes", "ray"]), default="processes", show_default=True,
              help="run each run as a local process or as a Ray task (needs legbot[cluster])")
@click.option("--address", help="Ray cluster to join (as for `legbot sweep`; default: a local Ray instance)")
def benchmark(suite_file, jobs, out, backend, address):
    """Run every (method, robot, course) cell of a benchmark suite over its seeds.

    Built on `legbot sweep`: one log per run, summary.csv / summary.json, complete logs skipped
    on a re-run, failed runs in the error column (exit code 1), Ctrl-C stops it (exit code 130;
    run it again to finish). A method that cannot run on a robot gets its one-line reason
    instead of runs. cells.json holds every cell's metrics; `legbot report benchmark DIR`
    turns it into the matrix.

    \b
    Example:
      legbot benchmark scenarios/benchmark/suite-quick.yaml --jobs 2 --out sweeps/benchmark-quick
      legbot report benchmark sweeps/benchmark-quick --out reports/benchmark-quick
    """
    from legbot.benchmark.runner import CELLS_FILE, run_benchmark
    from legbot.benchmark.suite import load_suite

    _check_address(backend, address)
    suite = load_suite(suite_file)
    out = out or pathlib.Path("sweeps") / suite_file.stem
    rows, interrupted = _with_progress(
        lambda progress: run_benchmark(suite, out, jobs=jobs, progress=progress, backend=backend,
                                       address=address)[0])
    failed = sum(1 for row in rows if row.get("error"))
    cells = json.loads((out / CELLS_FILE).read_text())["cells"]
    reasons = sum(1 for cell in cells if cell["reason"])
    ending = "interrupted (run it again to finish); " if interrupted else ""
    echo(f"{ending}{len(cells)} cells ({reasons} cannot run), {len(rows)} runs ({failed} failed); "
               f"metrics in {out / CELLS_FILE}", err=True)
    echo(out)
    _exit_for(interrupted, failed)
