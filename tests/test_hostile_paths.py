"""Hostile paths on the command line: an empty or blank path option is refused (it is not the
current directory), and a path with a line break, a terminal escape or another control
character is shown escaped, so every message stays one line."""

import subprocess
import sys

import pytest

from legbot.errors import UserError, one_line

SCENARIO = ("name: ok\nseed: 0\nduration_s: 0.2\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
            "controller: {name: walk, rate_hz: 120, params: {gait: wave}}\n"
            "sensors:\n  - {name: pose, type: body_pose, rate_hz: 60}\n")


def legbot(*args, cwd=None):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)
    return done.returncode, done.stdout, done.stderr


# every path argument and option of the CLI, with the name the message gives it
EMPTY = [
    (["run", "S", "--out", "B"], "--out"),
    (["run", "B"], "SCENARIO"),
    (["validate", "S", "B"], "SCENARIOS"),
    (["analyze", "B"], "LOGS"),
    (["analyze", "L", "--plot", "B"], "--plot"),
    (["sweep", "S", "--out", "B"], "--out"),
    (["sweep", "B"], "SWEEP_FILE"),
    (["benchmark", "S", "--out", "B"], "--out"),
    (["benchmark", "B"], "SUITE_FILE"),
    (["report", "hexapod", "B"], "SWEEP_DIR"),
    (["report", "hexapod", "D", "--out", "B"], "--out"),
    (["train-error-model", "B"], "SWEEP_DIR"),
    (["train-error-model", "D", "--out", "B"], "--out"),
    (["train-foothold-classifier", "--out", "B"], "--out"),
]


@pytest.mark.parametrize("blank", ["", " ", "\t \n"], ids=["empty", "space", "whitespace"])
@pytest.mark.parametrize("args, name", EMPTY, ids=[" ".join(a) for a, _ in EMPTY])
def test_an_empty_or_blank_path_is_refused(tmp_path, args, name, blank):
    (tmp_path / "s.yaml").write_text(SCENARIO)
    (tmp_path / "d").mkdir()
    given = [{"B": blank, "S": "s.yaml", "L": "x.mcap", "D": "d"}.get(a, a) for a in args]
    before = sorted(p.name for p in tmp_path.iterdir())
    code, stdout, err = legbot(*given, cwd=tmp_path)
    lines = err.strip().splitlines()
    assert code == 2 and "Traceback" not in err and len(lines) == 1, err
    assert lines[0].startswith(f"error: {name}: expected a path, found "), lines
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written into the current directory


def test_one_line_escapes_control_characters_and_undecodable_bytes():
    assert one_line("a\nb\r\tc\x1b[31m\x7f\x85\u2028\udcff caf\u00e9 \U0001f600") == \
        "a\\nb\\r\\tc\\x1b[31m\\x7f\\x85\\u2028\\xff caf\u00e9 \U0001f600"
    assert UserError("x\ny: z").problems == ["x\\ny: z"]
    assert one_line(one_line("a\nb")) == "a\\nb"


@pytest.mark.parametrize("name", ["a\nb", "a\x1b[2Jb", "a\u2028b", "a\x85b"], ids=["newline", "escape", "U+2028", "NEL"])
def test_every_message_of_a_run_shows_such_a_path_on_one_line(tmp_path, name):
    directory = tmp_path / name
    directory.mkdir()
    scenario, log = directory / "s.yaml", directory / "run.mcap"
    scenario.write_text(SCENARIO)
    shown_dir = one_line(directory)
    assert shown_dir != str(directory)

    code, stdout, err = legbot("validate", str(scenario))
    assert code == 0 and stdout.splitlines() == [f"{shown_dir}/s.yaml: ok"], (stdout, err)

    code, stdout, err = legbot("run", str(scenario), "--out", str(log))
    assert code == 0, err
    assert stdout.splitlines() == [f"{shown_dir}/run.mcap"] and len(err.splitlines()) == 1, (stdout, err)

    code, stdout, err = legbot("analyze", str(log), "--plot", str(directory / "p.png"))
    assert code == 0, err
    first = stdout.splitlines()[0]
    assert first.startswith("log ") and first.endswith(f"  {shown_dir}/run.mcap"), first
    assert err.splitlines() == [f"plot written to {shown_dir}/p.png"]

    for args in (["validate", str(directory / "missing.yaml")], ["analyze", str(directory / "missing.mcap")],
                 ["run", str(scenario), "--out", str(scenario)]):
        code, _, err = legbot(*args)
        assert code == 2 and len(err.splitlines()) == 1 and shown_dir in err, (args, err)


@pytest.mark.parametrize("args, expected", [
    (["run"], "Missing argument 'SCENARIO'."),
    (["run", "s.yaml", "--bogus"], "No such option '--bogus'"),
    (["sweep", "s.yaml", "--jobs", "0"], "Invalid value for '--jobs' / '-j': 0 is not in the range x>=1."),
    (["report", "hexapod", "s.yaml"], "Invalid value for 'SWEEP_DIR': Directory 's.yaml' is a file."),
    (["list", "robotz"], "'robotz' is not one of"),
    (["runn"], "No such command 'runn'"),
])
def test_a_usage_mistake_is_one_line_with_where_to_look(tmp_path, args, expected):
    (tmp_path / "s.yaml").write_text(SCENARIO)
    code, _, err = legbot(*args, cwd=tmp_path)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith("error: ") and expected in lines[0] and "--help`)" in lines[0], lines
