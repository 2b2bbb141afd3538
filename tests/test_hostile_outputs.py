"""Hostile input around runs and their outputs (sensor loads, robot URDFs, --out and --plot paths,
report inputs, log metadata): one line naming the file and exit 2, never a traceback."""

import json
import math
import os
import subprocess
import sys

import pytest

from conftest import SCENARIOS
from test_analysis import write_run

MINIMAL = ("name: t\nduration_s: 0.2\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
           "controller: {name: walk, rate_hz: 120}\nsensors: [{name: pose, type: body_pose, rate_hz: 60}]\n")


def legbot(*args, timeout=120):
    """(exit code, stdout, stderr) of the CLI."""
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)
    return done.returncode, done.stdout, done.stderr


def assert_one_line(code, err, *expected):
    """Exit 2 and one error line holding each of ``expected``."""
    lines = err.strip().splitlines()
    assert code == 2 and "Traceback" not in err and len(lines) == 1, err
    assert all(text in lines[0] for text in expected), err


LIDARS = [("fine resolution", "1.0e-7", "found 57,600,000,000"), ("subnormal resolution", "5.0e-324", "found inf")]


@pytest.mark.parametrize("label,resolution,found", LIDARS, ids=[c[0] for c in LIDARS])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_lidar_casting_too_many_rays_is_refused(tmp_path, label, resolution, found, command):
    path = tmp_path / "s.yaml"
    path.write_text(MINIMAL)
    lidar = (f"sensors=[{{name: pose, type: body_pose, rate_hz: 60}}, "
             f"{{name: lidar, type: lidar, rate_hz: 10, horizontal_resolution_deg: {resolution}}}]")
    extra = ["--out", tmp_path / "x.mcap"] if command == "run" else []
    code, out, err = legbot(command, path, "--set", lidar, *extra)
    assert_one_line(code, err, f"{path}: sensors.1: rays per read: expected at most 1,048,576", found)
    assert not (tmp_path / "x.mcap").exists()


def test_the_largest_real_lidars_pass():
    from legbot.preflight import check_runnable
    from legbot.scenario import load_scenario

    check_runnable(load_scenario(SCENARIOS / "demo.yaml", ["sensors.7.n_beams=128",
                                                           "sensors.7.horizontal_resolution_deg=0.1"]))


#: (label, text of robots/hexapod.urdf, its replacement, what the line says): the first match is replaced.
BROKEN_URDFS = [
    ("mass not a number", '<mass value="0.6"/>', '<mass value="abc"/>', "link 'base' <mass value>: expected a finite"),
    ("mass without value", '<mass value="0.6"/>', "<mass/>", "link 'base' <mass value>: expected a finite number"),
    ("nan mass", '<mass value="0.6"/>', '<mass value="nan"/>',
     "link 'base' <mass value>: expected a finite number, found 'nan'"),
    ("no limit", '<limit lower="-1.3" upper="1.3" effort="2.0" velocity="6.0"/>', "",
     "joint 'LF_coxa': expected a <limit> element"),
    ("lower not a number", 'lower="-1.3"', 'lower="x"', "joint 'LF_coxa' <limit lower>: expected a finite number"),
    ("no parent", '<parent link="base"/>', "", "joint 'LF_coxa': expected a <parent> element"),
    ("parent without link", '<parent link="base"/>', "<parent/>", "joint 'LF_coxa' <parent link>: expected a link"),
    ("sphere without radius", '<sphere radius="0.01"/>', "<sphere/>", "link 'LF_foot' <sphere radius>: expected"),
    ("box size of two numbers", '<box size="0.16 0.1 0.03"/>', '<box size="0.16 0.1"/>',
     "link 'base' <box size>: expected 3 finite numbers"),
    ("origin not numbers", '<origin xyz="0 0 0"', '<origin xyz="a b c"', "link 'base' <origin xyz>: expected 3"),
    ("negative mass", '<mass value="0.6"/>', '<mass value="-0.6"/>', "link 'base' <mass value>: expected a mass >= 0"),
    ("inertial without mass", '<mass value="0.6"/>', "", "link 'base' <inertial>: expected a <mass> element"),
    ("nan inertia", 'ixx="0.000545"', 'ixx="nan"', "link 'base' <inertia ixx>: expected a finite number"),
    ("nan damping", 'damping="0.01"', 'damping="nan"', "joint 'LF_coxa' <dynamics damping>: expected a finite"),
    ("zero sphere radius", '<sphere radius="0.01"/>', '<sphere radius="0"/>',
     "link 'LF_foot' <sphere radius>: expected a radius > 0, found '0'"),
    ("negative cylinder radius", '<cylinder radius="0.008"', '<cylinder radius="-0.008"',
     "link 'LF_tibia' <cylinder radius>: expected a radius > 0, found '-0.008'"),
    ("zero cylinder length", 'length="0.11"', 'length="0"', "link 'LF_tibia' <cylinder length>: expected a length > 0"),
    ("zero box size", '<box size="0.16 0.1 0.03"/>', '<box size="0.16 0 0.03"/>',
     "link 'base' <box size>: expected 3 sizes > 0, found '0.16 0 0.03'"),
    ("negative effort", 'effort="2.0"', 'effort="-2.0"', "joint 'LF_coxa' <limit effort>: expected an effort >= 0"),
    ("zero velocity limit", 'velocity="6.0"', 'velocity="0"',
     "joint 'LF_coxa' <limit velocity>: expected a velocity > 0"),
    ("lower above upper", 'lower="-1.3" upper="1.3"', 'lower="1.4" upper="1.3"',
     "joint 'LF_coxa' <limit lower>: expected lower <= upper (1.3), found '1.4'"),
    ("negative inertia", 'ixx="0.000545"', 'ixx="-0.000545"', "link 'base' <inertia ixx>: expected ixx >= 0"),
    ("inertia breaking the triangle inequality", 'izz="0.00178"', 'izz="0.01"',
     "link 'base' <inertia izz>: expected at most ixx + iyy (0.00187), as for any rigid body, found '0.01'"),
    ("a mass of a million tonnes", '<mass value="0.6"/>', '<mass value="1e9"/>',
     "link 'base' <mass value>: expected a magnitude at most 1,000,000, found '1e9'"),
    ("an rpy far beyond a turn", 'rpy="0 0 0"', 'rpy="0 0 1e7"',
     "link 'base' <origin rpy>: expected magnitudes at most 1,000,000, found '0 0 1e7'"),
    ("a mass with an underscore (Python reads 0_6 as 6)", '<mass value="0.6"/>', '<mass value="0_6"/>',
     "link 'base' <mass value>: expected a finite number, found '0_6'"),
    ("an xyz in Arabic-Indic digits", '<origin xyz="0 0 0"', '<origin xyz="0 0 \u0661"',
     "link 'base' <origin xyz>: expected 3 finite numbers"),
    ("two links of one name", '<link name="LF_foot">', '<link name="LF_tibia">',
     "link 'LF_tibia' <link name>: expected each link name once, found 'LF_tibia' twice"),
    ("two joints of one name", '<joint name="LF_femur"', '<joint name="LF_coxa"',
     "joint 'LF_coxa' <joint name>: expected each joint name once, found 'LF_coxa' twice"),
]


@pytest.mark.parametrize("label,text,replacement,expected", BROKEN_URDFS, ids=[c[0] for c in BROKEN_URDFS])
def test_a_broken_urdf_is_one_line_from_validate(tmp_path, label, text, replacement, expected):
    robots = SCENARIOS.parent / "robots"
    urdf = robots.joinpath("hexapod.urdf").read_text()
    assert text in urdf
    (tmp_path / "broken.urdf").write_text(urdf.replace(text, replacement, 1))
    code, out, err = legbot("validate", _scenario_on_urdf(tmp_path, "broken"))
    assert_one_line(code, err, f"{tmp_path / 'broken.urdf'}: {expected}")


def test_a_transmission_naming_a_joint_is_not_a_second_joint(tmp_path):
    urdf = (SCENARIOS.parent / "robots" / "hexapod.urdf").read_text()
    transmission = ('<transmission name="t"><joint name="LF_coxa"><hardwareInterface>Effort</hardwareInterface>'
                    '</joint></transmission>\n</robot>')
    (tmp_path / "ros.urdf").write_text(urdf.replace("</robot>", transmission))
    code, out, err = legbot("validate", _scenario_on_urdf(tmp_path, "ros"))
    assert code == 0, err


def test_a_urdf_that_is_a_fifo_is_one_line_not_a_hang(tmp_path):
    os.mkfifo(tmp_path / "fifo.urdf")
    code, out, err = legbot("validate", _scenario_on_urdf(tmp_path, "fifo"))
    assert_one_line(code, err, f"{tmp_path / 'fifo.urdf'}: cannot read the URDF: expected a regular file")


def _scenario_on_urdf(tmp_path, name):
    """A scenario on a copy of the hexapod card named ``name`` whose URDF is ``name``.urdf."""
    card = (SCENARIOS.parent / "robots" / "hexapod.yaml").read_text().replace("name: hexapod", f"name: {name}")
    (tmp_path / f"{name}.yaml").write_text(card.replace("urdf: hexapod.urdf", f"urdf: {name}.urdf"))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(MINIMAL.replace("{name: hexapod}", f"{{name: {tmp_path / f'{name}.yaml'}}}"))
    return scenario


LOG_PATHS = [
    ("a missing directory of /proc", "/proc/x.mcap",
     "--out /proc/x.mcap: cannot write files in the directory /proc (No such file or directory)"),
    ("a device", "/dev/full", "--out /dev/full: expected a regular file"),
    ("a FIFO (opening it would block)", "fifo.mcap", "fifo.mcap: expected a regular file"),
    ("a symlink loop", "loop.mcap", "loop.mcap: cannot write the log: Too many levels of symbolic links"),
    ("the scenario itself", "s.yaml", "s.yaml: the file exists and is not an MCAP log"),
    ("empty", "", "--out: expected a path, found an empty string"),
    ("a name longer than 255 bytes", "d" * 300 + ".mcap", "cannot write the log: File name too long"),
]


@pytest.mark.parametrize("label,out,expected", LOG_PATHS, ids=[c[0] for c in LOG_PATHS])
def test_a_log_that_cannot_be_written_is_one_line(tmp_path, label, out, expected):
    path = tmp_path / "s.yaml"
    path.write_text(MINIMAL)
    if out == "fifo.mcap":
        os.mkfifo(tmp_path / out)
    if out == "loop.mcap":
        os.symlink(out, tmp_path / out)
    code, stdout, err = legbot("run", path, "--quiet", "--out", out if out.startswith("/") or not out else tmp_path / out)
    assert_one_line(code, err, expected)
    assert stdout == ""


PLOTS = [
    ("a missing directory of /proc", lambda tmp: "/proc/x.png", "cannot write the file: No such file or directory"),
    ("a file as the directory", lambda tmp: tmp / "run.mcap" / "x.png", "cannot write the file: Not a directory"),
    ("no image extension", lambda tmp: tmp / "x.txt", "expected an image extension (avif, eps"),
    ("none at all (matplotlib would write x.png)", lambda tmp: tmp / "x", "expected an image extension (avif, eps"),
    ("a FIFO (opening it would block)", lambda tmp: _fifo(tmp / "f.png"), "expected a regular file"),
]


def _fifo(path):
    if not os.path.lexists(path):
        os.mkfifo(path)
    return path


@pytest.mark.parametrize("label,plot,expected", PLOTS, ids=[c[0] for c in PLOTS])
def test_a_plot_that_cannot_be_written_is_refused_before_the_metrics(tmp_path, label, plot, expected):
    write_run(tmp_path / "run.mcap")
    code, out, err = legbot("analyze", tmp_path / "run.mcap", "--plot", plot(tmp_path))
    assert_one_line(code, err, f"--plot {plot(tmp_path)}: {expected}")
    assert out == ""


def test_a_good_plot_path_is_left_as_it_was_by_the_check(tmp_path):
    from legbot.analysis.plot import check_plot_path

    check_plot_path(tmp_path / "new.png")
    (tmp_path / "old.png").write_bytes(b"old")
    check_plot_path(tmp_path / "old.png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.png"]
    assert (tmp_path / "old.png").read_bytes() == b"old"


AXES = {"controller.params.gait": "wave", "obstacle_field.density": "low", "height": "small", "distance": "1m",
        "controller.params.enabled": True}
ROW = {**AXES, "error": "", "status": "goal", "log": "a.mcap", "relative_error": 0.1, "final_error.distance_m": 0.1,
       "final_error.dx_m": 0.1, "final_error.dy_m": 0.0, "final_error.dyaw_deg": 1.0}
TABLE = {"name": "t", "suite": "s.yaml", "methods": ["walk"], "robots": ["hexapod"], "courses": ["flat"], "seeds": [1],
         "baseline": "walk", "paper_courses": {}, "descriptions": {},
         "cells": [{"method": "walk", "robot": "hexapod", "course": "flat", "reason": "cannot"}]}


METRICS = {"n": 1, "success_rate": 1.0, "time_to_goal_s": 9.0, "cost_of_transport": None, "final_error_m": 0.1,
           "falls": 0, "collisions": None, "step_time_s": None}


def without(mapping, key):
    return {k: v for k, v in mapping.items() if k != key}


#: (label, report, file, content: text, or None for a directory, what the line says after the file name)
REPORT_INPUTS = [
    ("summary not JSON", "hexapod", "summary.json", "{not json", "expected JSON as legbot writes it"),
    ("summary nested too deep", "hexapod", "summary.json", "[" * 100_000 + "]" * 100_000,
     "expected JSON as legbot writes it, found a value it cannot read (nested too deep)"),
    ("summary with a 5000-digit integer", "hexapod", "summary.json", '[{"a": 1' + "0" * 5000 + "}]",
     "expected JSON as legbot writes it, found a value it cannot read (Exceeds the limit (4300 digits)"),
    ("summary a mapping", "hexapod", "summary.json", '{"a": 1}', "the file: expected a list, found a mapping"),
    ("summary of numbers", "hexapod", "summary.json", "[1, 2, 3]", "0: expected a mapping, found an integer"),
    ("a row without relative_error", "hexapod", "summary.json", json.dumps([without(ROW, "relative_error")]),
     "0.relative_error: required field missing"),
    ("a row with a text error", "hexapod", "summary.json", json.dumps([{**ROW, "final_error.dx_m": "abc"}]),
     '0.final_error.dx_m: expected a number, found "abc"'),
    ("summary a directory", "hexapod", "summary.json", None,
     "cannot read the file: expected a regular file, found a directory"),
    ("cells not JSON", "benchmark", "cells.json", "{not json", "expected JSON as legbot writes it"),
    ("cells a directory (it said: no cells.json)", "benchmark", "cells.json", None,
     "cannot read the file: expected a regular file, found a directory"),
    ("cells a list", "benchmark", "cells.json", "[1]", "the file: expected a mapping, found a list"),
    ("cells empty", "benchmark", "cells.json", "{}", "name: required field missing"),
    ("a cell without reason", "benchmark", "cells.json",
     json.dumps({**TABLE, "cells": [without(TABLE["cells"][0], "reason")]}), "cells.0.reason: required field missing"),
    ("a missing cell", "benchmark", "cells.json", json.dumps({**TABLE, "cells": []}),
     "cells: expected a cell for method, robot and course ('walk', 'hexapod', 'flat')"),
    ("metrics of text", "benchmark", "cells.json", json.dumps({**TABLE, "cells": [
        {**TABLE["cells"][0], "reason": None, "metrics": "x"}]}), "cells.0.metrics: expected a mapping or null"),
    ("no methods", "benchmark", "cells.json", json.dumps({**TABLE, "methods": [], "cells": []}),
     "methods: expected a non-empty list, as a suite has, found []"),
    ("no courses", "benchmark", "cells.json", json.dumps({**TABLE, "courses": [], "cells": []}),
     "courses: expected a non-empty list"),
    ("a method twice", "benchmark", "cells.json", json.dumps({**TABLE, "methods": ["walk", "walk"]}),
     'methods: expected each name once, found ["walk", "walk"]'),
    ("a method not a name", "benchmark", "cells.json", json.dumps({**TABLE, "methods": [["walk"]]}),
     'methods.0: expected a string, found ["walk"]'),
    ("an unknown baseline", "benchmark", "cells.json", json.dumps({**TABLE, "baseline": "wlak"}),
     "baseline: expected 'walk' or one of the methods (walk), found \"wlak\""),
    # fuzz4: each of these made a report with exit 0: of nothing, of the last of two cells, of a NaN or
    # negative success rate (tables, ranking and heat maps), or linking a log outside the directory
    ("an empty summary", "hexapod", "summary.json", "[]",
     "expected the runs of a sweep of scenarios/hexapod/sweep.yaml, found none"),
    ("a cell twice", "benchmark", "cells.json", json.dumps({**TABLE, "cells": TABLE["cells"] * 2}),
     "cells: expected one cell per method, robot and course, found ('walk', 'hexapod', 'flat') twice"),
    ("a NaN success rate", "benchmark", "cells.json", json.dumps({**TABLE, "cells": [
        {**TABLE["cells"][0], "reason": None, "metrics": {**METRICS, "success_rate": math.nan}}]}),
     "cells.0.metrics: expected n >= 0 and a success_rate from 0 to 1, found n 1 and success_rate nan"),
    ("a success rate of -5", "benchmark", "cells.json", json.dumps({**TABLE, "cells": [
        {**TABLE["cells"][0], "reason": None, "metrics": {**METRICS, "success_rate": -5}}]}),
     "cells.0.metrics: expected n >= 0 and a success_rate from 0 to 1, found n 1 and success_rate -5"),
    ("a log outside the directory", "benchmark", "cells.json", json.dumps({**TABLE, "cells": [
        {**TABLE["cells"][0], "reason": None, "representative_log": "../../etc/passwd"}]}),
     'cells.0.representative_log: expected the name of a log in the directory, found "../../etc/passwd"'),
]


@pytest.mark.parametrize("label,paper,name,content,expected", REPORT_INPUTS, ids=[c[0] for c in REPORT_INPUTS])
def test_a_malformed_report_input_is_one_line(tmp_path, label, paper, name, content, expected):
    source = tmp_path / "in" / name
    source.parent.mkdir()
    source.mkdir() if content is None else source.write_text(content)
    code, out, err = legbot("report", paper, source.parent, "--out", tmp_path / "out")
    assert_one_line(code, err, f"{source}: {expected}")


#: a wall_seconds file (make writes it) of anything but whole seconds was a ValueError traceback
@pytest.mark.parametrize("wall", ["1e3", "abc", "-5", "\u0661\u0662", ""], ids=["float", "text", "negative", "arabic digits",
                                                                         "empty"])
@pytest.mark.parametrize("paper,name,content", [("hexapod", "summary.json", json.dumps([ROW])),
                                                ("benchmark", "cells.json", json.dumps(TABLE))],
                         ids=["hexapod", "benchmark"])
def test_a_wall_time_that_is_not_whole_seconds_is_one_line(tmp_path, paper, name, content, wall):
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / name).write_text(content)
    (tmp_path / "in" / "wall_seconds").write_text(wall + "\n")
    code, out, err = legbot("report", paper, tmp_path / "in", "--out", tmp_path / "out")
    assert_one_line(code, err, f"{tmp_path / 'in' / 'wall_seconds'}: expected the sweep's wall time as whole seconds")


def test_a_wall_time_in_whole_seconds_is_reported(tmp_path):
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "cells.json").write_text(json.dumps(TABLE))
    (tmp_path / "in" / "wall_seconds").write_text("2400\n")
    code, out, err = legbot("report", "benchmark", tmp_path / "in", "--out", tmp_path / "out")
    assert code == 0, err
    assert "; 2400 s wall time." in (tmp_path / "out" / "report.md").read_text()


#: fuzz3: a summary.json that is a FIFO blocked the report (and train-error-model) for ever, one that
#: is a symlink to /dev/zero was read without end.
SPECIAL_SUMMARIES = [("a FIFO", os.mkfifo), ("/dev/zero", lambda path: os.symlink("/dev/zero", path))]


@pytest.mark.parametrize("command", [["report", "hexapod"], ["train-error-model"]], ids=["report", "train"])
@pytest.mark.parametrize("label,make", SPECIAL_SUMMARIES, ids=[c[0] for c in SPECIAL_SUMMARIES])
def test_a_summary_that_is_not_a_regular_file_is_one_line_not_a_hang(tmp_path, command, label, make):
    make(tmp_path / "summary.json")
    code, out, err = legbot(*command, tmp_path, "--out", tmp_path / "out", timeout=30)
    assert_one_line(code, err, f"{tmp_path / 'summary.json'}: cannot read the file: expected a regular file")


def test_a_well_formed_cells_table_loads(tmp_path):
    from legbot.reports.benchmark import load_table

    (tmp_path / "cells.json").write_text(json.dumps(TABLE))
    assert load_table(tmp_path / "cells.json") == TABLE


def test_a_suite_without_the_baseline_still_loads(tmp_path):
    from legbot.reports.benchmark import load_table

    table = {**TABLE, "methods": ["tactile"], "cells": [{**TABLE["cells"][0], "method": "tactile"}]}
    (tmp_path / "cells.json").write_text(json.dumps(table))
    assert load_table(tmp_path / "cells.json")["baseline"] == "walk"


REPORT_OUTS = [
    ("under /proc", lambda tmp: "/proc/xx", "--out /proc/xx: cannot create the directory"),
    ("under a file", lambda tmp: tmp / "run.mcap" / "sub", "cannot create the directory"),
    ("report.md a directory", lambda tmp: tmp / "out", "out/report.md: expected a regular file, found a directory"),
]


def write_titan8_run(path):
    """write_run's log, recorded as a run of controller titan8 (the titan8 report reads only those)."""
    import test_analysis

    with pytest.MonkeyPatch.context() as patch:
        patch.setitem(test_analysis.METADATA, "scenario_yaml", "name: straight\ncontroller: {name: titan8}\n")
        write_run(path)


@pytest.mark.parametrize("label,out,expected", REPORT_OUTS, ids=[c[0] for c in REPORT_OUTS])
def test_a_report_that_cannot_be_written_is_one_line(tmp_path, label, out, expected):
    (tmp_path / "logs").mkdir()
    write_titan8_run(tmp_path / "logs" / "run.mcap")
    write_run(tmp_path / "run.mcap")
    (tmp_path / "out" / "report.md").mkdir(parents=True)
    code, stdout, err = legbot("report", "titan8", tmp_path / "logs", "--out", out(tmp_path))
    assert_one_line(code, err, expected)


#: fuzz3 F6: a directory of another paper's logs gave a centauro report of "paper's plans: yes" (exit 0);
#: fuzz4: and a titan8 report of "0 titan8 experiment runs", a hyq report of the hexapod's runs
@pytest.mark.parametrize("paper,wanted", [("centauro", "controller centauro"), ("aquro", "robot aquro"),
                                          ("titan8", "controller titan8"), ("hyq", "controller hyq")])
def test_a_report_of_another_papers_logs_is_one_line(tmp_path, paper, wanted):
    (tmp_path / "logs").mkdir()
    write_run(tmp_path / "logs" / "run.mcap")
    code, out, err = legbot("report", paper, tmp_path / "logs", "--out", tmp_path / "out")
    assert_one_line(code, err, f"{tmp_path / 'logs'}: 1 .mcap log, none of {wanted}")
    assert not (tmp_path / "out" / "report.md").exists()


def test_titan8_report_of_only_unreadable_logs_is_exit_2(tmp_path):
    (tmp_path / "a.mcap").write_bytes(bytes(range(256)) * 12)
    code, out, err = legbot("report", "titan8", tmp_path, "--out", tmp_path / "out")
    assert_one_line(code, err, f"{tmp_path / 'a.mcap'}: not an MCAP file")


SCENARIO_YAMLS = [
    ("bad YAML", "a: [1, 2", "expected the run's scenario as YAML, found a value it cannot read (ParserError)"),
    ("a python tag", 'a: !!python/object/apply:os.system ["echo PWNED"]',
     "found a value it cannot read (ConstructorError)"),
    ("an integer of 5000 digits", "seed: 1" + "0" * 5000, "found a value it cannot read (ValueError)"),
    ("a list", "- 1\n- 2\n", "expected a mapping of scenario fields, found list"),
]


@pytest.mark.parametrize("label,text,expected", SCENARIO_YAMLS, ids=[c[0] for c in SCENARIO_YAMLS])
def test_a_log_whose_scenario_is_not_a_yaml_mapping_is_one_line(tmp_path, monkeypatch, label, text, expected):
    import test_analysis
    from legbot.errors import UserError
    from legbot.recording.reader import LogReader

    monkeypatch.setattr(test_analysis, "METADATA", {**test_analysis.METADATA, "scenario_yaml": text})
    write_run(tmp_path / "run.mcap")
    with pytest.raises(UserError) as caught:
        LogReader(tmp_path / "run.mcap").scenario()
    [line] = caught.value.problems
    assert line.startswith(f"{tmp_path / 'run.mcap'}: metadata scenario_yaml: ") and line.endswith(expected)


LOGS = [
    ("a symlink loop", lambda tmp: (tmp / "loop.mcap").symlink_to("loop.mcap") or tmp / "loop.mcap",
     "cannot open the log: Too many levels of symbolic links"),
    ("a name longer than 255 bytes", lambda tmp: tmp / ("d" * 300 + ".mcap"), "cannot open the log: File name too long"),
    ("a final status that is a number", lambda tmp: write_run(tmp / "run.mcap", final_status=5) or tmp / "run.mcap",
     "/run/status: status: expected one of running, goal, finished, timeout, fall, stuck, interrupted, error, "
     "found 5"),
]


@pytest.mark.parametrize("label,make,expected", LOGS, ids=[c[0] for c in LOGS])
def test_a_log_path_or_status_that_is_wrong_is_one_line(tmp_path, label, make, expected):
    path = make(tmp_path)
    code, out, err = legbot("analyze", path)
    assert_one_line(code, err, f"{path}: {expected}")


@pytest.mark.parametrize("fill", [b"\x00", b"\xff"], ids=["zeros", "0xff"])
def test_a_log_damaged_in_the_middle_is_one_warning_line(tmp_path, fill):
    path = tmp_path / "run.mcap"  # fuzz3: each of the reader's two passes gave its own "incomplete" line
    write_run(path, chunk_size=2048, n=2000)
    data = bytearray(path.read_bytes())
    data[len(data) // 2:len(data) // 2 + 300] = fill * 300
    path.write_bytes(bytes(data))
    code, out, err = legbot("analyze", path)
    lines = err.strip().splitlines()
    assert code == 0 and len(lines) == 1 and lines[0].startswith(f"warning: {path}: log is incomplete"), lines


@pytest.mark.parametrize("overrides", ["{not json", "[" * 100_000, "[1, 2]", '{"seed": 1' + "0" * 5000 + "}"])
def test_a_log_whose_sweep_overrides_are_not_a_mapping_is_one_line(tmp_path, monkeypatch, overrides):
    import test_analysis
    from legbot.analysis.analyze import analyze
    from legbot.errors import UserError

    monkeypatch.setattr(test_analysis, "METADATA", {**test_analysis.METADATA, "sweep_overrides": overrides})
    write_run(tmp_path / "run.mcap")
    with pytest.raises(UserError) as caught:
        analyze(tmp_path / "run.mcap")
    assert caught.value.problems == [f"{tmp_path / 'run.mcap'}: metadata sweep_overrides: expected a JSON mapping "
                                     f"of --set values as legbot sweep writes it"]


@pytest.mark.parametrize("t", [None, "zero", float("nan"), True])
def test_a_decision_whose_time_is_not_a_number_is_one_line(tmp_path, monkeypatch, t):
    from legbot.recording import channels
    from legbot.recording.writer import Recorder

    original = Recorder.json

    def forged(self, topic, time, payload):
        if topic == channels.DECISIONS.topic:
            payload = {**payload, "t": t}
        return original(self, topic, time, payload)

    monkeypatch.setattr(Recorder, "json", forged)
    write_run(tmp_path / "run.mcap")
    code, out, err = legbot("analyze", tmp_path / "run.mcap")
    assert_one_line(code, err, f"{tmp_path / 'run.mcap'}: /controller/decisions: t: expected a finite number")


#: fuzz3: training options that gave a traceback (a negative or 65-bit seed), grew memory without
#: end (a billion patterns), or wrote beside a file that is not a weights file (numpy appends
#: .npz to any --out, and the accuracies went to --out's name with .json: /etc/passwd.json).
TRAINING_OPTIONS = [
    ("foothold seed -1", ["train-foothold-classifier", "--seed", "-1"], "--seed: expected an integer from 0"),
    ("foothold seed 2**64", ["train-foothold-classifier", "--seed", str(2**64)], "--seed: expected an integer from 0"),
    ("a billion patterns", ["train-foothold-classifier", "--patterns", "1000000000"],
     "--patterns 1000000000, --holdout 11, --samples 100: 200,000,001,100 heightmaps to render"),
    ("a billion samples", ["train-foothold-classifier", "--samples", "1000000000"], "expected at most 200,000"),
    ("an --out not .npz", ["train-foothold-classifier", "--out", "{tmp}/notes.yaml"],
     "--out {tmp}/notes.yaml: expected a file name ending in .npz"),
    ("error model epochs 0", ["train-error-model", "{tmp}", "--epochs", "0"], "--epochs: expected a positive number"),
    ("error model seed 2**64", ["train-error-model", "{tmp}", "--seed", str(2**64)],
     "--seed: expected an integer from 0 to 2**64 - 1"),
]


@pytest.mark.parametrize("label,args,expected", TRAINING_OPTIONS, ids=[c[0] for c in TRAINING_OPTIONS])
def test_a_bad_training_option_is_one_line_at_once(tmp_path, label, args, expected):
    (tmp_path / "notes.yaml").write_text("mine\n")
    args = [arg.format(tmp=tmp_path) for arg in args]
    if args[0] == "train-foothold-classifier" and "--out" not in args:
        args += ["--out", str(tmp_path / "w.npz")]
    code, out, err = legbot(*args, timeout=30)
    assert_one_line(code, err, expected.format(tmp=tmp_path))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.yaml"]


def fifo(path):
    path.parent.mkdir(parents=True, exist_ok=True)
    os.mkfifo(path)


def directory(path):
    path.mkdir(parents=True)


#: fuzz4: an output file that is a FIFO blocked the command for ever after its work; one that is
#: a directory, or an output under /proc, was a traceback after it (train-error-model trains first)
OUTPUTS = [
    ("foothold weights a FIFO", ["train-foothold-classifier", "--out", "{tmp}/w.npz"], "w.npz", fifo,
     "--out {tmp}/w.npz: {tmp}/w.npz: expected a regular file"),
    ("foothold accuracies a directory", ["train-foothold-classifier", "--out", "{tmp}/w.npz"], "w.json", directory,
     "--out {tmp}/w.npz: {tmp}/w.json: expected a regular file, found a directory"),
    ("foothold weights under /proc", ["train-foothold-classifier", "--out", "/proc/w.npz"], None, None,
     "--out /proc/w.npz: cannot write files in the directory /proc (No such file or directory)"),
    ("error model weights a directory", ["train-error-model", "{tmp}", "--out", "{tmp}/learned"],
     "learned/error_model.pt", directory,
     "--out {tmp}/learned: {tmp}/learned/error_model.pt: expected a regular file, found a directory"),
    ("error model report a FIFO", ["train-error-model", "{tmp}"], "learned/report.md", fifo,
     "--out {tmp}/learned: {tmp}/learned/report.md: expected a regular file"),
    ("error model under /proc", ["train-error-model", "{tmp}", "--out", "/proc/learned"], None, None,
     "--out /proc/learned: cannot create the directory /proc/learned"),
    ("report.md a FIFO", ["report", "benchmark", "{tmp}", "--out", "{tmp}/out"], "out/report.md", fifo,
     "--out {tmp}/out: {tmp}/out/report.md: expected a regular file"),
]


@pytest.mark.parametrize("label,args,name,make,expected", OUTPUTS, ids=[c[0] for c in OUTPUTS])
def test_an_output_that_cannot_be_written_is_one_line_before_the_work(tmp_path, label, args, name, make, expected):
    (tmp_path / "cells.json").write_text(json.dumps(TABLE))
    if make is not None:
        make(tmp_path / name)
    args = [arg.format(tmp=tmp_path) for arg in args]
    extra = ["--patterns", "1", "--holdout", "1", "--samples", "1"] if args[0] == "train-foothold-classifier" else []
    code, out, err = legbot(*args, *extra, timeout=30)
    assert_one_line(code, err, expected.format(tmp=tmp_path))


def test_train_error_model_of_only_bad_logs_names_each_once(tmp_path):
    (tmp_path / "d.mcap").write_bytes(b"")
    code, out, err = legbot("train-error-model", tmp_path)
    assert_one_line(code, err, f"{tmp_path}: no usable runs for training ({tmp_path / 'd.mcap'}: the file is empty")
    assert err.count(str(tmp_path / "d.mcap")) == 1, err


def test_train_error_model_of_an_empty_summary_says_so(tmp_path):
    (tmp_path / "summary.json").write_text("[]")  # fuzz4: it said "no usable runs for training ()"
    code, out, err = legbot("train-error-model", tmp_path)
    assert_one_line(code, err, f"{tmp_path}: no usable runs for training (none listed)")
