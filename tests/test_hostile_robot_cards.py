"""Hostile robot cards and URDFs: what PyBullet would crash on, refuse or read differently from
legbot is one line naming the file and the field (or element) from `legbot validate`, before any
simulation, and the same line and exit 2 from `legbot run`, with no log written."""

import os
import re
import subprocess
import sys

import pytest

from legbot.errors import UserError
from legbot.preflight import check_runnable
from legbot.scenario import load_scenario

from conftest import ROOT

ROBOTS = ROOT / "robots"
HEXAPOD_URDF = (ROBOTS / "hexapod.urdf").read_text()
SCENARIO = ("name: t\nduration_s: 0.2\nrobot: {{name: {card}}}\ngoal: {{position: [1.0, 0.0]}}\n"
            "controller: {{name: walk, rate_hz: 120}}\nsensors: [{{name: pose, type: body_pose, rate_hz: 60}}]\n")
#: The fixed joint of LF's tactile plate: a joint no leg names, where only the URDF checks look.
PLATE_JOINT = '<joint name="LF_tactile_fixed" type="fixed">\n    <parent link="LF_tibia"/>\n    <child link="LF_tactile"/>'


def write_robot(tmp_path, urdf=HEXAPOD_URDF, card_edits=()):
    """A scenario on a copy of the hexapod card (c.yaml, with ``card_edits`` (old, new) applied)
    whose URDF c.urdf holds ``urdf`` (text, or bytes written as they are); returns the scenario."""
    card = (ROBOTS / "hexapod.yaml").read_text().replace("name: hexapod", "name: c")
    card = card.replace("urdf: hexapod.urdf", "urdf: c.urdf")
    for old, new in card_edits:
        assert old in card
        card = card.replace(old, new, 1)
    (tmp_path / "c.yaml").write_text(card)
    urdf_path = tmp_path / "c.urdf"
    urdf_path.write_bytes(urdf) if isinstance(urdf, bytes) else urdf_path.write_text(urdf)
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO.format(card=tmp_path / "c.yaml"))
    return scenario


def edited(old, new, text=HEXAPOD_URDF):
    """The hexapod URDF with the first ``old`` replaced by ``new``."""
    assert old in text, old
    return text.replace(old, new, 1)


def validate_problems(scenario):
    """The problem lines `legbot validate` prints for ``scenario`` (in this process)."""
    with pytest.raises(UserError) as info:
        check_runnable(load_scenario(scenario))
    return info.value.problems


def legbot(*args):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=120)
    return done.returncode, done.stderr


DEEP = "<a>" * 99 + "</a>" * 99
BOMB = ('<!DOCTYPE robot [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>\n'
        '<robot name="hexapod">')

#: (label, URDF text (or bytes), what the one line says after "c.urdf: ")
URDFS = [
    ("UTF-16 (PyBullet cannot read it)", HEXAPOD_URDF.encode("utf-16"),
     "cannot read the URDF: expected UTF-8 text, found byte 0xff at offset 0"),
    ("larger than 4 MiB", edited("</robot>", "<!--" + "x" * (4 * 1024 * 1024) + "--></robot>"),
     "cannot read the URDF: larger than the 4 MiB limit of a URDF"),
    ("one line of 25 kB (PyBullet breaks lines after 8,191 bytes)", HEXAPOD_URDF.replace("\n", " "),
     "line 1: expected lines of at most 8,191 bytes (PyBullet breaks a longer line in two), found a longer one"),
    ("a lone \\r (PyBullet drops the rest of the line after it)",
     edited('<robot name="hexapod">\n', '<robot name="hexapod">\r'),
     "line 3: expected lines that end in \\n or \\r\\n, found a lone \\r"),
    ("elements nested 100 deep (PyBullet refuses them)", edited("</robot>", DEEP + "</robot>"),
     "<a>: expected elements nested at most 99 deep (PyBullet's limit)"),
    ("more than 100,000 elements", edited("</robot>", "<a/>\n" * 100_001 + "</robot>"),
     "<a>: expected at most 100,000 elements in the file"),
    ("a billion-laughs entity", edited('<robot name="hexapod">', BOMB),
     "line 3: <!ENTITY a>: expected no entity declarations (PyBullet does not expand them)"),
    ("an entity for a mass (PyBullet reads 0 kg)",
     edited('<mass value="0.005"/>', '<mass value="&m;"/>',
            edited('<robot name="hexapod">', '<!DOCTYPE robot [<!ENTITY m "0.005">]>\n<robot name="hexapod">')),
     "<!ENTITY m>: expected no entity declarations"),
    ("a processing instruction (PyBullet refuses the file)", edited('<link name="LF_foot">', '<link name="LF_foot"><?x y?>'),
     "<?x?>: expected no processing instructions (PyBullet refuses them)"),
    ("a tab-separated xyz (PyBullet reads 0 0 0)", edited('<origin xyz="0 0 -0.12"', '<origin xyz="0\t0\t-0.12"'),
     "<origin xyz>: expected a value without tabs or line breaks (PyBullet splits numbers on spaces only), "
     "found '0\\t0\\t-0.12'"),
    ("a line break inside an xyz", edited('<origin xyz="0 0 -0.12"', '<origin xyz="0 0\n-0.12"'),
     "<origin xyz>: expected a value without tabs or line breaks"),
    ("a tab written as a character reference", edited('<origin xyz="0 0 -0.12"', '<origin xyz="0&#9;0&#9;-0.12"'),
     "<origin xyz>: expected a value without tabs or line breaks"),
    ("no-break spaces between numbers", edited('<origin xyz="0 0 -0.12"', '<origin xyz="0\u00a00\u00a0-0.12"'),
     "joint 'LF_foot_fixed' <origin xyz>: expected 3 finite numbers"),
    ("an SDF root", HEXAPOD_URDF.replace('<robot name="hexapod">', "<sdf>").replace("</robot>", "</sdf>"),
     "expected a <robot name=...> element at the top, found <sdf>"),
    ("a robot without a name (PyBullet refuses it)", edited('<robot name="hexapod">', "<robot>"),
     "expected a <robot name=...> element at the top, found <robot> without a name"),
    ("a link without a name (a traceback before)", edited('<link name="LF_foot">', "<link>"),
     "<link> number 5: expected a name, found none"),
    ("no links", '<robot name="r"></robot>\n', "expected 1 to 128 <link> elements, found 0"),
    ("129 links (PyBullet reads no joint state of a body of 128 joints)",
     edited("</robot>", "".join(f'<link name="x{i}"/><joint name="jx{i}" type="fixed"><parent link="base"/>'
                                f'<child link="x{i}"/></joint>\n' for i in range(98)) + "</robot>"),
     "expected 1 to 128 <link> elements, found 129"),
    ("a second root link (PyBullet crashed)", edited("</robot>", '<link name="orphan"/></robot>'),
     "expected one root link with every other link below it, found 'base'; not below it: orphan"),
    ("a joint whose child is no link", edited(PLATE_JOINT, PLATE_JOINT.replace('child link="LF_tactile"',
                                                                               'child link="ghost"')),
     "joint 'LF_tactile_fixed' <child link>: expected a link of the file, found 'ghost'"),
    ("a link the child of two joints", edited(PLATE_JOINT, PLATE_JOINT.replace('child link="LF_tactile"',
                                                                               'child link="LF_foot"')),
     "joint 'LF_tactile_fixed' <child link>: expected a link that is the child of no other joint, found "
     "'LF_foot', the child of 'LF_foot_fixed'"),
    ("a loop of joints", edited('<parent link="base"/>', '<parent link="LF_tibia"/>'),
     "expected one root link with every other link below it, found 'base'; not below it: LF_coxa, LF_femur"),
    ("a joint without a type (PyBullet crashed)", edited(PLATE_JOINT, PLATE_JOINT.replace(' type="fixed"', "")),
     "joint 'LF_tactile_fixed' <joint type>: expected one of revolute, continuous, prismatic, fixed, planar, "
     "found None"),
    ("a floating joint (PyBullet makes it fixed)", edited(PLATE_JOINT, PLATE_JOINT.replace("fixed", "floating", 2)),
     "joint 'LF_tactile_floating' <joint type>: expected one of"),
    ("a joint without a child (PyBullet refuses the file)",
     edited(PLATE_JOINT, PLATE_JOINT.replace('\n    <child link="LF_tactile"/>', "")),
     "joint 'LF_tactile_fixed': expected a <child> element, found none"),
    ("a revolute joint without a limit", edited(PLATE_JOINT, PLATE_JOINT.replace("fixed", "revolute", 2)),
     "joint 'LF_tactile_revolute': expected a <limit> element, found none"),
    ("a zero axis (a NaN axis in PyBullet)", edited('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'),
     "joint 'LF_coxa' <axis xyz>: expected a non-zero axis, found '0 0 0'"),
    ("a geometry without a shape", edited('<geometry><sphere radius="0.01"/></geometry>', "<geometry/>"),
     "link 'LF_foot' <visual>: expected a <geometry> of one box, sphere, cylinder, capsule, mesh, plane, found none"),
    ("an unknown shape", edited('<sphere radius="0.01"/>', '<blob radius="0.01"/>'),
     "link 'LF_foot' <visual>: expected a <geometry> of one box, sphere, cylinder, capsule, mesh, plane, "
     "found <blob>"),
    ("a collision without a geometry", edited('<collision>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n      '
                                              '<geometry><box size="0.16 0.1 0.03"/></geometry>', "<collision>"),
     "link 'base' <collision>: expected a <geometry> of one"),
    ("an inertial without an inertia", edited('\n      <inertia ixx="0.000545" ixy="0" ixz="0" iyy="0.001325" '
                                              'iyz="0" izz="0.00178"/>', ""),
     "link 'base' <inertial>: expected an <inertia> element, found none"),
    ("a dynamics without damping or friction", edited('<dynamics damping="0.01" friction="0"/>', "<dynamics/>"),
     "joint 'LF_coxa' <dynamics>: expected a damping or friction attribute (PyBullet refuses the file without)"),
    ("a negative damping", edited('damping="0.01"', 'damping="-0.01"'),
     "joint 'LF_coxa' <dynamics damping>: expected a damping >= 0, found '-0.01'"),
    ("a negative friction", edited('friction="0"', 'friction="-0.5"'),
     "joint 'LF_coxa' <dynamics friction>: expected a friction >= 0, found '-0.5'"),
    ("a mesh scaled to nothing", edited('<box size="0.16 0.1 0.03"/>', '<mesh filename="m.obj" scale="0 0 0"/>'),
     "link 'base' <mesh scale>: expected 3 non-zero scale factors, found '0 0 0'"),
]


@pytest.mark.parametrize("label,urdf,expected", URDFS, ids=[case[0] for case in URDFS])
def test_a_hostile_urdf_is_one_line_from_validate(tmp_path, label, urdf, expected):
    problems = validate_problems(write_robot(tmp_path, urdf))
    assert len(problems) == 1 and problems[0].startswith(f"{tmp_path / 'c.urdf'}: "), problems
    assert expected in problems[0], problems


def test_a_base_of_mass_0_is_one_line(tmp_path):
    # PyBullet fixes a base of mass 0 in the world: the robot would hang in the air, walking on nothing
    urdf = re.sub(r'<mass value="[^"]*"/>', '<mass value="0"/>', HEXAPOD_URDF)
    assert validate_problems(write_robot(tmp_path, urdf)) == [
        f"{tmp_path / 'c.yaml'}: base_link: expected a link with a mass > 0 in {tmp_path / 'c.urdf'} (PyBullet "
        f"fixes a base of mass 0 in the world), found 'base' of mass 0"]


#: (label, card edits, what the one line says after "c.yaml: ")
CARDS = [
    ("a base link that is not the URDF's root", [("base_link: base", "base_link: LF_tibia")],
     "base_link: expected the root link of {urdf}, 'base', found 'LF_tibia'"),
    ("an empty leg name", [("{name: LF,", "{name: '',")],
     "legs.0.name: expected letters, digits, '_' or '-' (at most 64; it names channels, such as hyq's per-leg "
     "heightmaps), found ''"),
    ("a leg name with a slash", [("{name: LF,", "{name: L/F,")], "legs.0.name: expected letters, digits"),
    ("two legs on one leg's joints", [("coxa: LM_coxa, femur: LM_femur, tibia: LM_tibia, foot_link: LM_foot, "
                                       "tactile_link: LM_tactile,\n     neutral_foot_xyz: [0.0, 0.145, -0.085]",
                                       "coxa: LF_coxa, femur: LF_femur, tibia: LF_tibia, foot_link: LF_foot,\n"
                                       "     neutral_foot_xyz: [0.13, 0.1266, -0.085]")],
     "legs.1.coxa: expected a joint no other leg names, found 'LF_coxa', which legs.0.coxa names"),
    ("the plate of another leg", [("tactile_link: LF_tactile", "tactile_link: LM_tactile")],
     "legs.0.tactile_link: expected a link fixed to one of the leg's links (LF_coxa, LF_femur, LF_tibia) in {urdf}, "
     "other than its foot, found 'LM_tactile'"),
    ("the body as a plate", [("tactile_link: LF_tactile", "tactile_link: base")],
     "legs.0.tactile_link: expected a link fixed to one of the leg's links"),
    ("the foot as a plate", [("tactile_link: LF_tactile", "tactile_link: LF_foot")],
     "legs.0.tactile_link: expected a link fixed to one of the leg's links"),
    ("an empty urdf name", [("urdf: c.urdf", "urdf: ''")], "urdf: expected a URDF file name, found ''"),
    ("a NUL byte in the urdf name (a traceback before)", [("urdf: c.urdf", 'urdf: "c\\0.urdf"')],
     "urdf: expected a file name, found '{tmp}/c\\x00.urdf' (embedded null byte)"),
]


@pytest.mark.parametrize("label,edits,expected", CARDS, ids=[case[0] for case in CARDS])
def test_a_hostile_card_is_one_line_from_validate(tmp_path, label, edits, expected):
    problems = validate_problems(write_robot(tmp_path, card_edits=edits))
    expected = expected.format(urdf=tmp_path / "c.urdf", tmp=tmp_path)
    assert len(problems) == 1 and problems[0].startswith(f"{tmp_path / 'c.yaml'}: {expected}"), problems


def test_a_urdf_symlink_loop_is_one_line(tmp_path):
    scenario = write_robot(tmp_path)
    os.remove(tmp_path / "c.urdf")
    os.symlink("c.urdf", tmp_path / "c.urdf")
    assert validate_problems(scenario) == [f"{tmp_path / 'c.yaml'}: urdf: expected a file name, found "
                                           f"'{tmp_path / 'c.urdf'}' (Symlink loop from '{tmp_path / 'c.urdf'}')"]


def test_a_nul_byte_in_a_card_path_is_one_line(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO.format(card='"c\\0.yaml"'))
    assert validate_problems(scenario) == [f"{scenario}:3: robot.name: robot card: cannot open the file (a NUL byte "
                                           f"in its name): {tmp_path}/c\\x00.yaml"]


@pytest.mark.parametrize("label,make,expected", [
    ("empty", lambda path: path.write_text(""), "expected a mesh, found an empty file"),
    ("a FIFO (PyBullet would block on it)", os.mkfifo, "expected a regular file"),
])
def test_a_mesh_file_pybullet_cannot_read_is_one_line(tmp_path, label, make, expected):
    scenario = write_robot(tmp_path, edited('<box size="0.16 0.1 0.03"/>', '<mesh filename="m.obj"/>'))
    make(tmp_path / "m.obj")
    assert validate_problems(scenario) == [f"{tmp_path / 'c.urdf'}: mesh filename 'm.obj': {expected}"]


@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_second_root_link_is_exit_2_not_a_crash(tmp_path, command):
    scenario = write_robot(tmp_path, edited("</robot>", '<link name="orphan"/></robot>'))
    extra = ["--out", tmp_path / "x.mcap"] if command == "run" else []
    code, err = legbot(command, scenario, *extra)
    assert code == 2 and err.strip() == (f"error: {tmp_path / 'c.urdf'}: expected one root link with every other "
                                         f"link below it, found 'base'; not below it: orphan"), err
    assert not (tmp_path / "x.mcap").exists()


def test_a_urdf_pybullet_refuses_after_the_checks_is_exit_2_without_a_log(tmp_path):
    # a package:// mesh is found on PyBullet's search path, so only loading the URDF shows it missing
    scenario = write_robot(tmp_path, edited('<sphere radius="0.01"/>', '<mesh filename="package://gone/x.stl"/>'))
    check_runnable(load_scenario(scenario))
    code, err = legbot("run", scenario, "--out", tmp_path / "x.mcap")
    assert code == 2 and err.strip() == (f"error: {tmp_path / 'c.urdf'}: PyBullet cannot load the URDF (Cannot load "
                                         f"URDF file.); check the mesh files it names (package:// ones are not "
                                         f"checked before the run)"), err
    assert not (tmp_path / "x.mcap").exists()
