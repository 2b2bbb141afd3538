"""Hostile and broken scenario / sweep input: refused with one line naming the file, never a
hang, a crash or a traceback (a fuzz-style list of inputs, each checked the same way)."""

import json
import os
import subprocess
import sys

import pytest
import yaml

from legbot import yamlio
from legbot.errors import UserError
from legbot.scenario import load_scenario
from legbot.sweep import load_sweep


MINIMAL = ("name: t\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
           "controller: {name: walk}\nsensors: [{name: pose, type: body_pose}]\n")


def billion_laughs(levels=10, width=10):
    """The classic exponential alias expansion: width**levels leaves from a few hundred bytes."""
    lines = [f"l0: &l0 [{', '.join(['lol'] * width)}]"]
    for i in range(1, levels):
        lines.append(f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * width)}]")
    return "\n".join(lines) + "\n"


def flow_laughs(levels, width=10):
    """The same in one flow list, for a field value or a --set value."""
    items = [f"&l0 [{', '.join(['lol'] * width)}]"]
    items += [f"&l{i} [{', '.join([f'*l{i - 1}'] * width)}]" for i in range(1, levels)]
    return f"[{', '.join(items)}]"


def nested_mappings(depth):
    return "".join(" " * i + f"k{i}:\n" for i in range(depth)) + " " * depth + "x: 1\n"


HOSTILE = [
    ("billion laughs", billion_laughs().encode(), "expands to more than 100000 values"),
    ("laughs inside a field", (MINIMAL + f"description: {flow_laughs(7)}\n").encode(), "expands to more than"),
    ("deep flow nesting", b"name: " + b"[" * 100_000 + b"]" * 100_000 + b"\n", None),
    ("deep block nesting", nested_mappings(200).encode(), "nested deeper than 64 levels"),
    ("huge file", b"description: '" + b"x" * (yamlio.MAX_FILE_BYTES + 10) + b"'\n", "larger than the 4 MiB limit"),
    ("random binary", bytes(range(256)) * 64, "expected UTF-8 text"),
    ("latin-1 text", "name: caf\xe9\n".encode("latin-1"), "expected UTF-8 text, found byte 0xe9"),
    ("NUL byte", MINIMAL.encode() + b"description: a\x00b\n", "found binary data"),
    ("nan", (MINIMAL + "duration_s: .nan\n").encode(), "duration_s: expected a finite number, found nan"),
    ("inf", (MINIMAL + "physics: {gravity_mps2: .inf}\n").encode(), "gravity_mps2: expected a finite number"),
    ("-inf in a list", (MINIMAL.replace("[1.0, 0.0]", "[-.inf, 0.0]")).encode(), "goal.position.0: expected a finite"),
    ("huge integer", (MINIMAL + "seed: " + "9" * 40 + "\n").encode(), "seed: expected an integer that fits in 64"),
    ("integer past Python's limit", (MINIMAL + "seed: " + "9" * 5000 + "\n").encode(), "seed: cannot read the value"),
    ("float overflow", (MINIMAL + "duration_s: " + "9" * 400 + "\n").encode(), "duration_s: expected a finite"),
    ("list as a key", b"? [a, b]\n: 1\n", "expected a plain key, found a list"),
    ("python tag", (MINIMAL + "description: !!python/name:os.system\n").encode(), "cannot read the value"),
    ("undefined alias", (MINIMAL + "description: *nope\n").encode(), "YAML syntax error"),
    ("two documents", (MINIMAL + "---\n" + MINIMAL).encode(), "YAML syntax error"),
    ("top-level list", b"- a\n- b\n", "expected a mapping of scenario fields"),
    ("tabs", b"name: t\n\trobot: x\n", "YAML syntax error"),
    ("empty", b"", "the file is empty"),
    ("comments only", b"# nothing\n", "the file is empty"),
    ("utf-16", MINIMAL.encode("utf-16"), "expected UTF-8 text"),
]


@pytest.mark.parametrize("label,content,expected", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_hostile_scenario_file_is_one_clear_error(tmp_path, label, content, expected):
    path = tmp_path / "hostile.yaml"
    path.write_bytes(content)
    with pytest.raises(UserError) as caught:
        load_scenario(path)
    problems = caught.value.problems
    assert all(str(path) in line and "\n" not in line for line in problems), problems
    if expected is not None:
        assert expected in problems[0], problems
    assert len(problems) == 1, problems


@pytest.mark.parametrize("label,content,expected", HOSTILE[:8], ids=[h[0] for h in HOSTILE[:8]])
def test_hostile_sweep_file_is_one_clear_error(tmp_path, label, content, expected):
    path = tmp_path / "sweep.yaml"
    path.write_bytes(content)
    with pytest.raises(UserError) as caught:
        load_sweep(path)
    assert len(caught.value.problems) == 1 and str(path) in caught.value.problems[0]


BAD_SETS = [
    ("goal.position=[1]", "goal.position: expected list of 2 numbers, found a list of 1"),
    ("goal.position=5", "expected list of 2 numbers, found 5"),
    ("obstacles=5", "obstacles: expected list of mapping, found 5"),
    ("robot.name.x=1", "robot.name: is not a mapping or list"),
    ("sensors.7.rate_hz=60", "expected a list index below 1"),
    ("sensors.x=1", "expected a list index below 1, found 'x'"),
    ("duration_s=.inf", "duration_s: expected a finite number"),
    ("duration_s=[", "YAML syntax error"),
    ("duration_s=*a", "YAML syntax error"),
    ("description=" + flow_laughs(8), "expands to more than 100000 values"),
    ("seed=" + "1" * 30, "seed: expected an integer that fits in 64 bits"),
    ("duration_s", "expected dotted.path=value"),
    ("controller.params={gate: wave}", "unknown key 'gate' (did you mean 'gait'?)"),
]


@pytest.mark.parametrize("override,expected", BAD_SETS, ids=[b[0][:30] for b in BAD_SETS])
def test_wrong_shape_set_value_is_one_clear_error(write_yaml, override, expected):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(MINIMAL), [override])
    problems = caught.value.problems
    assert len(problems) == 1 and expected in problems[0], problems
    assert "--set" in problems[0] and len(problems[0]) < 400


def test_a_fifo_is_refused_instead_of_blocking(tmp_path):
    fifo = tmp_path / "scenario.yaml"
    os.mkfifo(fifo)
    with pytest.raises(UserError, match="expected a regular file"):
        load_scenario(fifo)


def test_cli_refuses_hostile_files_with_exit_2_and_no_traceback(tmp_path):
    paths = []
    for label, content, _ in HOSTILE[:6]:
        path = tmp_path / f"{len(paths)}.yaml"
        path.write_bytes(content)
        paths.append(str(path))
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "validate", *paths], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == len(paths) and all(line.startswith("error: ") for line in lines), lines


def test_a_legitimate_anchor_still_works(write_yaml):
    text = MINIMAL + "physics: &p {solver_iterations: 60}\nterrain: {friction: 0.9}\n"
    scenario = load_scenario(write_yaml(text))
    assert scenario.physics.solver_iterations == 60
    assert yaml.safe_load(scenario.resolved_yaml)["physics"] == {"solver_iterations": 60}


def test_a_hostile_robot_card_is_refused_like_a_scenario(tmp_path):
    from legbot.robots import load_robot

    card = tmp_path / "evil.yaml"
    card.write_text(billion_laughs())
    with pytest.raises(UserError, match="expands to more than 100000 values"):
        load_robot(str(card))


def test_the_expansion_limit_counts_each_value_once():
    values = ", ".join(["1"] * 40_000)
    yamlio.check_bounds(f"a: [{values}]\nb: [{values}]\n", "f")  # 80,004 values: under the limit
    yamlio.check_bounds(f"a: &x [{values}]\nb: *x\n", "f")  # the same through an alias
    with pytest.raises(UserError, match="f:3: expands to more than 100000 values"):
        yamlio.check_bounds(f"a: &x [{values}]\nb: *x\nc: *x\n", "f")


@pytest.mark.parametrize("name", ["../../etc/evil", "a/b", "a" * 101, "..", "", "x\\y", "-rf"])
def test_a_scenario_name_cannot_steer_the_log_path(write_yaml, name):
    with pytest.raises(UserError) as caught:
        load_scenario(write_yaml(MINIMAL), [f"name={json.dumps(name)}"])
    assert len(caught.value.problems) == 1 and "name: expected letters, digits" in caught.value.problems[0]


def test_a_very_long_extends_chain_is_refused(tmp_path):
    (tmp_path / "s0.yaml").write_text(MINIMAL)
    for i in range(1, 40):
        (tmp_path / f"s{i}.yaml").write_text(f"extends: s{i - 1}.yaml\n")
    load_scenario(tmp_path / "s20.yaml")  # 21 files: fine
    with pytest.raises(UserError, match="extends: a chain of more than 32 files"):
        load_scenario(tmp_path / "s39.yaml")
