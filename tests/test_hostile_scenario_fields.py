"""Hostile scenario fields, --set values and paths: each refused with one line naming the file or
option and the field, exit code 2, at once (no hang, no traceback, no line per generated obstacle)."""

import json
import os
import subprocess
import sys
import time

import pytest
import yaml

from legbot.errors import UserError
from legbot.scenario import SENSOR_NAME_PATTERN, load_scenario

from conftest import ROOT

OK = ("name: ok\nseed: 0\nduration_s: 0.5\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
      "controller: {name: walk, rate_hz: 120, params: {gait: wave}}\n"
      "sensors:\n  - {name: pose, type: body_pose, rate_hz: 60}\n")

FIELD = "obstacle_field={density: low, height: small, "


def validate(*args):
    """`legbot validate ARGS` (str or bytes) in a subprocess: (exit code, stderr lines, seconds taken)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "validate", *args], capture_output=True,
                          timeout=60, env=env, cwd=ROOT)
    return done.returncode, done.stderr.decode(errors="replace").strip().splitlines(), time.monotonic() - start


def assert_one_line(code, lines, expected):
    assert code == 2, lines
    assert len(lines) == 1 and lines[0].startswith("error: "), lines
    assert "Traceback" not in lines[0] and expected in lines[0], lines


BAD_SETS = [
    ("attempts 2**63-1", FIELD + "attempts: 9223372036854775807}", "obstacle_field.attempts: expected a value <= 20000"),
    ("reversed length", FIELD + "obstacle_length_m: [0.5, 0.01]}",
     "obstacle_length_m: expected a range [min, max] with min <= max, found [0.5, 0.01]"),
    ("reversed width", FIELD + "obstacle_width_m: [0.2, 0.1]}", "obstacle_width_m: expected a range [min, max]"),
    ("sizes that round to 0", FIELD + "obstacle_length_m: [1.0e-9, 1.0e-9]}",
     "obstacle_field.obstacle_length_m: expected a value >= 0.001 m"),
    ("far field", FIELD + "start_x: 1.0e+300}", "obstacle_field.start_x: expected a value <= 100.0 m"),
    ("huge field", FIELD + "length_m: 1.0e+6, width_m: 2.0}", "obstacle_field.length_m: expected a value <= 20.0 m"),
    ("tiny timestep", "physics.timestep_s=1.0e-300", "physics.timestep_s: expected a value >= 1e-05 s"),
    ("subnormal timestep", "physics.timestep_s=5.0e-324", "physics.timestep_s: expected a value >= 1e-05 s"),
    ("zero timestep", "physics.timestep_s=0", "physics.timestep_s: expected a value > 0"),
    ("subnormal control rate", "controller.rate_hz=5.0e-324", "controller.rate_hz: expected a value >= 1e-05 Hz"),
    ("subnormal sensor rate", "sensors.0.rate_hz=5.0e-324", "sensors.0.rate_hz: expected a value >= 1e-05 Hz"),
    # fuzz3: validate passed it and `legbot run` crashed with a traceback (foot targets of nan)
    ("sensor mounted 1e100 m away", "sensors.0.xyz=[1.0e+100, 0, 0]", "sensors.0.xyz: expected a value <= 100 m"),
    # fuzz3: these ran, and analyze overflowed on them (a numpy warning in its output)
    ("start 1e300 m away", "robot.start.x=1.0e+300", "robot.start.x: expected a value <= 1000.0 m"),
    ("goal 1e300 m away", "goal.position=[0, -1.0e+300]", "goal.position: expected a value >= -1000.0 m"),
    ("tolerance of 1e300 m", "goal.tolerance_m=1.0e+300", "goal.tolerance_m: expected a value <= 1000.0 m"),
    ("gravity of 1e300", "physics.gravity_mps2=1.0e+300", "physics.gravity_mps2: expected a value <= 100 m/s^2"),
    ("obstacle 1e300 m away", "obstacles=[{type: box, position: [1.0e+300, 0], size: [0.1, 0.1, 0.1]}]",
     "obstacles.0.position: expected a value <= 1000.0 m"),
    ("obstacle 1e300 m long", "obstacles=[{type: box, position: [1, 0], size: [1.0e+300, 0.1, 0.1]}]",
     "obstacles.0.size: expected a value <= 1000.0 m"),
    ("obstacle 1e300 m up", "obstacles=[{type: box, position: [1, 0], size: [0.1, 0.1, 0.1], z: 1.0e+300}]",
     "obstacles.0.z: expected a value <= 1000.0 m"),
]


@pytest.mark.parametrize("label,override,expected", BAD_SETS, ids=[b[0] for b in BAD_SETS])
def test_a_bad_field_value_is_one_line_naming_the_option(write_yaml, label, override, expected):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(OK), [override])
    problems = caught.value.problems
    assert len(problems) == 1 and expected in problems[0], problems
    assert problems[0].startswith("--set "), problems


def test_cli_refuses_an_endless_obstacle_field_at_once(write_yaml):
    code, lines, seconds = validate(str(write_yaml(OK)), "--set", FIELD + "attempts: 9223372036854775807}")
    assert_one_line(code, lines, "attempts: expected a value <= 20000")
    assert seconds < 20


def test_the_smallest_timestep_is_accepted(write_yaml):
    scenario = load_scenario(write_yaml(OK), ["physics.timestep_s=1.0e-5", "controller.rate_hz=100",
                                              "sensors.0.rate_hz=50"])
    assert scenario.physics.timestep_s == 1e-5


@pytest.mark.parametrize("name", ["", "cam/image", "../../x", "a\nb", "x" * 5000, "a.b", "-x", "a b", "caf\u00e9"],
                         ids=["empty", "sub-topic", "dot-dot", "newline", "long", "dot", "dash first", "space",
                              "non-ascii"])
def test_a_sensor_name_that_is_unsafe_in_a_topic_is_refused(write_yaml, name):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(OK), [f"sensors.0.name={json.dumps(name)}"])
    problems = caught.value.problems
    assert len(problems) == 1 and "sensors.0.name: expected letters, digits, '_' or '-'" in problems[0], problems
    assert len(problems[0]) < 300


def test_cli_refuses_a_sensor_named_like_another_sensors_sub_topic(write_yaml):
    path = write_yaml(OK + "  - {name: cam, type: camera, rate_hz: 10, width: 16, height: 12}\n"
                           "  - {name: cam/image, type: body_pose, rate_hz: 60}\n")
    code, lines, _ = validate(str(path))
    assert_one_line(code, lines, f"{path}:10: sensors.2.name: expected letters, digits")


#: (scenario, --set that renames a sensor, the channel it would share with the controller's own readings)
DERIVED_CHANNELS = [
    ("hyq/base.yaml", "sensors.1.name=terrain_map", "terrain_map"),
    ("hyq/base.yaml", "sensors.1.name=heightmap_LF", "heightmap_LF"),
    ("titan8/base.yaml", "sensors.4.name=camera_obstacle", "camera_obstacle"),
    ("centauro/base.yaml", "sensors.1.name=centauro_segmented", "centauro_segmented"),
    ("aquro/tof-base.yaml", "sensors.1.name=ddgng", "ddgng"),
]


@pytest.mark.parametrize("scenario,override,channel", DERIVED_CHANNELS, ids=[c[2] for c in DERIVED_CHANNELS])
def test_cli_refuses_a_sensor_named_like_a_controllers_derived_channel(scenario, override, channel):
    code, lines, _ = validate(str(ROOT / "scenarios" / scenario), "--set", override)
    index = override.split(".")[1]
    assert_one_line(code, lines, f"sensors.{index}.name: expected a name other than {channel!r}, the channel "
                                 f"/sensors/{channel} where controller")


def test_a_derived_channel_name_is_free_when_the_controller_does_not_derive_it():
    code, lines, _ = validate(str(ROOT / "scenarios" / "hyq" / "base.yaml"), "--set", "sensors.1.name=terrain_map",
                              "--set", "controller.params.vision=false")
    assert code == 0, lines


def test_every_shipped_sensor_name_is_valid():
    kits = sorted((ROOT / "robots" / "kits").glob("*.yaml"))
    names = {s["name"] for kit in kits for s in yaml.safe_load(kit.read_text())["sensors"]}
    for path in sorted((ROOT / "scenarios").rglob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        names |= {s["name"] for s in (data.get("sensors") or []) if isinstance(s, dict) and "name" in s}
    assert len(names) > 10
    assert all(SENSOR_NAME_PATTERN.fullmatch(n) for n in names), sorted(names)


def test_a_file_of_no_scenario_fields_is_one_line_not_one_per_line(write_yaml):
    passwd = write_yaml("".join(f"user{i}:*:20228:0:99999:7:::\n" for i in range(30)), "passwd")
    code, lines, _ = validate(str(passwd))
    assert_one_line(code, lines, f"{passwd}:1: expected a mapping of scenario fields")
    assert "user" not in lines[0]  # nothing of the file's content is shown
    child = write_yaml("extends: passwd\nname: x\n", "child.yaml")
    code, lines, _ = validate(str(child))
    assert_one_line(code, lines, f"{child}:1: extends: {child.parent / 'passwd'}:1: expected a mapping of "
                                 f"scenario fields (name, robot, goal, controller, ...), found none of them")


EXTENDS = [
    ("a directory", "sub", "expected a regular file, found a directory"),
    ("empty", '""', "expected a regular file, found a directory"),
    ("dot", ".", "expected a regular file, found a directory"),
    ("a device", "/dev/null", "expected a regular file: /dev/null"),
    ("a top-level list", "list.yaml", "list.yaml:1: expected a mapping of scenario fields at the top level"),
    ("a symlink loop", "loop.yaml", "cannot open the file (Too many levels of symbolic links)"),
    ("a 300-byte name", "a" * 300 + ".yaml", "cannot open the file (File name too long)"),
]


@pytest.mark.parametrize("label,base,expected", EXTENDS, ids=[e[0] for e in EXTENDS])
def test_extends_of_a_non_scenario_names_the_extending_file_and_field(tmp_path, write_yaml, label, base, expected):
    (tmp_path / "sub").mkdir()
    (tmp_path / "list.yaml").write_text("- a\n- b\n")
    os.symlink("loop.yaml", tmp_path / "loop.yaml")
    child = write_yaml(f"name: x\nextends: {base}\n", "child.yaml")
    with pytest.raises(UserError) as caught:
        load_scenario(child)
    problems = caught.value.problems
    assert len(problems) == 1 and problems[0].startswith(f"{child}:2: extends: "), problems
    assert expected in problems[0], problems


@pytest.mark.parametrize("label", ["symlink loop", "300-byte name"])
def test_cli_refuses_an_unopenable_scenario_path(tmp_path, label):
    if label == "symlink loop":
        path = tmp_path / "loop.yaml"
        os.symlink("loop.yaml", path)
        expected = "loop.yaml: cannot open the file (Too many levels of symbolic links)"
    else:
        path = tmp_path / ("d" * 300 + ".yaml")
        expected = "cannot open the file (File name too long)"
    code, lines, _ = validate(str(path))
    assert_one_line(code, lines, expected)


@pytest.mark.parametrize("name,expected", [("loop.yaml", "Too many levels of symbolic links"),
                                           ("c" * 300 + ".yaml", "File name too long"),
                                           ("sub.yaml", "found a directory")])
def test_a_robot_card_path_that_cannot_be_opened_is_one_line(tmp_path, write_yaml, name, expected):
    os.symlink("loop.yaml", tmp_path / "loop.yaml")
    (tmp_path / "sub.yaml").mkdir()
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(OK), [f"robot.name={name}"])
    problems = caught.value.problems
    assert len(problems) == 1 and "robot.name: robot card: " in problems[0] and expected in problems[0], problems


OVERRIDES = [
    ("superscript key", "\u00b2=1", "--set \u00b2: \u00b2: unknown key '\u00b2'"),
    ("superscript index", "sensors.\u00b2=1", "--set sensors.\u00b2: sensors.\u00b2: expected a list index below 1"),
    ("arabic-indic index", "sensors.\u0663=1", "expected a list index below 1, found '\u0663'"),
    ("non-UTF-8 value", "description=\udcff", "--set description=\\udcff: expected UTF-8 text"),
    ("non-UTF-8 key", "\udcff=1", "--set \\udcff=1: expected UTF-8 text"),
    ("two dots", "..=1", "--set ..: expected a dotted.path of names and list indexes, found an empty part"),
    ("one dot", ".=1", "--set .: expected a dotted.path"),
    ("empty part", "a..b=1", "--set a..b: expected a dotted.path"),
    ("very long path", "a" * 300 + "=1", "expected a dotted.path of at most 200 characters"),
    ("replaced mapping", "robot=null", "--set robot: robot.name: required field missing"),
    ("created mapping", "foo.bar=1", "--set foo.bar: foo: unknown key 'foo'"),
    ("key in a sensor", "sensors.0.0=1",
     "--set sensors.0.0: sensors.0.0: unknown key '0'; expected one of name, type, link, xyz, rpy_deg, rate_hz"),
    ("negative index", "sensors.-1.rate_hz=7", "--set sensors.-1.rate_hz: sensors.0.rate_hz: expected a rate"),
    # fuzz3: an item of a list the file does not set made a mapping ("expected list of 3 numbers, found a mapping")
    ("item of an unset list", "sensors.0.xyz.0=1", "--set sensors.0.xyz.0: sensors.0.xyz: no list here to take item 0 "
                                                 "of (the file does not set sensors.0.xyz); expected the whole list"),
    ("item of an unset top-level list", "obstacles.0.size=[1, 1, 1]", "--set obstacles.0.size: obstacles: no list here"),
]


@pytest.mark.parametrize("label,override,expected", OVERRIDES, ids=[o[0] for o in OVERRIDES])
def test_a_bad_override_is_one_line_that_names_the_option(write_yaml, label, override, expected):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(OK), [override])
    problems = caught.value.problems
    assert len(problems) == 1 and expected in problems[0], problems
    assert "ok.yaml" not in problems[0] and len(problems[0]) < 300, problems


def test_a_typo_in_a_sensor_entry_suggests_any_of_its_keys(write_yaml):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(OK), ["sensors.0.rate_h=60"])
    assert caught.value.problems == ["--set sensors.0.rate_h: sensors.0.rate_h: unknown key 'rate_h' (did you "
                                     "mean 'rate_hz'?); expected one of name, type, link, xyz, rpy_deg, rate_hz, "
                                     "enabled"]


@pytest.mark.parametrize("seed,expected", [(2**70, "--seed: seed: expected an integer that fits in 64 bits"),
                                           (-1, "--seed: seed: expected a value >= 0")])
def test_a_bad_seed_option_is_blamed_on_the_option(write_yaml, seed, expected):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(OK), seed=seed)
    assert len(caught.value.problems) == 1 and caught.value.problems[0].startswith(expected), caught.value.problems


def test_cli_refuses_unicode_digits_and_undecodable_bytes_in_set(write_yaml):
    path = str(write_yaml(OK))
    for override, expected in ((b"sensors.\xc2\xb2=1", "expected a list index below 1"),
                               (b"description=\xff", "expected UTF-8 text")):
        code, lines, _ = validate(path, "--set", override)  # argv bytes, as a shell passes them
        assert_one_line(code, lines, expected)


@pytest.mark.parametrize("name", ["a\nb.yaml", "a\rb.yaml"], ids=["newline", "carriage return"])
def test_a_file_name_with_a_line_break_stays_one_error_line(tmp_path, name):
    path = tmp_path / name  # fuzz3: the line break split the error in two
    code, lines, _ = validate(str(path))
    shown = str(path).replace("\r", "\\r").replace("\n", "\\n")
    assert_one_line(code, lines, f"{shown}: file not found")


# A rate below one sample per longest run (1e-300 Hz passed the divides-the-physics-rate check, its
# period of 1e300 s being a whole number of steps) and a period or time limit past the longest run.
ABSURD_TIMES = [
    ("sensors.0.rate_hz=1.0e-300", "sensors.0.rate_hz: expected a value >= 1e-05 Hz, found 1e-300"),
    ("controller.rate_hz=5.0e-324", "controller.rate_hz: expected a value >= 1e-05 Hz, found 5e-324"),
    ("recording.pose_rate_hz=1.0e-9", "recording.pose_rate_hz: expected a value >= 1e-05 Hz"),
    ("recording.transforms_rate_hz=1.0e-9", "recording.transforms_rate_hz: expected a value >= 1e-05 Hz"),
    ("duration_s=1.0e+300", "duration_s: expected a value <= 100000.0 s, found 1e+300"),
    ("duration_s=1.0e-300", "duration_s: expected at least one physics step (0.00416667 s), found 1e-300 s"),
    ("termination.stuck_window_s=1.0e+12", "termination.stuck_window_s: expected a value <= 100000.0 s"),
    ("obstacles=[{type: box, position: [1, 0], size: [0.1, 0.1, 0.1], appear_at_s: 1.0e+200}]",
     "obstacles.0.appear_at_s: expected a value <= 100000.0 s"),
    ("controller.params.period_s=1.0e+300", "controller.params.period_s: expected a value <= 100000.0 s"),
    # fuzz: a gait period of 1e-300 s passed validate and crashed the run with a traceback
    ("controller.params.period_s=1.0e-300", "controller.params.period_s: expected a value >= 0.1 s"),
    ("controller={name: hyq, params: {frequency_hz: 1.0e-300}}",
     "controller.params.frequency_hz: expected a value >= 1e-05 Hz"),
    ("controller={name: cpg, params: {perception_hz: 1.0e-300}}",
     "controller.params: perception_hz: expected 0 (off) or a rate at least 1e-05 Hz"),
]


@pytest.mark.parametrize("override, expected", ABSURD_TIMES, ids=[o.split("=")[0] for o, _ in ABSURD_TIMES])
def test_an_absurd_rate_or_period_is_refused_by_the_schema(write_yaml, override, expected):
    code, lines, _ = validate(str(write_yaml(OK)), "--set", override)
    assert_one_line(code, lines, expected)


def test_the_bounds_of_rates_and_periods_are_accepted_and_documented(write_yaml):
    path = write_yaml(OK)
    loaded = load_scenario(path, ["duration_s=100000", "recording.pose_rate_hz=1.0e-05",
                                  "recording.transforms_rate_hz=1.0e-05"])
    assert loaded.duration_s == 100_000 and loaded.recording.pose_rate_hz == 1e-05
    doc = (ROOT / "docs" / "scenario.md").read_text()
    assert "| `sensors.rate_hz` | number | Hz | the device's | sampling rate, at least 1e-05 Hz" in doc
    assert "| `duration_s` | number | s | 60 | time limit (status timeout when reached), at most 100,000 s" in doc


@pytest.mark.parametrize("text, written", [("1e-300", "1.0e-300"), ("1.5e3", "1500.0"), ("-2E+5", "-200000.0")])
def test_an_exponent_yaml_reads_as_text_says_how_to_write_it(write_yaml, text, written):
    code, lines, _ = validate(str(write_yaml(OK)), "--set", f"duration_s={text}")
    assert_one_line(code, lines, f"duration_s: expected a number, found '{text}' (YAML reads {text} as text; "
                                 f"write {written})")


@pytest.mark.parametrize("override, expected", [
    ("robot.name=2020-01-01", "robot.name: expected a string, found a YAML date value (2020-01-01; quote text)"),
    ("duration_s=2020-01-01 10:00:00", "duration_s: expected a number, found a YAML date value (2020-01-01T10:00:00"),
    ("description=!!binary aGVsbG8=", "description: expected a string, found a YAML binary value (5 bytes"),
])
def test_a_yaml_date_or_binary_value_is_named_as_such(write_yaml, override, expected):
    code, lines, _ = validate(str(write_yaml(OK)), "--set", override)
    assert_one_line(code, lines, expected)  # fuzz: it showed Python's datetime.date(2020, 1, 1)
