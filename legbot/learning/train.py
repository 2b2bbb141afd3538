"""`train_error_model(sweep_dir, out_dir) -> TrainReport`: fit the GRNN on a sweep's logs and
score it on held-out seeds against simple baselines.

Split rule (legbot.learning.dataset.split_by_seed): the highest ceil(holdout_fraction x n)
distinct seeds are held out; every run with a held-out seed (whatever its other sweep
overrides) is only evaluated, never trained on, and nothing is fitted on it (normalisation
constants and the constant baseline come from the training runs alone).

Training: features standardised per column and the target standardised with the training
runs' mean and standard deviation; whole runs as sequences, zero-padded at the end to the
longest run of a mini-batch (the LSTM is causal, so padding never changes earlier outputs)
and masked out of the loss; MSE loss, Adam, ``epochs`` passes over the training runs in an
order drawn from ``seed``. Deterministic for a given seed, thread count and PyTorch build.

Predictors scored on the held-out runs, all in m of longitudinal error horizon_s ahead:
"grnn" (the network), "constant" (the mean training target), "zero" (the robot is on plan)
and "hold" (the current error persists: e(tau + horizon) = e(tau)).

Files in ``out_dir``: error_model.pt (the module's state_dict only, for
torch.load(weights_only=True)) and error_model.json (model shape, feature definition,
normalisation constants, split seeds, training settings and metrics).
"""

import dataclasses
import json
import math
import pathlib
import time

import numpy as np

from legbot.errors import UserError
from legbot.learning import dataset

WEIGHTS_FILE = "error_model.pt"
SPEC_FILE = "error_model.json"
SPEC_FORMAT = "legbot-error-model/1"
METHODS = ("grnn", "constant", "zero", "hold")
METHOD_LABELS = {"grnn": "GRNN (LSTM)", "constant": "constant (mean training target)",
                 "zero": "zero error (on plan)", "hold": "hold current error"}


def _torch():
    try:
        import torch
    except ImportError:
        raise UserError("PyTorch is not installed; install legbot with the learn extra: "
                        "pip install 'legbot[learn]'") from None
    return torch


@dataclasses.dataclass(frozen=True)
class Errors:
    """Mean absolute and root-mean-square error (m) over ``n`` samples."""

    mae_m: float
    rmse_m: float
    n: int

    @classmethod
    def of(cls, predicted, measured):
        """Errors of ``predicted`` against ``measured`` (equal-length arrays, m)."""
        diff = np.asarray(predicted, dtype=float) - np.asarray(measured, dtype=float)
        if diff.size == 0:
            return cls(math.nan, math.nan, 0)
        return cls(float(np.mean(np.abs(diff))), float(np.sqrt(np.mean(diff ** 2))), int(diff.size))


@dataclasses.dataclass(frozen=True)
class RunErrors:
    """One held-out run's errors per predictor (METHODS -> Errors)."""

    log: str
    seed: int
    errors: dict


@dataclasses.dataclass(frozen=True)
class TrainReport:
    """What `train_error_model` did and how well the predictors do on the held-out runs.

    ``overall`` and ``runs[i].errors``: METHODS -> Errors on held-out samples (pooled, and per
    run). ``train_errors``: the GRNN's Errors on its own training runs. ``loss_history``:
    the training runs' masked MSE in standardised target units before training and after each
    epoch (epochs + 1 values). ``constant_m``: the constant baseline (m). ``skipped``: (log,
    reason) pairs of logs not used. ``train_time_s``: wall time of the fit (s).
    """

    out_dir: pathlib.Path
    weights_path: pathlib.Path
    spec_path: pathlib.Path
    train_seeds: tuple
    heldout_seeds: tuple
    n_train_runs: int
    n_heldout_runs: int
    n_train_samples: int
    epochs: int
    lr: float
    batch_size: int
    seed: int
    horizon_s: float
    rate_hz: float
    constant_m: float
    loss_history: tuple
    train_errors: Errors
    overall: dict
    runs: tuple
    skipped: tuple
    train_time_s: float

    def to_json(self):
        """A JSON-ready dict of the report (paths as strings)."""
        return {
            "out_dir": str(self.out_dir), "weights": str(self.weights_path), "spec": str(self.spec_path),
            "train_seeds": list(self.train_seeds), "heldout_seeds": list(self.heldout_seeds),
            "n_train_runs": self.n_train_runs, "n_heldout_runs": self.n_heldout_runs,
            "n_train_samples": self.n_train_samples, "epochs": self.epochs, "lr": self.lr,
            "batch_size": self.batch_size, "seed": self.seed, "horizon_s": self.horizon_s,
            "rate_hz": self.rate_hz, "constant_m": self.constant_m,
            "loss_history": list(self.loss_history),
            "train_errors": dataclasses.asdict(self.train_errors),
            "overall": {m: dataclasses.asdict(e) for m, e in self.overall.items()},
            "runs": [{"log": r.log, "seed": r.seed,
                      "errors": {m: dataclasses.asdict(e) for m, e in r.errors.items()}} for r in self.runs],
            "skipped": [list(s) for s in self.skipped], "train_time_s": self.train_time_s,
        }


@dataclasses.dataclass
class ErrorModel:
    """A trained GRNN with its normalisation: ``predict(features)`` gives errors in m.

    ``feature_mean``, ``feature_std``: (len(FEATURES),) m; ``target_mean``, ``target_std``: m;
    ``spec``: the error_model.json contents.
    """

    module: object
    feature_mean: np.ndarray
    feature_std: np.ndarray
    target_mean: float
    target_std: float
    spec: dict

    @property
    def horizon_s(self):
        """How far ahead (s) the model predicts."""
        return self.spec["features"]["horizon_s"]

    @property
    def rate_hz(self):
        """The sample rate (Hz) the model's sequences use."""
        return self.spec["features"]["rate_hz"]

    def predict(self, features):
        """Predicted e(tau_k + horizon_s) (K,) m for one run's (K, len(FEATURES)) features,
        the steps in time order from the run's start at ``rate_hz``."""
        torch = _torch()
        x = (np.asarray(features, dtype=np.float32) - self.feature_mean) / self.feature_std
        self.module.eval()
        with torch.no_grad():
            out = self.module(torch.from_numpy(x.astype(np.float32))[None])[0].numpy()
        return out.astype(float) * self.target_std + self.target_mean


def _normalisation(sequences):
    features = np.concatenate([s.features for s in sequences])
    targets = np.concatenate([s.target for s in sequences])
    std = features.std(axis=0)
    std = np.where(std > 1e-9, std, 1.0)
    target_std = float(targets.std())
    return (features.mean(axis=0).astype(np.float32), std.astype(np.float32), float(targets.mean()),
            target_std if target_std > 1e-9 else 1.0)


def _padded(torch, sequences, model):
    """Standardised (N, T, F) inputs, (N, T) targets and (N, T) masks, zero-padded at the end."""
    longest = max(len(s.target) for s in sequences)
    x = np.zeros((len(sequences), longest, len(dataset.FEATURES)), dtype=np.float32)
    y = np.zeros((len(sequences), longest), dtype=np.float32)
    mask = np.zeros((len(sequences), longest), dtype=np.float32)
    for i, s in enumerate(sequences):
        k = len(s.target)
        x[i, :k] = (s.features - model.feature_mean) / model.feature_std
        y[i, :k] = (s.target - model.target_mean) / model.target_std
        mask[i, :k] = 1.0
    return torch.from_numpy(x), torch.from_numpy(y), torch.from_numpy(mask)


def _masked_mse(torch, module, x, y, mask):
    return ((module(x) - y) ** 2 * mask).sum() / mask.sum()


def _fit(torch, model, sequences, epochs, lr, batch_size, seed):
    """Train ``model.module`` in place; the loss history (epochs + 1 values)."""
    x, y, mask = _padded(torch, sequences, model)
    module = model.module
    optimiser = torch.optim.Adam(module.parameters(), lr=lr)
    order_rng = torch.Generator().manual_seed(seed)

    def full_loss():
        module.eval()
        with torch.no_grad():
            return float(_masked_mse(torch, module, x, y, mask))

    history = [full_loss()]
    for _ in range(epochs):
        module.train()
        order = torch.randperm(len(sequences), generator=order_rng)
        for start in range(0, len(sequences), batch_size):
            batch = order[start:start + batch_size]
            used = int(mask[batch].sum(dim=0).nonzero().max()) + 1  # trim all-padding steps
            optimiser.zero_grad()
            loss = _masked_mse(torch, module, x[batch, :used], y[batch, :used], mask[batch, :used])
            loss.backward()
            optimiser.step()
        history.append(full_loss())
    return history


def _spec(model, report_fields, train_seeds, heldout_seeds):
    return {
        "format": SPEC_FORMAT,
        "model": {"class": "GRNN", **model.module.config()},
        "weights": WEIGHTS_FILE,
        "features": {
            "names": list(dataset.FEATURES),
            "frame": "start-heading frame: origin at the first /robot/pose, x along its yaw, y left (m)",
            "rate_hz": report_fields["rate_hz"], "horizon_s": report_fields["horizon_s"],
            "inputs": "robot x, y at tau; planned x, y at tau; planned x, y at tau + horizon_s",
            "target": "longitudinal error e(tau + horizon_s) = (X - S).u - p, m, positive ahead of plan "
                      "(legbot.learning.dataset)",
        },
        "normalisation": {"feature_mean": model.feature_mean.tolist(), "feature_std": model.feature_std.tolist(),
                          "target_mean": model.target_mean, "target_std": model.target_std},
        "split": {"rule": "highest ceil(holdout_fraction x n) distinct seeds held out",
                  "holdout_fraction": report_fields["holdout_fraction"],
                  "train_seeds": list(train_seeds), "heldout_seeds": list(heldout_seeds)},
        "training": {key: report_fields[key] for key in ("epochs", "lr", "batch_size", "seed", "threads")},
    }


def train_error_model(sweep_dir, out_dir, epochs=50, lr=1e-3, holdout_fraction=0.25, seed=0,
                      horizon_s=5.0, rate_hz=2.0, batch_size=8, threads=1):
    """Train the GRNN on the logs of ``sweep_dir`` (a sweep directory or a list of log paths),
    hold out a seed split, score it and save it into ``out_dir``; see the module docstring.

    ``epochs``, ``lr`` (Adam), ``batch_size`` (runs per step): training; ``seed``: weight
    initialisation and run order (not the split); ``horizon_s`` (s), ``rate_hz`` (Hz): the
    dataset; ``threads``: PyTorch CPU threads during the fit. UserError when the logs give
    fewer than two seeds or PyTorch is missing.
    """
    torch = _torch()
    from legbot.learning.model import GRNN

    if epochs < 1 or batch_size < 1 or lr <= 0:
        raise UserError(f"need epochs >= 1, batch_size >= 1 and lr > 0, got {epochs}, {batch_size}, {lr}")
    sequences, skipped = dataset.load_sequences(sweep_dir, rate_hz, horizon_s)
    if not sequences:
        # a reason from a UserError names its log already
        reasons = "; ".join(why if str(why).startswith(str(log)) else f"{log}: {why}" for log, why in skipped[:3])
        raise UserError(f"{sweep_dir}: no usable runs for training ({reasons or 'none listed'})")
    train_seeds, heldout_seeds = dataset.split_by_seed([s.seed for s in sequences], holdout_fraction)
    train = [s for s in sequences if s.seed in train_seeds]
    heldout = [s for s in sequences if s.seed in heldout_seeds]

    previous_threads = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        torch.manual_seed(seed)
        mean, std, target_mean, target_std = _normalisation(train)
        model = ErrorModel(GRNN(len(dataset.FEATURES)), mean, std, target_mean, target_std, spec={})
        started = time.perf_counter()
        history = _fit(torch, model, train, epochs, lr, batch_size, seed)
        train_time = time.perf_counter() - started
        train_pred = np.concatenate([model.predict(s.features) for s in train])
        runs = []
        pooled = {m: ([], []) for m in METHODS}
        for s in heldout:
            guesses = {"grnn": model.predict(s.features), "constant": np.full(len(s.target), target_mean),
                       "zero": np.zeros(len(s.target)), "hold": s.current_error}
            runs.append(RunErrors(s.log, s.seed, {m: Errors.of(guesses[m], s.target) for m in METHODS}))
            for m in METHODS:
                pooled[m][0].append(guesses[m])
                pooled[m][1].append(s.target)
    finally:
        torch.set_num_threads(previous_threads)

    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    report = TrainReport(
        out_dir=out_dir, weights_path=out_dir / WEIGHTS_FILE, spec_path=out_dir / SPEC_FILE,
        train_seeds=train_seeds, heldout_seeds=heldout_seeds, n_train_runs=len(train),
        n_heldout_runs=len(heldout), n_train_samples=int(sum(len(s.target) for s in train)),
        epochs=epochs, lr=lr, batch_size=batch_size, seed=seed, horizon_s=horizon_s, rate_hz=rate_hz,
        constant_m=target_mean, loss_history=tuple(history),
        train_errors=Errors.of(train_pred, np.concatenate([s.target for s in train])),
        overall={m: Errors.of(np.concatenate(p), np.concatenate(t)) for m, (p, t) in pooled.items()},
        runs=tuple(runs), skipped=tuple(skipped), train_time_s=train_time)
    fields = {"rate_hz": rate_hz, "horizon_s": horizon_s, "holdout_fraction": holdout_fraction,
              "epochs": epochs, "lr": lr, "batch_size": batch_size, "seed": seed, "threads": threads}
    spec = _spec(model, fields, train_seeds, heldout_seeds)
    spec["torch_version"] = torch.__version__
    spec["metrics"] = report.to_json()
    torch.save(model.module.state_dict(), report.weights_path)
    report.spec_path.write_text(json.dumps(spec, indent=1))
    return report


def load_error_model(out_dir):
    """The ErrorModel saved by `train_error_model` in ``out_dir``: the GRNN rebuilt from
    error_model.json and its state dict loaded with torch.load(weights_only=True)."""
    torch = _torch()
    from legbot.learning.model import GRNN

    out_dir = pathlib.Path(out_dir)
    spec_path = out_dir / SPEC_FILE
    if not spec_path.exists():
        raise UserError(f"{out_dir}: no {SPEC_FILE}; train a model with `legbot train-error-model` first")
    spec = json.loads(spec_path.read_text())
    if spec.get("format") != SPEC_FORMAT:
        raise UserError(f"{spec_path}: format {spec.get('format')!r}, expected {SPEC_FORMAT!r}")
    shape = spec["model"]
    module = GRNN(shape["n_inputs"], embedding=shape["embedding"], hidden=shape["hidden"])
    module.load_state_dict(torch.load(out_dir / spec["weights"], weights_only=True))
    module.eval()
    norm = spec["normalisation"]
    return ErrorModel(module, np.array(norm["feature_mean"], dtype=np.float32),
                      np.array(norm["feature_std"], dtype=np.float32), float(norm["target_mean"]),
                      float(norm["target_std"]), spec)


def _cm(value):
    return "n/a" if value is None or math.isnan(value) else f"{100.0 * value:.2f}"


def _seed_list(seeds):
    """Sorted seeds with runs of consecutive ones collapsed: (0, 1, 2, 5, 7, 8) -> '0-2, 5, 7-8'."""
    parts, seeds = [], sorted(seeds)
    i = 0
    while i < len(seeds):
        j = i
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        parts.append(str(seeds[i]) if i == j else f"{seeds[i]}-{seeds[j]}")
        i = j + 1
    return ", ".join(parts)


def format_report(report):
    """A Markdown summary of a TrainReport: held-out errors per predictor and per run (cm)."""
    r = report
    lines = [
        f"## Longitudinal-error predictor (GRNN), {r.horizon_s:g} s ahead",
        "",
        f"Trained on {r.n_train_runs} runs (seeds {_seed_list(r.train_seeds)}; "
        f"{r.n_train_samples} samples at {r.rate_hz:g} Hz), held out {r.n_heldout_runs} runs "
        f"(seeds {_seed_list(r.heldout_seeds)}); {r.epochs} epochs, Adam lr {r.lr:g}, "
        f"batch {r.batch_size} runs, seed {r.seed}; fit took {r.train_time_s:.1f} s. "
        f"Training loss (standardised MSE) {r.loss_history[0]:.3f} -> {r.loss_history[-1]:.3f}; "
        f"GRNN MAE on its training runs {_cm(r.train_errors.mae_m)} cm.",
        "",
        "| predictor | held-out MAE (cm) | held-out RMSE (cm) | samples |",
        "|---|---:|---:|---:|",
    ]
    for m in METHODS:
        e = r.overall[m]
        label = METHOD_LABELS[m] + (f", {100 * r.constant_m:+.2f} cm" if m == "constant" else "")
        lines.append(f"| {label} | {_cm(e.mae_m)} | {_cm(e.rmse_m)} | {e.n} |")
    lines += ["", "| held-out run | seed | samples | " + " | ".join(f"{m} MAE (cm)" for m in METHODS) + " |",
              "|---|---:|---:|" + "---:|" * len(METHODS)]
    for run in r.runs:
        lines.append(f"| {pathlib.Path(run.log).name} | {run.seed} | {run.errors['grnn'].n} | "
                     + " | ".join(_cm(run.errors[m].mae_m) for m in METHODS) + " |")
    if r.skipped:
        lines += ["", f"Skipped {len(r.skipped)} logs:"] + [f"- {pathlib.Path(log).name}: {why}"
                                                           for log, why in r.skipped]
    return "\n".join(lines)
