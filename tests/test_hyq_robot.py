"""The HyQ robot: generated URDF up to date, published numbers, sagittal legs, shin links."""

import importlib.util

import numpy as np
import pybullet as p
import pytest

from legbot.robots import ROBOTS_DIR, load_robot

from conftest import fixed_base_robot, posed_feet


@pytest.fixture(scope="module")
def hyq():
    return load_robot("hyq")


def _generator():
    spec = importlib.util.spec_from_file_location("make_hyq", ROBOTS_DIR / "make_hyq.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_generated_urdf_is_up_to_date():
    assert _generator().urdf() == (ROBOTS_DIR / "hyq.urdf").read_text()


def test_card_has_hyqs_published_numbers(hyq):
    assert hyq.leg_names == ("LF", "RF", "LH", "RH")
    assert 80.0 < hyq.mass_kg < 90.0  # 84.8 kg of the description plus the camera head
    assert hyq.standing_height_m == pytest.approx(_generator().standing_height(), abs=1e-4)
    for leg in hyq.legs:
        assert leg.kind == "sagittal"
        assert leg.lengths == pytest.approx((0.35, 0.346))
        assert leg.hfe_offset == pytest.approx((0, 0, -0.08))
        assert abs(leg.hip_xyz[0]) == pytest.approx(0.3735) and abs(leg.hip_xyz[1]) == pytest.approx(0.207)
        assert all(limit.effort == 150.0 and limit.velocity == 12.0 for limit in leg.limits)
        assert sorted(leg.link_roles.values()) == ["foot", "hip", "shin", "thigh"]


def test_knees_point_as_hyqs_and_home_pose_is_the_manuals(hyq):
    angles = hyq.neutral_joint_positions()
    for leg in hyq.legs:
        haa, hfe, kfe = (angles[j] for j in leg.joints)
        assert abs(haa) == pytest.approx(0.2, abs=1e-3) and np.sign(haa) == np.sign(leg.hip_xyz[1])
        front = leg.hip_xyz[0] > 0
        assert kfe == pytest.approx(-1.5 if front else 1.5, abs=1e-3)  # front knees back, hind forwards
        assert hfe == pytest.approx(0.75 if front else -0.75, abs=1e-3)


def test_fk_matches_pybullet_and_the_shin_is_its_own_collision_link(hyq):
    with fixed_base_robot(hyq.urdf_path) as robot:
        client, robot_id, links, _ = robot
        for leg, angles, foot in posed_feet(hyq, robot, np.random.default_rng(2), 0.2):
            assert foot == pytest.approx(leg.fk([angles[j] for j in leg.joints]), abs=1e-6)
            shin = next(name for name, role in leg.link_roles.items() if role == "shin")
            knee = p.getLinkState(robot_id, links[shin], computeForwardKinematics=True, physicsClientId=client)[4]
            assert np.array(knee) == pytest.approx(leg.knee_xyz([angles[j] for j in leg.joints]), abs=1e-6)
            assert p.getCollisionShapeData(robot_id, links[shin], physicsClientId=client)
            assert p.getCollisionShapeData(robot_id, links[leg.foot_link], physicsClientId=client)
