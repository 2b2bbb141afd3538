"""Train the per-leg foothold classifiers (hyq paper, sec. V-B) and score them on unseen patterns.

Training set: ``n_train`` patterns (the paper: 33) x ``samples`` heightmaps (the paper: 100),
replicated and labelled independently for each leg of the robot (legbot.learning.foothold_labels:
the leg's shin side and body side change its labels), each sample at its own heightmap centre. Held out: ``n_holdout`` further patterns
drawn after them, never trained on: the accuracy is split by pattern instance, not by sample.
Model: one binary logistic regression per class (one-vs-all, scikit-learn) minimising eq. 2,
(1/k) sum of the log losses + lambda sum theta_j^2 with lambda = 0.001 and the bias not
penalised (lbfgs leaves the intercept alone); scikit-learn's C (which multiplies the summed loss against 0.5 ||theta||^2) is
then 1 / (2 lambda k). Classes absent from a leg's training labels get a bias of -30 (never
predicted). Saved: Theta_leg as plain arrays in a .npz (legbot.perception.foothold).
"""

import dataclasses
import json
import math
import pathlib

import numpy as np

from legbot.learning.foothold_data import patterns, sample_heightmaps
from legbot.learning.foothold_labels import label, shifted
from legbot.perception.foothold import CLASSES, features, save_weights

LAMBDA = 0.001  # eq. 2
ABSENT_BIAS = -30.0


@dataclasses.dataclass
class FootholdTrainReport:
    """What training measured: per-leg held-out and training accuracy, class counts, sizes."""

    holdout_accuracy: dict
    train_accuracy: dict
    holdout_labels: dict
    n_train_patterns: int
    n_holdout_patterns: int
    samples: int
    families: list

    @property
    def mean_holdout_accuracy(self):
        """Held-out accuracy averaged over the legs."""
        return float(np.mean(list(self.holdout_accuracy.values())))


def leg_sides(robot):
    """leg name -> (shin direction +1/-1/0 along x, left side?) from the robot card."""
    sides = {}
    for leg in robot.legs:
        q = leg.ik(leg.neutral_foot_xyz)
        knee = getattr(leg, "knee_xyz", None)
        shin = 0 if knee is None else int(np.sign(knee(q)[0] - leg.fk(q)[0]))
        sides[leg.name] = (shin, leg.hip_xyz[1] > 0)
    return sides


def _dataset(pattern_list, samples, rng):
    """Heightmap features and, per leg side, a labelling function of every sample."""
    blocks = [sample_heightmaps(pattern, samples, rng) for pattern in pattern_list]
    x = np.array([features(hm) for maps, _ in blocks for hm in maps])
    placed = [(pattern, centre) for pattern, (_, centres) in zip(pattern_list, blocks) for centre in centres]
    return x, placed


def _fit(x, y):
    """Theta (classes x features): one binary logistic regression per class (eqs. 1-3)."""
    from sklearn.linear_model import LogisticRegression

    theta = np.zeros((len(CLASSES), x.shape[1]))
    k = len(x)
    for c in range(len(CLASSES)):
        target = (y == c).astype(int)
        if target.min() == target.max():
            theta[c, 0] = ABSENT_BIAS if target.max() == 0 else -ABSENT_BIAS
            continue
        # lbfgs leaves the intercept (theta_0, the bias) unpenalised, as eq. 2 sums from j = 1
        model = LogisticRegression(C=1.0 / (2.0 * LAMBDA * k), max_iter=5000)
        model.fit(x[:, 1:], target)
        theta[c] = np.concatenate([model.intercept_, model.coef_[0]])
    return theta


def _labels(placed, shin, left):
    """Each sample's class, labelled at its own (jittered) heightmap centre."""
    return np.array([label(shifted(pattern, *centre), shin, left) for pattern, centre in placed])


def train_foothold_classifier(robot, out_path, n_train=33, n_holdout=11, samples=100, seed=0):
    """Generate the data, fit Theta for every leg of ``robot`` (a RobotCard), save them to
    ``out_path`` (.npz, plus the report as .json beside it) and return a FootholdTrainReport."""
    rng = np.random.default_rng(seed)
    all_patterns = patterns(n_train + n_holdout, rng)
    train_patterns, holdout_patterns = all_patterns[:n_train], all_patterns[n_train:]
    x_train, train_placed = _dataset(train_patterns, samples, rng)
    x_hold, hold_placed = _dataset(holdout_patterns, samples, rng)
    weights, held, trained, counts = {}, {}, {}, {}
    for name, (shin, left) in leg_sides(robot).items():
        y_train, y_hold = _labels(train_placed, shin, left), _labels(hold_placed, shin, left)
        weights[name] = _fit(x_train, y_train)
        trained[name] = float(np.mean(np.argmax(x_train @ weights[name].T, axis=1) == y_train))  # eq. 4
        held[name] = float(np.mean(np.argmax(x_hold @ weights[name].T, axis=1) == y_hold))
        counts[name] = {CLASSES[c][0]: int(n) for c, n in zip(*np.unique(y_hold, return_counts=True))}
    save_weights(out_path, weights)
    report = FootholdTrainReport(holdout_accuracy=held, train_accuracy=trained, holdout_labels=counts,
                                 n_train_patterns=n_train, n_holdout_patterns=n_holdout, samples=samples,
                                 families=sorted({pt.family for pt in all_patterns}))
    pathlib.Path(out_path).with_suffix(".json").write_text(json.dumps(dataclasses.asdict(report), indent=1) + "\n")
    return report


def format_report(report):
    """The training report as text (Markdown)."""
    lines = [f"# Foothold classifier (hyq paper sec. V)", "",
             f"{report.n_train_patterns} training patterns x {report.samples} samples; held out: "
             f"{report.n_holdout_patterns} unseen patterns x {report.samples} samples "
             f"(families: {', '.join(report.families)}).", "",
             "| leg | held-out accuracy | training accuracy | held-out labels |", "|---|---|---|---|"]
    for leg, accuracy in report.holdout_accuracy.items():
        labels = ", ".join(f"{k} {v}" for k, v in report.holdout_labels[leg].items())
        lines.append(f"| {leg} | {accuracy:.3f} | {report.train_accuracy[leg]:.3f} | {labels} |")
    lines += ["", f"Mean held-out accuracy: {report.mean_holdout_accuracy:.3f} (paper: about 0.90)"]
    if not math.isfinite(report.mean_holdout_accuracy):
        lines.append("(no held-out samples)")
    return "\n".join(lines) + "\n"
