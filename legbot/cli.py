"""The `legbot` command line: thin wrappers over run_scenario, analyze and the registries."""

import json
import os
import pathlib
import sys

import click

from legbot.cli_paths import NonEmptyPath, check_output_files, check_writable_dir, echo
from legbot.cli_sweeps import benchmark, sweep
from legbot.cli_training import train_error_model, train_foothold_classifier
from legbot.errors import UserError, one_line
from legbot.yamlio import file_problem

SCENARIOS_DIR = pathlib.Path(__file__).resolve().parents[1] / "scenarios"


def _run_with_progress(run_scenario, scenario, out, mirror, show):
    """run_scenario with a progress bar on stderr when ``show`` (a terminal and not --quiet)."""
    if not show:
        return run_scenario(scenario, out, mirror=mirror)
    from legbot.progress import RunProgress

    with RunProgress(scenario) as bar:
        return run_scenario(scenario, out, progress=bar.update, mirror=mirror)


def _echo_cost(scenario):
    """Print the one-line sensor cost estimate on stderr when the sensors will be slow."""
    from legbot.preflight import cost_line

    line = cost_line(scenario)
    if line:
        echo(line, err=True)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
def cli():
    """legbot: run legged-robot obstacle experiments in PyBullet and analyse their MCAP logs.

    \b
    Example:
      legbot run scenarios/demo.yaml
      legbot analyze logs/demo-0-*.mcap
    """


cli.add_command(sweep)
cli.add_command(benchmark)
cli.add_command(train_error_model)
cli.add_command(train_foothold_classifier)


@cli.command()
@click.argument("scenario", type=NonEmptyPath(dir_okay=False, path_type=pathlib.Path))
@click.option("--out", type=NonEmptyPath(dir_okay=False, path_type=pathlib.Path),
              help="log file to write (default logs/<scenario>-<seed>-<time>.mcap)")
@click.option("--seed", type=int, help="replace the scenario's seed")
@click.option("--set", "overrides", multiple=True, metavar="PATH=VALUE",
              help="override a field, e.g. --set controller.params.gait=tripod (repeatable)")
@click.option("--quiet", is_flag=True, help="print nothing but the log path")
@click.option("--live", is_flag=True, help="also stream every channel to Foxglove over a WebSocket on localhost "
                                           "(needs the extra: pip install 'legbot[live]')")
@click.option("--live-port", type=click.IntRange(0, 65535), default=8765, show_default=True,
              help="port of the --live server (0: any free port)")
def run(scenario, out, seed, overrides, quiet, live, live_port):
    """Run SCENARIO headless and record it; prints the log path last.

    With --live, open Foxglove's "Open connection" on ws://127.0.0.1:PORT to watch the run;
    the log is written as without it.

    Ctrl-C or SIGTERM ends the run with status "interrupted", a complete log and exit code 130.
    A run that fails inside (the controller or the simulation raises) prints one line and exits
    with code 1; its log is complete and ends with status "error".

    \b
    Example:
      legbot run scenarios/demo.yaml --set controller.params.gait=tripod --seed 3
      legbot run scenarios/demo.yaml --live --live-port 8765
    """
    from legbot.scenario import load_scenario
    from legbot.sim.loop import default_log_path, run_scenario

    loaded = load_scenario(scenario, overrides, seed)
    if out is not None:
        _check_log_path(out)
    out = out or default_log_path(loaded)  # named here, so that a crash can say where its log is
    if not quiet:
        _echo_cost(loaded)
    mirror = None
    if live:
        from legbot.recording.live import LiveMirror

        mirror = LiveMirror(live_port)
        click.echo(f"live: {mirror.url} (Foxglove: Open connection, Foxglove WebSocket)", err=True)
    try:
        result = _run_with_progress(run_scenario, loaded, out, mirror, show=not quiet and sys.stderr.isatty())
    except UserError:
        raise
    except Exception as exc:  # the controller or the simulation failed mid-run: the log is closed first
        if os.environ.get("LEGBOT_TRACEBACK"):
            raise
        echo(f"error: the run stopped with {exc.__class__.__name__}: {exc}; its log {out} ends with status "
             f"error (LEGBOT_TRACEBACK=1 shows where)", err=True)
        sys.exit(1)
    finally:
        if mirror is not None:
            mirror.close()
    if not quiet:
        echo(f"status {result.status}: {result.reason}; {result.sim_time_s:.1f} s simulated in "
                   f"{result.wall_time_s:.1f} s ({result.real_time_factor:.1f}x real time)", err=True)
    echo(result.log_path)
    if result.status == "interrupted":
        sys.exit(130)  # the log is complete; the exit code says the run did not end on its own


def _check_log_path(out):
    """A UserError when --out ``out`` names a directory, a FIFO
    or device (opening a FIFO blocks), an existing file that is not an MCAP log (the scenario
    itself, say: it would be overwritten), or one that cannot be created or written."""
    if os.path.isdir(out):  # not Path.is_dir: it raises on a name longer than 255 bytes
        raise UserError(f"--out {str(out)!r}: expected a log file, found a directory")
    if os.path.lexists(out):
        problem = file_problem(out, lookup_errors=False)  # a symlink loop, say: the writer names it
        if problem is not None:
            raise UserError(f"--out {out}: {problem}")
        if not _starts_as_mcap(out):
            raise UserError(f"--out {out}: the file exists and is not an MCAP log; expected a new or log file path "
                            f"(it would be overwritten)")
    check_writable_dir(out.parent, f"--out {out}")


def _starts_as_mcap(path):
    """Whether the file at ``path`` is empty or begins with the MCAP magic (or cannot be read:
    the writer then names the problem)."""
    from mcap.writer import MCAP0_MAGIC

    try:
        with open(path, "rb") as handle:
            head = handle.read(len(MCAP0_MAGIC))
    except OSError:
        return True
    return not head or MCAP0_MAGIC.startswith(head)


def _expand_logs(paths):
    """Log files named directly, plus every .mcap file in a named directory (a sweep's)."""
    logs = []
    for path in paths:
        if os.path.isdir(path):  # not Path.is_dir, as in _check_log_path
            found = sorted(path.glob("*.mcap"))
            if not found:
                raise UserError(f"{path}: no .mcap logs in this directory")
            logs.extend(found)
        else:
            logs.append(path)
    return logs


@cli.command()
@click.argument("logs", nargs=-1, required=True, type=NonEmptyPath(path_type=pathlib.Path))
@click.option("--json", "as_json", is_flag=True, help="print one JSON object on stdout")
@click.option("--plot", type=NonEmptyPath(dir_okay=False, path_type=pathlib.Path),
              help="write a PNG: xy path with start, goal and obstacles, and yaw over time")
def analyze(logs, as_json, plot):
    """Compute the metrics of a run from its MCAP log alone.

    Several logs, or a sweep directory, are grouped by their swept parameters with the mean,
    std, min and max of each metric (--json: {"runs": [...], "groups": [...]}). A log that
    cannot be read is listed with its error (status "unreadable") and the others are still
    analysed; the exit code is then 2.

    \b
    Example:
      legbot analyze logs/demo-0-20261213-120000.mcap --json --plot demo.png
      legbot analyze sweeps/hexapod
    """
    from legbot.analysis.aggregate import format_groups, group_runs
    from legbot.analysis.analyze import analyze as analyze_log
    from legbot.analysis.analyze import format_table
    from legbot.analysis.plot import check_plot_path, plot_run

    paths = _expand_logs(logs)
    if plot and len(paths) > 1:
        raise UserError("--plot: expected a single log, found several")
    if plot:
        check_plot_path(plot)
    if len(paths) == 1:
        result = analyze_log(paths[0])
        for warning in result.warnings:
            echo(f"warning: {paths[0]}: {warning}", err=True)
        click.echo(json.dumps(result.to_json()) if as_json else format_table(result))
    else:
        reports, problems = [], []
        for path in paths:  # a bad log is reported in its row; the others are still analysed
            try:
                result = analyze_log(path)
            except UserError as exc:
                problems.extend(exc.problems)
                reports.append({"log": str(path), "status": "unreadable", "error": "; ".join(exc.problems)})
                continue
            for warning in result.warnings:
                echo(f"warning: {path}: {warning}", err=True)
            reports.append(result.to_json())
        groups = group_runs([r for r in reports if "error" not in r])
        if as_json:
            click.echo(json.dumps({"runs": reports, "groups": groups}))
        else:
            click.echo(format_groups(groups))
            for report in reports:
                if "error" in report:
                    echo(f"unreadable: {report['error']}")
        if problems:
            raise UserError(problems)
    if plot:
        plot_run(paths[0], plot)
        echo(f"plot written to {plot}", err=True)


@cli.command()
@click.argument("scenarios", nargs=-1, required=True, type=NonEmptyPath(path_type=pathlib.Path))
@click.option("--set", "overrides", multiple=True, metavar="PATH=VALUE", help="override a field (repeatable)")
def validate(scenarios, overrides):
    """Check scenario files without running them; one line per problem.

    \b
    Example:
      legbot validate scenarios/*.yaml
    """
    from legbot.preflight import check_runnable
    from legbot.scenario import load_scenario

    problems = []
    for path in scenarios:
        try:
            loaded = load_scenario(path, overrides)
            check_runnable(loaded)
            echo(f"{path}: ok")
            _echo_cost(loaded)
        except UserError as exc:
            problems.extend(exc.problems)
    if problems:
        raise UserError(problems)


@cli.command(name="list")
@click.argument("what", type=click.Choice(["robots", "controllers", "sensors", "scenarios"]))
def list_(what):
    """List registered robots, controllers, sensor types, or the shipped scenario files.

    \b
    Example:
      legbot list controllers
    """
    if what == "scenarios":
        for path in sorted(SCENARIOS_DIR.rglob("*.yaml")):
            click.echo(str(path.relative_to(SCENARIOS_DIR.parent)))
        return
    registry = _registry(what)
    for name in registry.names():
        entry = registry.get(name)
        if what == "robots":
            summary = str(entry)  # robots are registered by their card file
        else:
            summary = (entry.__doc__ or "").strip().splitlines()[0]
        click.echo(f"{name:20s} {summary}")


@cli.command()
@click.argument("paper", type=click.Choice(["hexapod", "titan8", "aquro", "centauro", "hyq", "benchmark"]))
@click.argument("sweep_dir", type=NonEmptyPath(file_okay=False, path_type=pathlib.Path))
@click.option("--out", type=NonEmptyPath(file_okay=False, path_type=pathlib.Path),
              help="report directory (default reports/<paper>)")
def report(paper, sweep_dir, out):
    """Write a paper's reproduction report (Markdown + PNG) from a sweep directory (hexapod, hyq)
    or a directory of run logs (titan8, aquro, centauro); or the benchmark's results matrix
    from a `legbot benchmark` directory.

    \b
    Example:
      legbot sweep scenarios/hexapod/sweep.yaml --out sweeps/hexapod
      legbot report hexapod sweeps/hexapod --out reports/hexapod
      legbot report titan8 logs/titan8 --out reports/titan8
      legbot report aquro logs/aquro --out reports/aquro
      legbot report centauro logs/centauro --out reports/centauro
      legbot report hyq sweeps/hyq --out reports/hyq
      legbot report benchmark sweeps/benchmark --out reports/benchmark
    """
    if paper == "benchmark":
        from legbot.reports.benchmark import write_report
    elif paper == "titan8":
        from legbot.reports.titan8 import write_report
    elif paper == "aquro":
        from legbot.reports.aquro import write_report
    elif paper == "centauro":
        from legbot.reports.centauro import write_report
    elif paper == "hyq":
        from legbot.reports.hyq import write_report
    else:
        from legbot.reports.hexapod import write_report

    out = out or pathlib.Path("reports") / paper
    check_writable_dir(out, f"--out {out}")
    check_output_files([out / "report.md"], f"--out {out}")
    try:
        path = write_report(sweep_dir, out)
    except OSError as exc:  # a full disk, or a file of the report that is a directory
        raise UserError(f"{exc.filename or out}: cannot write the report: {exc.strerror or exc}") from None
    echo(path)


@cli.command()
@click.argument("what", type=click.Choice(["scenario", "sweep"]), default="scenario")
def schema(what):
    """Print the scenario file reference (docs/scenario.md) or the sweep file reference
    (docs/sweep.md).

    \b
    Example:
      legbot schema > docs/scenario.md
      legbot schema sweep > docs/sweep.md
    """
    if what == "sweep":
        from legbot.sweep_doc import sweep_reference

        click.echo(sweep_reference(), nl=False)
        return
    from legbot.schema_doc import scenario_reference

    click.echo(scenario_reference(), nl=False)


def _registry(what):
    if what == "robots":
        from legbot.robots import ROBOTS
        return ROBOTS
    if what == "controllers":
        import legbot.methods  # noqa: F401
        from legbot.methods.base import CONTROLLERS
        return CONTROLLERS
    import legbot.sensors  # noqa: F401
    from legbot.sensors.base import SENSORS
    return SENSORS


def _import_pybullet_quietly():
    """Import pybullet with fd 2 pointed at /dev/null: it writes a build-time banner to stderr at
    import, which would break the one-line error messages."""
    saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)
    try:
        import pybullet  # noqa: F401
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


def main():
    """Entry point: runs the CLI; a UserError becomes its lines on stderr and exit code 2."""
    _import_pybullet_quietly()
    try:
        cli.main(standalone_mode=False)
    except UserError as exc:
        for line in exc.problems:  # each one line already (legbot.errors.one_line)
            click.echo("error: " + line, err=True)
        sys.exit(2)
    except click.UsageError as exc:  # an unknown option, a missing argument, a value click refuses
        if isinstance(exc, click.exceptions.NoArgsIsHelpError):
            exc.show()
            sys.exit(exc.exit_code)
        hint = f" (see `{exc.ctx.command_path} --help`)" if exc.ctx is not None else ""
        click.echo("error: " + one_line(exc.format_message()) + hint, err=True)
        sys.exit(2)
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        sys.exit(130)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)


if __name__ == "__main__":
    main()
