"""The AQuRo cat-like quadruped: generated URDF and card agree with the paper's numbers
(7 kg, femur 145 mm, tibia to paw 172 mm), paws carry force and hook sensors, and the quad-ToF
head's four sensors are yawed +-20 and +-60 deg."""

import math
import runpy
import shutil
import subprocess

import numpy as np
import pytest

from legbot.robots import load_robot
from legbot.scenario import build_scenario
from legbot.sim.build import build_world

from conftest import ROOT


@pytest.fixture(scope="module")
def card():
    return load_robot("aquro")


def test_urdf_and_card_are_generated_by_the_script():
    script = runpy.run_path(str(ROOT / "robots" / "make_aquro.py"))
    assert script["urdf"]() == (ROOT / "robots" / "aquro.urdf").read_text()
    assert script["card"]() == (ROOT / "robots" / "aquro.yaml").read_text()
    if shutil.which("check_urdf"):
        done = subprocess.run(["check_urdf", str(ROOT / "robots" / "aquro.urdf")], capture_output=True, text=True)
        assert done.returncode == 0, done.stdout + done.stderr


def test_card_has_the_papers_leg_and_mass(card):
    assert card.mass_kg == pytest.approx(7.0, abs=0.05)
    assert card.leg_names == ("LF", "RF", "LH", "RH")
    for leg in card.legs:
        assert leg.kind == "sagittal" and leg.lengths == pytest.approx((0.145, 0.172))
        knee = leg.ik(leg.neutral_foot_xyz)[2]
        assert (knee < 0) == (leg.name[1] == "F")  # elbows point back, hind knees forward
        assert leg.tactile_link == f"{leg.name}_tactile"
        for dx, dz in ((0.07, 0.0), (-0.07, 0.0), (0.05, 0.05), (0.0, 0.06)):  # a CPG stride and lift
            target = np.array(leg.neutral_foot_xyz) + [dx, 0, dz]
            assert leg.fk(leg.ik(target)) == pytest.approx(target, abs=1e-9)
    feet = np.array([leg.neutral_foot_xyz for leg in card.legs])
    assert feet[:, 1].max() - feet[:, 1].min() == pytest.approx(0.25, abs=0.01)  # 25 cm wide


def _mount_poses(card):
    """World (position, 3 x 3 rotation) of the four ToF mounts of the robot standing at the origin."""
    import pybullet as p
    scenario = build_scenario({"name": "mounts", "duration_s": 0.1, "robot": {"name": "aquro"},
                               "goal": {"position": [1.0, 0.0]}, "controller": {"name": "walk"},
                               "sensors": [{"name": "pose", "type": "body_pose"}]})
    world = build_world(scenario, card)
    try:
        poses = {}
        for link in ("tof_outer_left", "tof_inner_left", "tof_inner_right", "tof_outer_right"):
            position, orientation = world.link_pose(f"{link}_mount")
            poses[link] = (np.array(position), np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3))
        return poses
    finally:
        p.disconnect(world.client)


def test_quad_tof_head_faces_forward_at_plus_minus_20_and_60_deg(card):
    generator = runpy.run_path(str(ROOT / "robots" / "make_aquro.py"))
    head = math.radians(generator["HEAD_PITCH_DEG"])
    for link, (position, rotation) in _mount_poses(card).items():
        yaw_deg, _, tilt_deg = generator["TOF"][link]
        forward = rotation[:, 0]
        assert forward[2] < -0.2 and position[0] > 0.3, link  # pitched down at the head
        # a board yawed on the head pitched down, then tilted about its own y: its ground-plane heading
        yaw, tilt = math.radians(yaw_deg), math.radians(tilt_deg)
        expected = math.atan2(math.cos(tilt) * math.sin(yaw),
                              math.cos(head) * math.cos(tilt) * math.cos(yaw) - math.sin(head) * math.sin(tilt))
        assert math.degrees(math.atan2(forward[1], forward[0])) == pytest.approx(math.degrees(expected), abs=0.5)


@pytest.mark.parametrize("stride", [0.08, 0.16, 0.24])
def test_the_inner_tof_pair_sees_the_fore_paws_landing_points(card, stride):
    """The sudden obstacle is dropped on a fore paw's predicted foothold (paper Fig. 13B): a 3 cm
    block there (neutral paw point + half a stride) lies inside the ground footprint of the inner
    sensor on its side, with 3 cm to spare ahead and behind."""
    from legbot.sensors.rays import grid_directions
    rays = grid_directions(56, 43, math.radians(62), math.radians(45)).reshape(-1, 3)
    poses = _mount_poses(card)
    base = np.array([0.0, 0.0, card.standing_height_m])
    for leg, sensor in (("LF", "tof_inner_left"), ("RF", "tof_inner_right")):
        position, rotation = poses[sensor]
        world = rays @ rotation.T
        ground = position + world * (-position[2] / world[:, 2])[:, None]  # every ray points down
        aim = base + np.array(card.leg(leg).neutral_foot_xyz) + [stride / 2, 0, 0]
        lane = ground[np.abs(ground[:, 1] - aim[1]) < 0.015]
        assert lane[:, 0].min() < aim[0] - 0.045 and lane[:, 0].max() > aim[0] + 0.045, (leg, lane[:, 0].min())
