"""Leg kinds beyond coxa/femur/tibia: the sagittal leg's card checks and its kinematics,
checked against PyBullet on a small two-legged test robot written here."""

import numpy as np
import pytest

from legbot.errors import UserError
from legbot.robots import UnreachableError, load_robot
from legbot.urdf_writer import box, box_inertia, joint, link, sphere_inertia

from conftest import fixed_base_robot, posed_feet

THIGH, SHIN, HFE_OFFSET_Y = 0.35, 0.346, 0.08
# front knee bends backwards (kfe < 0), hind knee forwards (kfe > 0), as HyQ's "><" legs
KNEE_LIMITS = {"F": (-2.4, -0.35), "H": (0.35, 2.4)}


def _urdf():
    parts = ['<?xml version="1.0"?>\n<robot name="sag">\n',
             link("base", 10.0, box_inertia(10.0, 0.8, 0.3, 0.15), box((0.8, 0.3, 0.15)))]
    for name, x, side in (("LF", 0.37, 1), ("RH", -0.37, -1)):
        knee = KNEE_LIMITS[name[1]]
        parts += [
            link(f"{name}_hip", 1.0, box_inertia(1.0, 0.05, 0.05, 0.05), box((0.05, 0.05, 0.05))),
            link(f"{name}_thigh", 1.0, box_inertia(1.0, 0.04, 0.04, THIGH), box((0.04, 0.04, THIGH)),
                 xyz=(0, 0, -THIGH / 2)),
            link(f"{name}_shin", 0.5, box_inertia(0.5, 0.03, 0.03, SHIN), box((0.03, 0.03, SHIN)),
                 xyz=(0, 0, -SHIN / 2)),
            link(f"{name}_foot", 0.1, sphere_inertia(0.1, 0.02), '<sphere radius="0.02"/>'),
            joint(f"{name}_haa", "revolute", "base", f"{name}_hip", (x, side * 0.2, 0), axis=(1, 0, 0),
                  limits=(-1.2, 0.4), effort=150, velocity=12, damping=0.1),
            joint(f"{name}_hfe", "revolute", f"{name}_hip", f"{name}_thigh", (0, side * HFE_OFFSET_Y, 0),
                  axis=(0, 1, 0), limits=(-1.2, 1.2), effort=150, velocity=12, damping=0.1),
            joint(f"{name}_kfe", "revolute", f"{name}_thigh", f"{name}_shin", (0, 0, -THIGH), axis=(0, 1, 0),
                  limits=knee, effort=150, velocity=12, damping=0.1),
            joint(f"{name}_foot_joint", "fixed", f"{name}_shin", f"{name}_foot", (0, 0, -SHIN)),
        ]
    return "".join(parts) + "</robot>\n"


def _card(tmp_path):
    (tmp_path / "sag.urdf").write_text(_urdf())
    legs = []
    for name, x, side in (("LF", 0.37, 1), ("RH", -0.37, -1)):
        legs.append(f"  - {{name: {name}, kind: sagittal, haa: {name}_haa, hfe: {name}_hfe, kfe: {name}_kfe, "
                    f"foot_link: {name}_foot, neutral_foot_xyz: [{x}, {side * 0.28}, -0.58]}}\n")
    path = tmp_path / "sag.yaml"
    path.write_text("name: sag\nurdf: sag.urdf\nstanding_height_m: 0.60\nlegs:\n" + "".join(legs))
    return path


@pytest.fixture
def card(tmp_path):
    return load_robot(_card(tmp_path))


def test_card_reads_the_sagittal_layout(card):
    leg = card.leg("LF")
    assert leg.kind == "sagittal"
    assert leg.lengths == pytest.approx((THIGH, SHIN))
    assert leg.hfe_offset == pytest.approx((0, HFE_OFFSET_Y, 0))
    assert leg.joints == ("LF_haa", "LF_hfe", "LF_kfe")
    assert leg.link_roles == {"LF_hip": "hip", "LF_thigh": "thigh", "LF_shin": "shin", "LF_foot": "foot"}


def test_ik_picks_the_knee_bend_the_limits_allow(card):
    front, hind = card.leg("LF"), card.leg("RH")
    assert front.ik(front.neutral_foot_xyz)[2] < 0  # front knee points backwards
    assert hind.ik(hind.neutral_foot_xyz)[2] > 0  # hind knee points forwards


def test_ik_inverts_fk_across_the_workspace(card):
    rng = np.random.default_rng(4)
    checked = 0
    for leg in card.legs:
        for _ in range(200):
            target = np.array(leg.neutral_foot_xyz) + rng.uniform([-0.2, -0.1, -0.05], [0.2, 0.1, 0.2])
            try:
                q = leg.ik(target)
            except UnreachableError:
                continue
            assert leg.fk(q) == pytest.approx(target, abs=1e-9)
            assert all(lim.lower - 1e-9 <= a <= lim.upper + 1e-9 for a, lim in zip(q, leg.limits))
            checked += 1
    assert checked > 300


def test_out_of_reach_targets_raise(card):
    leg = card.leg("LF")
    with pytest.raises(UnreachableError, match="reaches"):
        leg.ik(np.array(leg.hip_xyz) + [0.0, 0.1, -0.9])
    with pytest.raises(UnreachableError, match="lateral offset"):
        leg.ik(np.array(leg.hip_xyz) + [0.0, 0.0, -0.01])


def test_fk_matches_pybullet(card):
    rng = np.random.default_rng(2)
    with fixed_base_robot(card.urdf_path) as robot:
        for _ in range(5):
            for leg, angles, foot in posed_feet(card, robot, rng, 0.3):
                assert foot == pytest.approx(leg.fk([angles[j] for j in leg.joints]), abs=1e-6)


@pytest.mark.parametrize("old, new, field, expected", [
    ("kfe: LF_kfe,", "kfe: LF_kfe, coxa: LF_haa,", "legs.0.coxa", "not a joint of a sagittal leg"),
    ("kind: sagittal", "kind: wheelbarrow", "legs.0.kind", "expected one of"),
])
def test_wrong_joint_fields_name_the_field(tmp_path, old, new, field, expected):
    path = _card(tmp_path)
    path.write_text(path.read_text().replace(old, new, 1))
    with pytest.raises(UserError) as info:
        load_robot(path)
    assert str(path) in str(info.value) and field in str(info.value) and expected in str(info.value)


def test_a_missing_role_names_it(tmp_path):
    path = _card(tmp_path)
    path.write_text(path.read_text().replace(" kfe: LF_kfe,", "", 1))
    with pytest.raises(UserError, match=r"legs\.0\.kfe: expected a joint name for a sagittal leg"):
        load_robot(path)
