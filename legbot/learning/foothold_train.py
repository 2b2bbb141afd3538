"""Train the per-leg foothold classifiers (hyq paper, sec. V-B) and score them on unseen pattern instances.

Training set: ``n_train`` patterns (the paper: 33) x ``samples`` heightmaps (the paper: 100),
replicated and labelled independently for each leg of the robot (legbot.learning.foothold_labels:
the leg's shin side and body side change its labels), each sample at its own heightmap centre
(up to 3 cm off the pattern's foothold). The paper labels "according to the pattern it belongs
to" (sec. V-A), one label per pattern; tried here, that scored 0.85 on new instances but 0.60
on new patterns (0.71 with per-sample labels), so the samples keep their own labels.
Held out, split by pattern instance, never by sample: a new instance of every training pattern
(legbot.learning.foothold_data.instance: rebuilt up to 2 cm off and 10 % higher or lower, new
camera approaches, new noise), each sample labelled at its own centre; and, as a harder check,
``n_holdout`` new patterns of new sizes and places (``new_pattern_accuracy``).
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

from legbot.learning.foothold_data import instance, patterns, sample_heightmaps
from legbot.learning.foothold_labels import label, shifted
from legbot.perception.foothold import CLASSES, features, save_weights

LAMBDA = 0.001  # eq. 2
ABSENT_BIAS = -30.0


@dataclasses.dataclass
class FootholdTrainReport:
    """What training measured: per-leg accuracy on held-out instances, on new patterns and on
    the training set, held-out class counts, sizes."""

    holdout_accuracy: dict
    new_pattern_accuracy: dict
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

    @property
    def mean_new_pattern_accuracy(self):
        """Accuracy on new patterns averaged over the legs."""
        return float(np.mean(list(self.new_pattern_accuracy.values())))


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
    """Heightmap features of ``samples`` renderings of every pattern, and (pattern, heightmap
    centre) of each."""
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


def _accuracy(x, y, theta):
    return float(np.mean(np.argmax(x @ theta.T, axis=1) == y))  # eq. 4


def train_foothold_classifier(robot, out_path, n_train=33, n_holdout=11, samples=100, seed=0):
    """Generate the data, fit Theta for every leg of ``robot`` (a RobotCard), save them to
    ``out_path`` (.npz, plus the report as .json beside it) and return a FootholdTrainReport."""
    rng = np.random.default_rng(seed)
    all_patterns = patterns(n_train + n_holdout, rng)
    train_patterns, new_patterns = all_patterns[:n_train], all_patterns[n_train:]
    x_train, train_placed = _dataset(train_patterns, samples, rng)
    x_hold, hold_placed = _dataset([instance(pattern, rng) for pattern in train_patterns], samples, rng)
    x_new, new_placed = _dataset(new_patterns, samples, rng)
    weights, held, new, trained, counts = {}, {}, {}, {}, {}
    for name, (shin, left) in leg_sides(robot).items():
        y_train, y_hold = _labels(train_placed, shin, left), _labels(hold_placed, shin, left)
        weights[name] = _fit(x_train, y_train)
        trained[name] = _accuracy(x_train, y_train, weights[name])
        held[name] = _accuracy(x_hold, y_hold, weights[name])
        new[name] = _accuracy(x_new, _labels(new_placed, shin, left), weights[name])
        counts[name] = {CLASSES[c][0]: int(n) for c, n in zip(*np.unique(y_hold, return_counts=True))}
    save_weights(out_path, weights)
    report = FootholdTrainReport(holdout_accuracy=held, new_pattern_accuracy=new, train_accuracy=trained,
                                 holdout_labels=counts, n_train_patterns=n_train, n_holdout_patterns=n_holdout,
                                 samples=samples, families=sorted({pt.family for pt in all_patterns}))
    pathlib.Path(out_path).with_suffix(".json").write_text(json.dumps(dataclasses.asdict(report), indent=1) + "\n")
    return report


def format_report(report):
    """The training report as text (Markdown)."""
    lines = ["# Foothold classifier (hyq paper sec. V)", "",
             f"{report.n_train_patterns} training patterns x {report.samples} samples, each labelled at its own centre; "
             f"held out: a new instance of every training pattern x {report.samples} samples, and "
             f"{report.n_holdout_patterns} new patterns x {report.samples} samples "
             f"(families: {', '.join(report.families)}).", "",
             "| leg | held-out accuracy (new instances) | new patterns | training accuracy | held-out labels |",
             "|---|---|---|---|---|"]
    for leg, accuracy in report.holdout_accuracy.items():
        labels = ", ".join(f"{k} {v}" for k, v in report.holdout_labels[leg].items())
        lines.append(f"| {leg} | {accuracy:.3f} | {report.new_pattern_accuracy[leg]:.3f} | "
                     f"{report.train_accuracy[leg]:.3f} | {labels} |")
    lines += ["", f"Mean held-out accuracy: {report.mean_holdout_accuracy:.3f} on new instances of the patterns "
                  f"(paper: about 0.90), {report.mean_new_pattern_accuracy:.3f} on new patterns"]
    if not math.isfinite(report.mean_holdout_accuracy):
        lines.append("(no held-out samples)")
    return "\n".join(lines) + "\n"
