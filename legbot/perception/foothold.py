"""Foothold corrections from a 15 x 15 heightmap (hyq paper, secs. V and VI-D).

The heightmap (legbot.perception.heightmap; z in m relative to the expected ground at
touch-down) is cut into a 3 x 3 decision grid of 5 x 5-pixel cells (10 cm). Class 0 keeps the
nominal foothold (the centre cell); classes 1-8 move it to a neighbouring cell, counter-clockwise
from forward. A one-vs-all logistic regression per leg scores the classes (eq. 1) and the best
one wins (eq. 4). Frames: the horizontal frame, x forward, y left.
"""

import dataclasses
import pathlib

import numpy as np

CELL_PX = 5  # pixels per decision-grid cell side (15 / 3)
CELL_M = 0.10  # m: 5 pixels of 2 cm
# class -> (name, (dx, dy) in decision-grid cells); Fig. 3: null plus the eight directions
CLASSES = (("null", (0, 0)), ("forward", (1, 0)), ("forward_left", (1, 1)), ("left", (0, 1)),
           ("back_left", (-1, 1)), ("back", (-1, 0)), ("back_right", (-1, -1)), ("right", (0, -1)),
           ("forward_right", (1, -1)))
FEATURE_SCALE = 100.0  # m -> cm
WEIGHTS_PATH = pathlib.Path(__file__).resolve().parent / "foothold_weights.npz"


def offset_xy(label):
    """The foothold correction (dx, dy) in m of class ``label``."""
    dx, dy = CLASSES[label][1]
    return dx * CELL_M, dy * CELL_M


def cell_heights(hm):
    """(3, 3) mean height (m) of each decision-grid cell; [1 + dx, 1 + dy] is class (dx, dy)'s cell."""
    return hm.reshape(3, CELL_PX, 3, CELL_PX).mean(axis=(1, 3))


def landing_height(hm, dx, dy, half_px=1):
    """Median height (m) of the (2 half_px + 1)^2 pixels at the centre of class (dx, dy)'s cell:
    where the foot lands (a 6 cm square: the 2 cm foot and its tracking error)."""
    row, col = (1 + dx) * CELL_PX + CELL_PX // 2, (1 + dy) * CELL_PX + CELL_PX // 2
    return float(np.median(hm[row - half_px:row + half_px + 1, col - half_px:col + half_px + 1]))


def features(hm):
    """x = [1, x_1 .. x_n] (sec. V): the bias term and the heightmap pixels row by row, in cm
    (the paper gives no unit; in cm the weights of eq. 2 with lambda = 0.001 fit the patterns)."""
    return np.concatenate([[1.0], np.asarray(hm, dtype=float).ravel() * FEATURE_SCALE])


def sigmoid(z):
    """The logistic function of eq. 1."""
    return 1.0 / (1.0 + np.exp(-np.clip(z, -60.0, 60.0)))


@dataclasses.dataclass(frozen=True)
class FootholdClassifier:
    """Per-leg weight matrices Theta_leg (m classes x (n + 1)), from a .npz of plain arrays."""

    weights: dict

    @classmethod
    def load(cls, path=WEIGHTS_PATH):
        """Read the arrays ``theta_<leg>`` of ``path`` (no pickle)."""
        with np.load(path, allow_pickle=False) as data:
            return cls({key[len("theta_"):]: np.array(data[key]) for key in data.files if key.startswith("theta_")})

    def probabilities(self, leg, hm):
        """h_Theta_leg(x): each class's one-vs-all score in (0, 1) (eq. 1)."""
        return sigmoid(self.weights[leg] @ features(hm))

    def classify(self, leg, hm):
        """(class, probabilities): the class of the largest score (eq. 4)."""
        h = self.probabilities(leg, hm)
        return int(np.argmax(h)), h


def save_weights(path, weights):
    """Write leg -> Theta_leg as plain float64 arrays ``theta_<leg>`` in a .npz."""
    np.savez(path, **{f"theta_{leg}": np.asarray(theta, dtype=float) for leg, theta in weights.items()})
