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


def test_quad_tof_head_faces_forward_at_plus_minus_20_and_60_deg(card):
    import pybullet as p
    scenario = build_scenario({"name": "mounts", "duration_s": 0.1, "robot": {"name": "aquro"},
                               "goal": {"position": [1.0, 0.0]}, "controller": {"name": "walk"},
                               "sensors": [{"name": "pose", "type": "body_pose"}]})
    world = build_world(scenario, card)
    try:
        yaws = {}
        for link in ("tof_outer_left", "tof_inner_left", "tof_inner_right", "tof_outer_right"):
            position, orientation = world.link_pose(f"{link}_mount")
            forward = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)[:, 0]
            yaws[link] = math.degrees(math.atan2(forward[1], forward[0]))
            assert forward[2] < -0.2 and position[0] > 0.3, link  # pitched down at the head
        # yawed +-60 / +-20 deg on the head pitched down: the ground-plane heading is atan(tan(yaw) / cos pitch)
        pitch = math.radians(runpy.run_path(str(ROOT / "robots" / "make_aquro.py"))["HEAD_PITCH_DEG"])
        expected = [math.degrees(math.atan(math.tan(math.radians(y)) / math.cos(pitch))) for y in (60, 20, -20, -60)]
        assert list(yaws.values()) == pytest.approx(expected, abs=0.5)
    finally:
        p.disconnect(world.client)
