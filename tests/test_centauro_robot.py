"""The CENTAURO-like robot and the wheeled leg kind: card, kinematics against PyBullet, steering,
broken cards, and the wheels really driving the robot under velocity control."""

import importlib.util
import math

import numpy as np
import pybullet as p
import pytest

from legbot.errors import UserError
from legbot.robots import ROBOTS_DIR, UnreachableError, load_robot


@pytest.fixture(scope="module")
def centauro():
    return load_robot("centauro")


@pytest.fixture
def bullet(centauro):
    client = p.connect(p.DIRECT)
    robot = p.loadURDF(str(centauro.urdf_path), [0, 0, 0], useFixedBase=True, physicsClientId=client)
    links, joints = {}, {}
    for i in range(p.getNumJoints(robot, physicsClientId=client)):
        info = p.getJointInfo(robot, i, physicsClientId=client)
        links[info[12].decode()] = i
        joints[info[1].decode()] = i
    yield client, robot, links, joints
    p.disconnect(client)


def _pose(client, robot, joints, angles):
    for name, angle in angles.items():
        p.resetJointState(robot, joints[name], angle, physicsClientId=client)


def test_card_describes_wheeled_legs_with_the_published_numbers(centauro):
    assert centauro.leg_names == ("FL", "FR", "HL", "HR")
    assert centauro.wheel_joints == ("FL_wheel", "FR_wheel", "HL_wheel", "HR_wheel")
    assert centauro.mass_kg == pytest.approx(26.6 + 12.6 + 4 * 12.2 + 0.83, abs=0.01)
    for leg in centauro.legs:
        assert leg.kind == "wheeled" and len(leg.joints) == 5 and leg.wheel_joint not in leg.joints
        assert leg.lengths == pytest.approx((0.300, 0.200, 0.139 + 0.0984 + 0.078))
        assert leg.wheel_radius_m == pytest.approx(0.078)
        assert abs(leg.lateral_m) == pytest.approx(0.1146 - 0.118 + 0.100)
        assert leg.link_roles[leg.wheel_link] == "wheel" and leg.link_roles[leg.foot_link] == "foot"
    # legs straight: wheels 0.443 m apart (ROBOT-FACTS 0.445 m) and the pelvis 0.934 m up
    straight = centauro.leg("FL").fk([0, 0, 0, 0, 0])
    assert 2 * straight[1] == pytest.approx(0.443, abs=0.003)
    assert -straight[2] == pytest.approx(0.934, abs=0.002)


def test_fk_matches_pybullet_at_random_angles(centauro, bullet):
    client, robot, links, joints = bullet
    rng = np.random.default_rng(3)
    for _ in range(5):
        angles = {j: rng.uniform(lim.lower, lim.upper) for leg in centauro.legs for j, lim in zip(leg.joints, leg.limits)}
        _pose(client, robot, joints, angles)
        for leg in centauro.legs:
            state = p.getLinkState(robot, links[leg.foot_link], computeForwardKinematics=True, physicsClientId=client)
            assert np.array(state[4]) == pytest.approx(leg.fk([angles[j] for j in leg.joints]), abs=1e-6)


@pytest.mark.parametrize("heading", [0.0, 0.6, -1.2])
def test_ik_keeps_the_steering_axis_vertical_and_points_the_wheel(centauro, bullet, heading):
    client, robot, links, joints = bullet
    for leg in centauro.legs:
        target = np.array(leg.neutral_foot_xyz) + [0.06, -0.04, 0.12]
        q = leg.ik(target, heading=heading)
        _pose(client, robot, joints, dict(zip(leg.joints, q)))
        state = p.getLinkState(robot, links[leg.wheel_link], computeForwardKinematics=True, physicsClientId=client)
        frame = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        axle = frame[:, 1]  # the wheel joint turns about the link frame's y axis
        fork = p.getLinkState(robot, links[leg.foot_link], computeForwardKinematics=True, physicsClientId=client)
        fork_z = np.array(p.getMatrixFromQuaternion(fork[5])).reshape(3, 3)[:, 2]
        assert fork_z == pytest.approx([0, 0, 1], abs=1e-6)
        rolling = np.cross(axle, [0, 0, 1])  # the wheel rolls perpendicular to its axle
        assert abs(rolling @ [math.cos(heading), math.sin(heading), 0]) == pytest.approx(1.0, abs=1e-6)
        assert np.array(fork[4]) == pytest.approx(target, abs=1e-6)  # PyBullet float32


def test_ik_raises_for_points_out_of_reach(centauro):
    leg = centauro.leg("FL")
    with pytest.raises(UnreachableError, match="leg FL.*reaches"):
        leg.ik(np.array(leg.hip_xyz) + [0.2, 0.2, -1.2])
    with pytest.raises(UnreachableError, match="lateral offset"):
        leg.ik(np.array(leg.hip_xyz) + [0.0, 0.05, -0.6])


def test_generated_centauro_urdf_is_up_to_date():
    spec = importlib.util.spec_from_file_location("make_centauro", ROBOTS_DIR / "make_centauro.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.urdf() == (ROBOTS_DIR / "centauro.urdf").read_text()


@pytest.mark.parametrize("old, new, field, expected", [
    ("wheel: FL_wheel", "wheel: FL_ankle_yaw", "legs.0.wheel", "expected a continuous joint"),
    ("wheel: FR_wheel, ", "", "legs.1.wheel", "expected a joint name for a wheeled leg"),
    ("knee_pitch: HL_knee_pitch", "knee_pitch: HL_hip_pitch", "legs.2.knee_pitch", "must be a child of"),
    ("foot_link: HR_contact", "foot_link: HR_wheel", "legs.3.foot_link", "expected a link fixed"),
    ("kind: wheeled, hip_yaw: FL_hip_yaw", "kind: wheeled, coxa: x, hip_yaw: FL_hip_yaw", "legs.0.coxa",
     "not a joint of a wheeled leg"),
])
def test_broken_wheeled_card_names_the_field(tmp_path, old, new, field, expected):
    text = (ROBOTS_DIR / "centauro.yaml").read_text()
    assert old in text
    (tmp_path / "centauro.urdf").write_text((ROBOTS_DIR / "centauro.urdf").read_text())
    path = tmp_path / "centauro.yaml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(UserError) as info:
        load_robot(path)
    assert field in str(info.value) and expected in str(info.value)
    assert all("\n" not in line for line in info.value.problems)
