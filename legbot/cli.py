"""The `legbot` command line: thin wrappers over run_scenario, analyze and the registries."""

import json
import os
import pathlib
import sys

import click

from legbot.errors import UserError

SCENARIOS_DIR = pathlib.Path(__file__).resolve().parents[1] / "scenarios"


def _progress_printer():
    """A progress callback drawing a one-line bar on stderr, or None when not on a terminal."""
    if not sys.stderr.isatty():
        return None

    def show(t, duration, wall):
        width = 30
        done = int(width * min(t / duration, 1.0))
        rtf = t / wall if wall > 0 else 0.0
        click.echo(f"\r[{'#' * done}{'-' * (width - done)}] sim {t:7.1f}/{duration:g} s  {rtf:5.1f}x real time",
                   err=True, nl=False)
    return show


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
def cli():
    """legbot: run legged-robot obstacle experiments in PyBullet and analyse their MCAP logs.

    \b
    Example:
      legbot run scenarios/demo.yaml
      legbot analyze logs/demo-0-*.mcap
    """


@cli.command()
@click.argument("scenario", type=click.Path(dir_okay=False, path_type=pathlib.Path))
@click.option("--out", type=click.Path(dir_okay=False, path_type=pathlib.Path),
              help="log file to write (default logs/<scenario>-<seed>-<time>.mcap)")
@click.option("--seed", type=int, help="replace the scenario's seed")
@click.option("--set", "overrides", multiple=True, metavar="PATH=VALUE",
              help="override a field, e.g. --set controller.params.gait=tripod (repeatable)")
@click.option("--quiet", is_flag=True, help="print nothing but the log path")
def run(scenario, out, seed, overrides, quiet):
    """Run SCENARIO headless and record it; prints the log path last.

    \b
    Example:
      legbot run scenarios/demo.yaml --set controller.params.gait=tripod --seed 3
    """
    from legbot.scenario import load_scenario
    from legbot.sim.loop import run_scenario

    loaded = load_scenario(scenario, overrides, seed)
    result = run_scenario(loaded, out, progress=None if quiet else _progress_printer())
    if not quiet:
        if sys.stderr.isatty():
            click.echo("", err=True)
        click.echo(f"status {result.status}: {result.reason}; {result.sim_time_s:.1f} s simulated in "
                   f"{result.wall_time_s:.1f} s ({result.real_time_factor:.1f}x real time)", err=True)
    click.echo(str(result.log_path))


def _expand_logs(paths):
    """Log files named directly, plus every .mcap file in a named directory (a sweep's)."""
    logs = []
    for path in paths:
        if path.is_dir():
            found = sorted(path.glob("*.mcap"))
            if not found:
                raise UserError(f"{path}: no .mcap logs in this directory")
            logs.extend(found)
        else:
            logs.append(path)
    return logs


@cli.command()
@click.argument("logs", nargs=-1, required=True, type=click.Path(path_type=pathlib.Path))
@click.option("--json", "as_json", is_flag=True, help="print one JSON object on stdout")
@click.option("--plot", type=click.Path(dir_okay=False, path_type=pathlib.Path),
              help="write a PNG: xy path with start, goal and obstacles, and yaw over time")
def analyze(logs, as_json, plot):
    """Compute the metrics of a run from its MCAP log alone.

    Several logs, or a sweep directory, are grouped by their swept parameters with the mean,
    std, min and max of each metric (--json: {"runs": [...], "groups": [...]}).

    \b
    Example:
      legbot analyze logs/demo-0-20261213-120000.mcap --json --plot demo.png
      legbot analyze sweeps/hexapod
    """
    from legbot.analysis.aggregate import format_groups, group_runs
    from legbot.analysis.analyze import analyze as analyze_log
    from legbot.analysis.analyze import format_table
    from legbot.analysis.plot import plot_run

    paths = _expand_logs(logs)
    if plot and len(paths) > 1:
        raise UserError("--plot: expected a single log, found several")
    results = []
    for path in paths:
        result = analyze_log(path)
        for warning in result.warnings:
            click.echo(f"warning: {path}: {warning}", err=True)
        results.append(result)
    if len(results) == 1:
        click.echo(json.dumps(results[0].to_json()) if as_json else format_table(results[0]))
    else:
        reports = [r.to_json() for r in results]
        groups = group_runs(reports)
        click.echo(json.dumps({"runs": reports, "groups": groups}) if as_json else format_groups(groups))
    if plot:
        plot_run(paths[0], plot)
        click.echo(f"plot written to {plot}", err=True)


@cli.command()
@click.argument("scenarios", nargs=-1, required=True, type=click.Path(path_type=pathlib.Path))
@click.option("--set", "overrides", multiple=True, metavar="PATH=VALUE", help="override a field (repeatable)")
def validate(scenarios, overrides):
    """Check scenario files without running them; one line per problem.

    \b
    Example:
      legbot validate scenarios/*.yaml
    """
    from legbot.scenario import load_scenario

    problems = []
    for path in scenarios:
        try:
            load_scenario(path, overrides)
            click.echo(f"{path}: ok")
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
@click.argument("sweep_file", type=click.Path(dir_okay=False, path_type=pathlib.Path))
@click.option("--jobs", "-j", type=int, default=2, show_default=True, help="parallel processes")
@click.option("--out", type=click.Path(file_okay=False, path_type=pathlib.Path),
              help="directory for the logs and summary (default sweeps/<sweep file name>)")
def sweep(sweep_file, jobs, out):
    """Run a grid of overrides x seeds over a base scenario; skips runs already logged.

    Writes one log per run plus summary.csv and summary.json into the output directory.

    \b
    Example:
      legbot sweep scenarios/hexapod/sweep.yaml --jobs 2 --out sweeps/hexapod
    """
    from legbot.sweep import load_sweep, run_sweep

    loaded = load_sweep(sweep_file)
    out = out or pathlib.Path("sweeps") / sweep_file.stem
    on_terminal = sys.stderr.isatty()

    def show(done, total, run, error):
        if error:
            click.echo(f"\n{run.log_path.name}: failed: {error}" if on_terminal else
                       f"{run.log_path.name}: failed: {error}", err=True)
        if on_terminal:
            click.echo(f"\r{done}/{total} runs", err=True, nl=False)
        elif run is not None:
            click.echo(f"{done}/{total} {run.log_path.name}", err=True)

    rows = run_sweep(loaded, out, jobs=jobs, progress=show)
    if on_terminal:
        click.echo("", err=True)
    failed = sum(1 for row in rows if row.get("error"))
    click.echo(f"{len(rows)} runs ({failed} failed); summary in {out / 'summary.csv'}", err=True)
    click.echo(str(out))


@cli.command()
@click.argument("paper", type=click.Choice(["hexapod", "titan8", "hyq"]))
@click.argument("sweep_dir", type=click.Path(file_okay=False, path_type=pathlib.Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=pathlib.Path),
              help="report directory (default reports/<paper>)")
def report(paper, sweep_dir, out):
    """Write a paper's reproduction report (Markdown + PNG) from a sweep directory (hexapod, hyq)
    or a directory of run logs (titan8).

    \b
    Example:
      legbot sweep scenarios/hexapod/sweep.yaml --out sweeps/hexapod
      legbot report hexapod sweeps/hexapod --out reports/hexapod
      legbot report titan8 logs/titan8 --out reports/titan8
      legbot report hyq sweeps/hyq --out reports/hyq
    """
    if paper == "titan8":
        from legbot.reports.titan8 import write_report
    elif paper == "hyq":
        from legbot.reports.hyq import write_report
    else:
        from legbot.reports.hexapod import write_report

    path = write_report(sweep_dir, out or pathlib.Path("reports") / paper)
    click.echo(str(path))


@cli.command(name="train-error-model")
@click.argument("sweep_dir", type=click.Path(file_okay=False, path_type=pathlib.Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=pathlib.Path),
              help="where the weights and report go (default SWEEP_DIR/learned)")
@click.option("--epochs", type=int, default=50, show_default=True, help="training epochs (the paper: 50)")
@click.option("--seed", type=int, default=0, show_default=True, help="seed of the weights and batch order")
def train_error_model(sweep_dir, out, epochs, seed):
    """Train the LSTM longitudinal-error predictor on a sweep's logs; report held-out errors.

    Holds out a split of the seeds, compares the predictor with constant baselines, and saves
    error_model.pt (a state_dict), error_model.json and report.md.

    \b
    Example:
      legbot train-error-model sweeps/hexapod
    """
    from legbot.learning.train import format_report, train_error_model as train

    out = out or sweep_dir / "learned"
    trained = train(sweep_dir, out, epochs=epochs, seed=seed)
    text = format_report(trained)
    (out / "report.md").write_text(text)
    click.echo(text)


@cli.command(name="train-foothold-classifier")
@click.option("--robot", default="hyq", show_default=True, help="robot card whose legs get a classifier")
@click.option("--out", type=click.Path(dir_okay=False, path_type=pathlib.Path),
              help="weights file (default: the shipped legbot/perception/foothold_weights.npz)")
@click.option("--patterns", "n_train", type=int, default=33, show_default=True,
              help="training patterns (the paper: 33)")
@click.option("--holdout", "n_holdout", type=int, default=11, show_default=True,
              help="further, unseen patterns for the held-out accuracy")
@click.option("--samples", type=int, default=100, show_default=True, help="noisy samples per pattern (the paper: 100)")
@click.option("--seed", type=int, default=0, show_default=True, help="seed of the patterns and the sensor noise")
def train_foothold_classifier(robot, out, n_train, n_holdout, samples, seed):
    """Train the hyq paper's per-leg foothold classifiers and print the held-out accuracy.

    Renders terrain patterns (stairs, bars, logs, stones, ...) with the robot's RGB-D camera,
    labels them per leg, fits one-vs-all logistic regressions (scikit-learn) and saves the
    weights as plain arrays (.npz) plus a .json of the accuracies beside them.

    \b
    Example:
      legbot train-foothold-classifier --patterns 33 --samples 100
    """
    from legbot.learning.foothold_train import format_report, train_foothold_classifier as train
    from legbot.perception.foothold import WEIGHTS_PATH
    from legbot.robots import load_robot

    for name, value in (("--patterns", n_train), ("--holdout", n_holdout), ("--samples", samples)):
        if value < 1:
            raise UserError(f"{name}: expected a positive number, found {value}")
    out = out or WEIGHTS_PATH
    trained = train(load_robot(robot), out, n_train=n_train, n_holdout=n_holdout, samples=samples, seed=seed)
    click.echo(format_report(trained), nl=False)


@cli.command()
def schema():
    """Print the scenario file reference (the text of docs/scenario.md).

    \b
    Example:
      legbot schema > docs/scenario.md
    """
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
        for line in exc.problems:
            click.echo(f"error: {line}", err=True)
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
