"""The trunk velocity profile (hyq paper, Fig. 10) of trajectories with known answers."""

import numpy as np

from legbot.analysis.velocity_profile import MAX_BINS, velocity_profile


def test_a_steady_walk_has_its_speed_in_every_bin():
    t = np.arange(0.0, 10.0, 0.01)
    xy = np.stack([0.25 * t, np.zeros_like(t)], axis=1)
    profile = velocity_profile(t, xy, 0.0)
    assert len(profile["distance_m"]) == 25 and profile["distance_m"][0] == 0.05
    assert all(abs(v - 0.25) < 1e-6 for v in profile["velocity_mps"][3:])


def test_poses_of_a_simulation_that_blew_up_are_left_out():
    t = np.arange(0.0, 10.0, 0.01)
    xy = np.stack([0.25 * t, np.zeros_like(t)], axis=1)
    xy[500:] = np.nan
    profile = velocity_profile(t, xy, 0.0)
    assert profile["distance_m"][-1] < 1.3 and np.isfinite(profile["min_velocity_mps"])
    assert velocity_profile(t, np.full_like(xy, np.nan), 0.0)["distance_m"] == []


def test_a_robot_flung_far_away_gives_a_bounded_profile():
    t = np.arange(0.0, 1.0, 0.01)
    xy = np.stack([np.where(t < 0.5, 0.1 * t, 1e300), np.zeros_like(t)], axis=1)
    profile = velocity_profile(t, xy, 0.0)
    assert len(profile["distance_m"]) <= MAX_BINS
