"""The `legbot train-error-model` and `legbot train-foothold-classifier` commands: the two learned
models of the reproductions, fitted from logs or rendered patterns, their options checked first."""

import pathlib

import click

from legbot.cli_paths import NonEmptyPath, check_output_files, check_writable_dir
from legbot.errors import UserError

MAX_FOOTHOLD_RENDERINGS = 200_000  # heightmaps train-foothold-classifier renders and keeps; the paper's 7,700


def _check_positive(option, value):
    """A UserError naming ``option`` unless ``value`` >= 1."""
    if value < 1:
        raise UserError(f"{option}: expected a positive number, found {value}")


def _check_seed(seed):
    """A UserError unless --seed ``seed`` is an integer 0 <= seed < 2**64, as a scenario's seed."""
    if not 0 <= seed < 2**64:
        raise UserError(f"--seed: expected an integer from 0 to 2**64 - 1, found {seed}")


@click.command(name="train-error-model")
@click.argument("sweep_dir", type=NonEmptyPath(file_okay=False, path_type=pathlib.Path))
@click.option("--out", type=NonEmptyPath(file_okay=False, path_type=pathlib.Path),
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
    from legbot.learning.train import SPEC_FILE, WEIGHTS_FILE, format_report, train_error_model as train

    _check_positive("--epochs", epochs)
    _check_seed(seed)
    out = out or sweep_dir / "learned"
    check_writable_dir(out, f"--out {out}")
    check_output_files([out / WEIGHTS_FILE, out / SPEC_FILE, out / "report.md"], f"--out {out}")
    trained = train(sweep_dir, out, epochs=epochs, seed=seed)
    text = format_report(trained)
    (out / "report.md").write_text(text)
    click.echo(text)


@click.command(name="train-foothold-classifier")
@click.option("--robot", default="hyq", show_default=True, help="robot card whose legs get a classifier")
@click.option("--out", type=NonEmptyPath(dir_okay=False, path_type=pathlib.Path),
              help="weights file (default: the shipped legbot/perception/foothold_weights.npz)")
@click.option("--patterns", "n_train", type=int, default=33, show_default=True,
              help="training patterns (the paper: 33)")
@click.option("--holdout", "n_holdout", type=int, default=11, show_default=True,
              help="new patterns for a harder held-out check (besides a new instance of every training pattern)")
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
        _check_positive(name, value)
    _check_seed(seed)
    renderings = (2 * n_train + n_holdout) * samples
    if renderings > MAX_FOOTHOLD_RENDERINGS:
        raise UserError(f"--patterns {n_train}, --holdout {n_holdout}, --samples {samples}: {renderings:,} heightmaps "
                        f"to render ((2 x patterns + holdout) x samples), each kept in memory; expected at most "
                        f"{MAX_FOOTHOLD_RENDERINGS:,} (the paper: 7,700)")
    if out is not None and out.suffix != ".npz":
        raise UserError(f"--out {out}: expected a file name ending in .npz (numpy adds .npz to any other, and the "
                        f"accuracies are written beside it as {out.with_suffix('.json').name})")
    out = out or WEIGHTS_PATH
    check_writable_dir(out.parent, f"--out {out}")
    check_output_files([out, out.with_suffix(".json")], f"--out {out}")
    trained = train(load_robot(robot), out, n_train=n_train, n_holdout=n_holdout, samples=samples, seed=seed)
    click.echo(format_report(trained), nl=False)
