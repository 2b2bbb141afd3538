"""Robot cards: loading, broken-card messages, leg IK/FK and the URDFs themselves."""

import itertools
import shutil
import subprocess

import numpy as np
import pytest

from legbot.errors import UserError
from legbot.robots import ROBOTS, ROBOTS_DIR, UnreachableError, load_robot

from conftest import fixed_base_robot, posed_feet

CARDS = ROBOTS.names()


@pytest.fixture(scope="module")
def hexapod():
    return load_robot("hexapod")


def test_hexapod_card_matches_the_paper(hexapod):
    assert hexapod.leg_names == ("LF", "LM", "LH", "RF", "RM", "RH")
    assert hexapod.base_link == "base"
    assert hexapod.urdf_path.is_absolute() and hexapod.urdf_path.exists()
    assert hexapod.mass_kg == pytest.approx(1.5)
    for leg in hexapod.legs:
        assert leg.lengths == pytest.approx((0.05, 0.082, 0.12))
        assert leg.joints == (f"{leg.name}_coxa", f"{leg.name}_femur", f"{leg.name}_tibia")
        assert (leg.foot_link, leg.tactile_link) == (f"{leg.name}_foot", f"{leg.name}_tactile")
    feet = np.array([leg.neutral_foot_xyz for leg in hexapod.legs])
    span = feet.max(axis=0) - feet.min(axis=0)
    assert 0.25 < span[0] < 0.31 and 0.25 < span[1] < 0.31  # about 30 x 30 cm across the feet


@pytest.mark.parametrize("name", CARDS)
def test_every_card_loads_and_its_neutral_stance_is_consistent(name):
    card = load_robot(name)
    angles = card.neutral_joint_positions()
    assert len(angles) == sum(len(leg.joints) for leg in card.legs)
    for leg in card.legs:
        q = [angles[j] for j in leg.joints]
        assert leg.fk(q) == pytest.approx(leg.neutral_foot_xyz, abs=1e-9)
    assert load_robot(card.card_path) is card  # a path gives the same (cached) card


def _workspace(leg, n=7):
    """Foot points around the neutral point: +-5 cm in x and y, -3..+7 cm in z."""
    neutral = np.array(leg.neutral_foot_xyz)
    offsets = itertools.product(np.linspace(-0.05, 0.05, n), np.linspace(-0.05, 0.05, n), np.linspace(-0.03, 0.07, n))
    return [neutral + np.array(o) for o in offsets]


@pytest.mark.parametrize("name", CARDS)
def test_ik_fk_round_trip_over_the_workspace(name):
    card = load_robot(name)
    for leg in card.legs:
        solved = 0
        for target in _workspace(leg):
            try:
                q = leg.ik(target)
            except UnreachableError:
                continue
            solved += 1
            assert leg.fk(q) == pytest.approx(target, abs=1e-9)
            for angle, limit in zip(q, leg.limits):
                assert limit.lower - 1e-9 <= angle <= limit.upper + 1e-9
        assert solved > 0.9 * 7 ** 3, f"leg {leg.name} reaches only {solved} of {7 ** 3} workspace points"


def test_hexapod_feet_reach_the_papers_step_limits(hexapod):
    for leg in hexapod.legs:  # eq 15: l_max = 10 cm, h_max = 12 cm
        neutral = np.array(leg.neutral_foot_xyz)
        for offset in ([0.05, 0, 0], [-0.05, 0, 0], [0, 0, 0.12], [0.05, 0, 0.07], [-0.05, 0, 0.07], [0.015, 0, 0.1]):
            q = leg.ik(neutral + offset)
            assert leg.fk(q) == pytest.approx(neutral + offset, abs=1e-9)


@pytest.mark.parametrize("name", CARDS)
def test_fk_ik_round_trip_over_joint_space(name):
    card = load_robot(name)
    rng = np.random.default_rng(0)
    for leg in card.legs:
        for _ in range(200):
            q = np.array([rng.uniform(lim.lower, lim.upper) for lim in leg.limits])
            knee = leg.limits[2]
            low, high = max(knee.lower, 0.05), min(knee.upper, 2.0)  # knee-up branch, as the IK returns
            if low >= high:  # a knee that only bends the other way (a sagittal front leg)
                low, high = max(knee.lower, -2.0), min(knee.upper, -0.05)
            q[2] = rng.uniform(low, high)
            target = leg.fk(q)
            try:
                solved = leg.ik(target)
            except UnreachableError:
                continue
            assert leg.fk(solved) == pytest.approx(target, abs=1e-9)


def test_unreachable_targets_raise(hexapod):
    leg = hexapod.leg("LF")
    with pytest.raises(UnreachableError, match="leg LF.*reaches"):
        leg.ik(np.array(leg.hip_xyz) + [0.5, 0.5, 0.0])  # far beyond femur + tibia
    with pytest.raises(UnreachableError, match="coxa axis"):
        leg.ik(leg.hip_xyz)
    with pytest.raises(UnreachableError, match="LF_coxa.*outside its limits"):
        leg.ik(np.array(leg.hip_xyz) + [-0.1, -0.1, -0.085])  # behind the hip: coxa would turn 180 deg
    assert isinstance(UnreachableError("x"), ValueError)


def test_unknown_robot_name_suggests_the_closest():
    with pytest.raises(UserError, match="did you mean 'hexapod'"):
        load_robot("hexapd")


def _broken_card(tmp_path, old, new):
    text = (ROBOTS_DIR / "hexapod.yaml").read_text()
    assert old in text
    shutil.copy(ROBOTS_DIR / "hexapod.urdf", tmp_path / "hexapod.urdf")
    path = tmp_path / "hexapod.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old, new, field, expected", [
    ("standing_height_m: 0.095", "standing_height_m: tall", "standing_height_m", "expected a number"),
    ("neutral_foot_xyz: [0.13, 0.1266, -0.085]", "neutral_foot_xyz: [0.13, 0.1266]",
     "legs.0.neutral_foot_xyz", "expected list of 3 numbers"),
    ("femur: LF_femur", "femur: LF_femurr", "legs.0.femur", "expected a revolute joint"),
    ("femur: LF_femur", "femur: LF_tibia", "legs.0.femur", "must be a child of"),
    ("foot_link: LM_foot", "foot_link: LM_tibia", "legs.1.foot_link", "expected a link fixed"),
    ("tactile_link: LF_tactile", "tactile_link: LF_plate", "legs.0.tactile_link", "expected a link"),
    ("neutral_foot_xyz: [0.0, 0.145, -0.085]", "neutral_foot_xyz: [0.0, 0.145, -0.05]",
     "legs.1.neutral_foot_xyz", "touches the ground"),
    ("base_link: base", "base_lnk: base", "base_lnk", "unknown key"),
    ("urdf: hexapod.urdf", "urdf: missing.urdf", "missing.urdf", "cannot read the URDF"),
])
def test_broken_card_names_the_file_and_field(tmp_path, old, new, field, expected):
    path = _broken_card(tmp_path, old, new)
    with pytest.raises(UserError) as info:
        load_robot(path)
    message = str(info.value)
    assert str(path) in message or "missing.urdf" in message
    assert field in message and expected in message
    assert all("\n" not in line for line in info.value.problems)


def test_missing_card_file(tmp_path):
    with pytest.raises(UserError, match="robot card file not found"):
        load_robot(tmp_path / "nope.yaml")


@pytest.mark.parametrize("urdf", sorted(ROBOTS_DIR.glob("*.urdf")), ids=lambda p: p.name)
def test_check_urdf_passes(urdf):
    tool = shutil.which("check_urdf")
    if tool is None:
        pytest.skip("check_urdf is not installed (apt-get install liburdfdom-tools)")
    result = subprocess.run([tool, str(urdf)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_generated_hexapod_urdf_is_up_to_date():
    import importlib.util
    spec = importlib.util.spec_from_file_location("make_hexapod", ROBOTS_DIR / "make_hexapod.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.urdf() == (ROBOTS_DIR / "hexapod.urdf").read_text()


def test_fk_matches_pybullet_and_tactile_plates_face_forward(hexapod):
    p = pytest.importorskip("pybullet")
    with fixed_base_robot(hexapod.urdf_path) as robot:
        client, robot_id, links, joints = robot
        rng = np.random.default_rng(1)
        for _ in range(3):
            for leg, angles, foot in posed_feet(hexapod, robot, rng, 0.2):
                assert foot == pytest.approx(leg.fk([angles[j] for j in leg.joints]), abs=1e-6)
        for name, angle in hexapod.neutral_joint_positions().items():
            p.resetJointState(robot_id, joints[name], angle, physicsClientId=client)
        for leg in hexapod.legs:
            plate = links[leg.tactile_link]
            assert p.getCollisionShapeData(robot_id, plate, physicsClientId=client)
            low, high = (np.array(v) for v in p.getAABB(robot_id, plate, physicsClientId=client))
            origin, orientation = p.getLinkState(robot_id, plate, physicsClientId=client)[4:6]
            axis = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)[:, 2]  # the tibia's z
            from_axis = (low + high) / 2 - np.array(origin)
            out = from_axis - axis * (from_axis @ axis)  # from the tibia axis to the plate centre
            assert out / np.linalg.norm(out) @ [1, 0, 0] > 0.95  # the plate faces forward
            assert np.linalg.norm(out) > 0.01  # proud of the 8 mm tibia
            foot_low = p.getAABB(robot_id, links[leg.foot_link], physicsClientId=client)[0]
            assert low[2] > foot_low[2] + 0.005  # and stays off the ground
