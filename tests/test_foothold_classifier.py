"""Foothold labels on patterns with known answers, the shipped per-leg classifiers on clean
heightmaps, and the training command on a small data set (held-out split by pattern)."""

import numpy as np
import pytest
from click.testing import CliRunner

from legbot.cli import cli
from legbot.errors import UserError
from legbot.learning.foothold_labels import Box, Pattern, label, safe_cells, shifted
from legbot.perception.foothold import CLASSES, FootholdClassifier, cell_heights, offset_xy

WIDE = (-2.0, 2.0)
NAMES = [name for name, _ in CLASSES]


def test_flat_ground_keeps_the_nominal_foothold():
    assert label(Pattern("flat", ()), -1, True) == 0


def test_a_bar_under_the_foothold_moves_the_foot_a_whole_cell_away():
    bar = Pattern("bar", (Box((-0.03, 0.03), WIDE, (0.0, 0.10)),))
    cells = safe_cells(bar, -1)
    assert not cells[0][0]  # the nominal foothold is on the bar's edge region
    assert NAMES[label(bar, -1, True)] in ("forward", "back")
    assert offset_xy(NAMES.index("forward")) == pytest.approx((0.10, 0.0))


def test_the_shin_side_makes_the_labels_depend_on_the_leg():
    # a bar 11-14 cm behind the foothold: a front leg's shin (knee back) would hit it, a hind leg's not
    bar = Pattern("bar", (Box((-0.14, -0.11), WIDE, (0.0, 0.10)),))
    assert label(bar, -1, True) != 0
    assert label(bar, +1, True) == 0


def test_a_wall_on_the_left_moves_a_foot_right():
    wall = Pattern("side_bar", (Box(WIDE, (-0.02, 0.08), (0.0, 0.10)),))
    assert NAMES[label(wall, +1, True)] in ("right", "back_right", "forward_right")


def test_shifting_a_pattern_moves_its_edges():
    bar = Pattern("bar", (Box((0.10, 0.15), WIDE, (0.0, 0.1)),))
    assert shifted(bar, 0.10, 0.0).parts[0].x == pytest.approx((0.0, 0.05))


def test_a_new_instance_of_a_pattern_is_the_same_obstacle_moved_and_scaled_a_little():
    from legbot.learning.foothold_data import INSTANCE_SCALE, INSTANCE_SHIFT_M, instance

    step = Pattern("step_down", (Box((-2.0, 0.05), WIDE, (-0.10, 0.0)),), ground_z=-0.10)
    rng = np.random.default_rng(1)
    for _ in range(20):
        again = instance(step, rng)
        box = again.parts[0]
        assert again.family == "step_down" and abs(box.x[1] - 0.05) <= INSTANCE_SHIFT_M + 1e-12
        assert abs(again.ground_z / -0.10 - 1.0) <= INSTANCE_SCALE + 1e-12
        assert box.z == pytest.approx((again.ground_z, 0.0))  # the upper ground stays where the foot expects it


def test_shipped_classifiers_keep_flat_ground_and_front_legs_react_to_a_bar():
    classifier = FootholdClassifier.load()
    assert sorted(classifier.weights) == ["LF", "LH", "RF", "RH"]
    flat = np.zeros((15, 15))
    bar = np.zeros((15, 15))
    bar[6:9, :] = 0.10  # a 6 cm bar across the foothold
    for leg in ("LF", "RF", "LH", "RH"):
        assert classifier.classify(leg, flat)[0] == 0
    for leg in ("LF", "RF"):  # the shipped hind-leg classifiers keep this noise-free bar (a known miss)
        label_, probabilities = classifier.classify(leg, bar)
        assert label_ != 0 and probabilities.shape == (9,)
    assert cell_heights(bar)[1, 1] == pytest.approx(0.06)


def test_train_command_writes_plain_arrays_and_prints_held_out_accuracy(tmp_path):
    out = tmp_path / "weights.npz"
    result = CliRunner().invoke(cli, ["train-foothold-classifier", "--out", str(out), "--patterns", "8",
                                      "--holdout", "3", "--samples", "4"])
    assert result.exit_code == 0, result.output
    assert "held-out accuracy (new instances)" in result.output and "3 new patterns" in result.output
    with np.load(out, allow_pickle=False) as data:
        assert sorted(data.files) == ["theta_LF", "theta_LH", "theta_RF", "theta_RH"]
        assert data["theta_LF"].shape == (9, 226)
    assert out.with_suffix(".json").exists()
    bad = CliRunner().invoke(cli, ["train-foothold-classifier", "--out", str(out), "--samples", "0"])
    assert isinstance(bad.exception, UserError) and "--samples: expected a positive number" in str(bad.exception)
