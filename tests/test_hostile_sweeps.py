"""Hostile and unusual sweep and benchmark input: refused with one line naming the file and the
field (exit 2) before the first run, never a traceback or a sweep of failed runs; and valid
values that used to be lost on the way to a run (floats in exponent form) reach it exactly."""

import json
import math
import os
import shutil
import subprocess
import sys

import pytest
import yaml

from legbot.benchmark.courses import load_course
from legbot.benchmark.suite import load_suite
from legbot.errors import UserError
from legbot.recording.reader import LogReader
from legbot.scenario import load_scenario, parse_override
from legbot.sweep import check_runs, load_sweep, plan_runs, run_is_done, run_sweep, set_arg
from legbot.sweep_analysis import analysis_path, log_stamp

from conftest import ROOT as REPO, SCENARIOS

BASE = ("name: ok\nseed: 0\nduration_s: 0.5\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
        "controller: {name: walk, rate_hz: 120, params: {gait: wave}}\n"
        "sensors:\n  - {name: pose, type: body_pose, rate_hz: 60}\n")


def legbot(*args, timeout=120):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *args], capture_output=True, text=True,
                          timeout=timeout)
    return done.returncode, done.stdout, done.stderr


def one_line_exit_2(args, expected):
    """Run the CLI; check exit 2, one stderr line (no traceback) holding every ``expected``."""
    code, _, err = legbot(*args)
    lines = err.strip().splitlines()
    assert code == 2 and "Traceback" not in err, err
    assert len(lines) == 1, lines
    assert all(text in lines[0] for text in expected), lines
    return lines[0]


@pytest.fixture
def base(tmp_path):
    path = tmp_path / "base.yaml"
    path.write_text(BASE)
    return path


# 23: every float (and string) a sweep sets reaches the run as --set would give it.

ROUND_TRIP = [1.0e-5, -2.5e-7, 1e-4, 9.999e-5, 1e16, 1.5e16, -1e300, 5e-324, 2.2250738585072014e-308, 0.1,
              1 / 3, 123456789.123456789, 0.0, -0.0, math.inf, -math.inf, 7, -3, 10**30, True, None, "",
              "1e-05", "yes", "null", "caf\u00e9", "\U0001f600 ok", "a\x85b\x80", 'tab\t"q\\',
              [1.0e-5, [2e20, {"a": 1e-9, "\U0001f600": "v"}]]]


@pytest.mark.parametrize("value", ROUND_TRIP, ids=[repr(v)[:30] for v in ROUND_TRIP])
def test_a_set_arg_reads_back_as_the_same_value(value):
    key, back = parse_override(set_arg("description", value))
    assert key == "description"
    assert back == value and type(back) is type(value)
    if isinstance(value, float):
        assert math.copysign(1, back) == math.copysign(1, value)


def test_nan_reads_back_as_nan():
    assert math.isnan(parse_override(set_arg("x", math.nan))[1])


def test_exponent_floats_reach_the_run_as_with_set(tmp_path, base):
    path = tmp_path / "sweep.yaml"
    path.write_text("base: base.yaml\nset:\n  termination.stuck_min_progress_m: 1.0e-5\n"
                    "grid:\n  goal.tolerance_m: [0.05, 1.0e-5]\n  goal.position: [[1.0e-7, -2.5e+2]]\n")
    sweep = load_sweep(path)
    runs = plan_runs(sweep, tmp_path / "out")
    assert [run.label for run in runs] == ["tolerance_m=0.05-position=_1e-07__-250.0_-seed0",
                                           "tolerance_m=1e-05-position=_1e-07__-250.0_-seed0"]
    check_runs(sweep, runs)
    by_set = load_scenario(base, ["termination.stuck_min_progress_m=1.0e-5", "goal.tolerance_m=1.0e-5",
                                  "goal.position=[1.0e-7, -2.5e+2]"], seed=0)
    scenario = sweep.scenario_of(runs[1])
    assert scenario.termination == by_set.termination and scenario.goal == by_set.goal
    assert scenario.termination.stuck_min_progress_m == 1e-5 and scenario.goal.position == (1e-7, -250.0)


# 9: values YAML reads but a --set string cannot carry.

@pytest.mark.parametrize("text,expected", [
    ("grid:\n  description: [2001-12-14]\n", "sweep.yaml:3: grid: description: expected numbers, strings, "
                                            "booleans, null, lists and mappings, found a YAML date value"),
    ("set: {description: 2001-12-14}\n", "sweep.yaml:2: set: description: expected numbers"),
    ("set: {description: 2001-12-14 10:00:00}\n", "set: description: expected numbers, strings, booleans, "
                                                 "null, lists and mappings, found a YAML datetime value"),
    ("grid:\n  description: [!!binary aGVsbG8=]\n", "sweep.yaml:3: grid: description: expected numbers, "
                                                   "strings, booleans, null, lists and mappings, found a YAML "
                                                   "bytes value"),
    ("grid:\n  d:\n    - {name: a, set: {description: [1, !!binary aGVsbG8=]}}\n", "sweep.yaml:4: grid: d: expected"),

    # fuzz3: `seeds` replaced these without a word: two runs labelled seed=1 and seed=2 both ran seed 0
    ("grid:\n  seed: [1, 2]\n", "sweep.yaml:3: grid: seed: sets seed, which every run takes from `seeds` instead"),
    ("set: {seed: 5}\n", "sweep.yaml:2: set: seed: sets seed, which every run takes from `seeds`"),
    ("grid:\n  s:\n    - {name: a, set: {seed: 1}}\n    - {name: b, set: {seed: 2}}\n", "sweep.yaml:4: grid: s: sets seed"),
])
def test_a_value_json_cannot_hold_is_one_line(tmp_path, base, text, expected):
    path = tmp_path / "sweep.yaml"
    path.write_text("base: base.yaml\n" + text)
    one_line_exit_2(["sweep", str(path), "--out", str(tmp_path / "out")], [expected])
    assert not (tmp_path / "out").exists()


# 19: what `legbot run` would refuse is found before the first run.

def broken_card(tmp_path):
    """A copy of the hexapod card whose URDF lost one joint's <parent>."""
    urdf = (REPO / "robots" / "hexapod.urdf").read_text()
    start = urdf.index("<parent ")
    (tmp_path / "broken.urdf").write_text(urdf[:start] + urdf[urdf.index("/>", start) + 2:])
    card = yaml.safe_load((REPO / "robots" / "hexapod.yaml").read_text())
    card.update(name="broken", urdf="broken.urdf")
    (tmp_path / "broken.yaml").write_text(yaml.safe_dump(card, sort_keys=False))
    return tmp_path / "broken.yaml"


@pytest.mark.parametrize("text,expected", [
    ("grid:\n  sensors.0.link: [base, nolink]\n", ["sweep.yaml:4: grid: sensors.0.link: robot has no link 'nolink'"]),
    ("set:\n  sensors: [{name: pose, type: body_pose, link: nolink}]\n",
     ["sweep.yaml:3: set: sensors.0.link: robot has no link 'nolink'"]),
    ("set:\n  obstacle_field: {density: low, height: small, obstacle_length_m: [0.5, 0.01]}\n",
     ["sweep.yaml:3: set: obstacle_field: obstacle_length_m: expected a range [min, max] with min <= max"]),
    ("set:\n  obstacle_field: {density: low, height: small, obstacle_length_m: [1.0e-9, 1.0e-9]}\n",
     ["sweep.yaml:3: set: obstacle_field"]),
    ("set:\n  robot.name: broken.yaml\n", ["sweep.yaml: base: "]),
    ("grid:\n  robot.name: [hexapod, broken.yaml]\n", ["sweep.yaml: run name=broken.yaml-seed0: "]),
])
def test_what_run_would_refuse_is_one_line_before_the_first_run(tmp_path, base, text, expected):
    broken_card(tmp_path)
    path = tmp_path / "sweep.yaml"
    path.write_text("base: base.yaml\nseeds: [0, 1]\n" + text if text.startswith("grid") else
                    "base: base.yaml\n" + text)
    one_line_exit_2(["sweep", str(path), "--out", str(tmp_path / "out")], [f"error: {tmp_path}/", *expected])
    assert not (tmp_path / "out").exists()


def test_the_check_runs_once_per_grid_point_not_per_run(monkeypatch):
    import legbot.preflight

    calls = []
    monkeypatch.setattr(legbot.preflight, "check_runnable", calls.append)
    sweep = load_sweep(SCENARIOS / "hexapod" / "sweep.yaml")
    runs = plan_runs(sweep, "/nonexistent")
    check_runs(sweep, runs)
    assert len(runs) == 288 and len(calls) == 32  # 9 seeds per grid point


# 17: a kept analysis that is valid JSON of the wrong shape counts as absent.

@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """One tiny sweep run (0.5 s simulated) with an exponent-form float: (sweep, out dir)."""
    root = tmp_path_factory.mktemp("swept")
    (root / "base.yaml").write_text(BASE)
    path = root / "sweep.yaml"
    path.write_text("base: base.yaml\nset: {termination.stuck_min_progress_m: 1.0e-5}\n")
    sweep = load_sweep(path)
    run_sweep(sweep, root / "out", jobs=1)
    return sweep, root / "out"


def test_the_tiny_run_recorded_the_exponent_float(swept):
    _, out = swept
    log = out / "base-seed0.mcap"
    assert LogReader(log).scenario()["termination"]["stuck_min_progress_m"] == 1e-5


@pytest.mark.parametrize("analysis", [{"complete": True}, [1], "x", None, {"status": "timeout"}, 5])
def test_a_tampered_analysis_file_is_analysed_again(swept, analysis):
    sweep, out = swept
    log = out / "base-seed0.mcap"
    kept = analysis_path(log)
    kept.write_text(json.dumps({**log_stamp(log), "analysis": analysis}))
    assert run_is_done(log)  # re-analysed: the log is complete
    assert json.loads(kept.read_text())["analysis"]["status"] == "timeout"
    kept.write_text(json.dumps({**log_stamp(log), "analysis": analysis}))
    rows = run_sweep(sweep, out, jobs=1)
    assert [row["status"] for row in rows] == ["timeout"] and not rows[0]["error"]


def test_a_dropped_log_with_a_tampered_analysis_is_not_done(swept, tmp_path):
    _, out = swept
    log = tmp_path / "gone.mcap"
    analysis_path(log).write_text(json.dumps({"log_dropped": True, "analysis": {"complete": True}}))
    assert not run_is_done(log)


# 15: --out that cannot be written is refused before the first run.

def test_an_unwritable_out_directory_is_one_line_before_the_first_run(tmp_path, base):
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(0o500)
    immutable = os.geteuid() == 0 and subprocess.run(["chattr", "+i", str(out)], capture_output=True).returncode == 0
    try:
        if os.access(out, os.W_OK) and not immutable:
            pytest.skip("cannot make a directory read-only here")
        path = tmp_path / "sweep.yaml"
        path.write_text("base: base.yaml\n")
        one_line_exit_2(["sweep", str(path), "--out", str(out)], [f"--out {out}: cannot write files in the directory"])
        assert not list(out.iterdir())
    finally:
        if immutable:
            subprocess.run(["chattr", "-i", str(out)], check=True)
        out.chmod(0o700)


# 26 and 4: benchmark suite and course mistakes name the file and the field.

SUITE = ("name: bq\nmethods: [walk]\nrobots: [hexapod]\ncourses: [flat]\nseeds: [1]\ngoal_scale: 0.1\n"
         "duration: {factor: 1.0, min_s: 0.5, max_s: 0.5}\n")


def course(name, body):
    return f"name: {name}\nunits: {{height: standing_height, length: stance_length}}\n" \
           f"goal: {{distance: 1.0, tolerance: 0.4}}\n{body}"


@pytest.mark.parametrize("suite,courses,expected", [
    (SUITE.replace("name: bq", "name: " + "n" * 250), {}, ["suite.yaml:1: name: too long", "of 271 characters"]),
    (SUITE.replace("name: bq", "name: ../evil"), {}, ["suite.yaml:1: name: expected letters, digits",
                                                       "found '../evil'"]),
    (SUITE + "recording: {bogus: 1}\n", {}, ["suite.yaml:8: recording.bogus: unknown key 'bogus'"]),
    (SUITE + "recording: {jpeg_quality: 500}\n", {}, ["suite.yaml:8: recording.jpeg_quality: "]),
    # fuzz3: a misspelt sensor type capped no sensor, without a word
    (SUITE + "max_rate_hz: {camra: 2}\n", {}, ["suite.yaml:8: max_rate_hz: unknown sensor type 'camra' (did you "
                                               "mean 'camera'?); expected one of body_pose, camera"]),
    (SUITE.replace("[flat]", "[tiny]"), {"tiny": course("tiny", "obstacles:\n  - {type: box, at: 0.5, "
                                                                "size: [1.0e-9, 1.0e-9, 1.0e-9]}\n")},
     ["courses/tiny.yaml: obstacles.0.size: expected a value > 0 m, found 0.0 (as laid out for robot hexapod)"]),
    (SUITE.replace("[flat]", "[zero]"), {"zero": course("zero", "scattered: {start: 0.2, length: 1.0, width: 1.0, "
                                                                "spacing: [0.0, null], height: [0.32, 0.53], "
                                                                "obstacle_length: [0.08, 0.12], "
                                                                "obstacle_width: [0.12, 0.38]}\n")},
     ["courses/zero.yaml:4: scattered: can place up to 4,000 obstacles", "expected at most 500"]),
    (SUITE.replace("[flat]", "[many]"), {"many": course("many", "scattered: {start: 0.2, length: 1.0, width: 1.0, "
                                                                "spacing: [0.1, null], height: [0.32, 0.53], "
                                                                "obstacle_length: [0.08, 0.12], "
                                                                "obstacle_width: [0.12, 0.38], "
                                                                "attempts: 9223372036854775807}\n")},
     ["courses/many.yaml:4: scattered.attempts: "]),
    # fuzz4: a goal within its tolerance of the start counted every run a success at t = 0
    (SUITE.replace("goal_scale: 0.1", "goal_scale: 0.001"), {},
     ["suite.yaml: goal_scale: expected a goal farther from the start than its tolerance, found 0.0013 m from the start "
      "with a tolerance of 0.104 m (robot hexapod): every run would succeed at once"]),
    (SUITE.replace("goal_scale: 0.1", "goal_scale: 1.0").replace("[flat]", "[near]"),
     {"near": "name: near\nunits: {height: standing_height, length: stance_length}\n"
              "goal: {distance: 0.3, tolerance: 0.4}\n"},
     ["courses/near.yaml: goal: expected a goal farther from the start than its tolerance"]),
])
def test_benchmark_mistakes_name_the_file_and_field(tmp_path, suite, courses, expected):
    shutil.copytree(REPO / "scenarios" / "benchmark" / "courses", tmp_path / "courses")
    for name, text in courses.items():
        (tmp_path / "courses" / f"{name}.yaml").write_text(text)
    path = tmp_path / "suite.yaml"
    path.write_text(suite)
    one_line_exit_2(["benchmark", str(path), "--out", str(tmp_path / "out")], [f"{tmp_path}/", *expected])
    assert not list((tmp_path / "out").glob("*.mcap"))


SEEDS = "seeds: [" + ", ".join(str(seed) for seed in range(8400)) + "]"

#: fuzz4: suite values that were ignored or taken as NaN without a word, or a traceback
SUITE_MISTAKES = [
    ("units_m with scale relative (it was ignored)", SUITE + "units_m: 0.5\n",
     "suite.yaml:8: units_m: expected no units_m with scale relative (it sizes each course to each robot), "
     "found 0.5; set scale: absolute to play the courses in metres"),
    ("a NaN units_m (every course laid out at NaN)", SUITE + "scale: absolute\nunits_m: .nan\n",
     "suite.yaml:9: units_m: expected metres > 0, found nan"),
    ("a NaN rate cap (no cap)", SUITE + "max_rate_hz: {camera: .nan}\n",
     "suite.yaml:8: max_rate_hz: camera: expected a finite rate in Hz >= 1e-05 (one per 100,000 s, the longest "
     "run), found nan"),
    ("an infinite rate cap", SUITE + "max_rate_hz: {camera: .inf}\n", "suite.yaml:8: max_rate_hz: camera: "),
    ("a courses_dir that is a file", SUITE + "courses_dir: suite.yaml\n",
     "suite.yaml:8: courses_dir: expected a directory of course files, found 'suite.yaml' (not a directory: "),
    ("a NUL byte in courses_dir (a traceback)", SUITE + 'courses_dir: "a\\0b"\n',
     "suite.yaml:8: courses_dir: expected a directory of course files, found 'a\\x00b' (embedded null byte)"),
    ("a symlink loop as courses_dir (a traceback)", SUITE + "courses_dir: loop\n",
     "suite.yaml:8: courses_dir: expected a directory of course files, found 'loop' (Symlink loop from "),
    ("a course file that is a FIFO (it was 'file not found')", SUITE.replace("[flat]", "[fifo]"),
     "suite.yaml:4: courses: course 'fifo': expected a regular file: "),
    ("more runs than a sweep may have (planning them took hours)",
     SUITE.replace("[walk]", "[walk, tactile]").replace("[hexapod]", "[hexapod, titan8]")
     .replace("[flat]", "[flat, scattered, low-bar]").replace("seeds: [1]", SEEDS),
     "suite.yaml:5: seeds: expected at most 100,000 runs (methods x robots x courses x seeds), found 100,800"),
]


@pytest.mark.parametrize("label,text,expected", SUITE_MISTAKES, ids=[case[0] for case in SUITE_MISTAKES])
def test_suite_mistakes_are_one_line(tmp_path, label, text, expected):
    shutil.copytree(REPO / "scenarios" / "benchmark" / "courses", tmp_path / "courses")
    os.mkfifo(tmp_path / "courses" / "fifo.yaml")
    (tmp_path / "loop").symlink_to("loop")
    path = tmp_path / "suite.yaml"
    path.write_text(text)
    with pytest.raises(UserError) as caught:
        load_suite(path)
    assert len(caught.value.problems) == 1 and caught.value.problems[0].startswith(f"{tmp_path}/{expected}"), \
        caught.value.problems


def test_a_negative_spacing_is_named_as_such(tmp_path):
    path = tmp_path / "neg.yaml"  # fuzz3: it was "can place up to 4,000 obstacles (spacing min -0.5 ...)"
    path.write_text(course("neg", "scattered: {start: 0.2, length: 1.0, width: 1.0, spacing: [-0.5, null], "
                                  "height: [0.32, 0.53], obstacle_length: [0.08, 0.12], "
                                  "obstacle_width: [0.12, 0.38]}\n"))
    with pytest.raises(UserError) as caught:
        load_course(path)
    assert caught.value.problems == [f"{path}:4: scattered.spacing: expected a min >= 0, found -0.5"]


def test_the_shipped_scattered_course_is_within_the_bound():
    from legbot.benchmark.courses import MAX_FIELD_OBSTACLES, max_field_obstacles

    spec = load_course(REPO / "scenarios" / "benchmark" / "courses" / "scattered.yaml").spec.scattered
    assert max_field_obstacles(spec) < MAX_FIELD_OBSTACLES / 10


def test_a_course_bound_is_a_user_error_from_load_course(tmp_path):
    path = tmp_path / "zero.yaml"
    path.write_text(course("zero", "scattered: {start: 0.2, length: 1.0, width: 1.0, spacing: [0.0, null], "
                                   "height: [0.32, 0.53], obstacle_length: [0.08, 0.12], "
                                   "obstacle_width: [0.12, 0.38]}\n"))
    with pytest.raises(UserError, match="can place up to 4,000 obstacles"):
        load_course(path)


@pytest.mark.parametrize("base, reason", [("d" * 300 + ".yaml", "cannot open the file (File name too long)"),
                                          ("loop.yaml", "cannot open the file (Too many levels of symbolic links)"),
                                          ("nothere.yaml", "file not found")])
def test_a_base_that_cannot_be_opened_is_one_line(tmp_path, base, reason):
    (tmp_path / "loop.yaml").symlink_to("loop.yaml")
    path = tmp_path / "sweep.yaml"
    path.write_text(f"base: {base}\ngrid: {{seed: [1]}}\n")
    one_line_exit_2(["sweep", str(path), "--out", str(tmp_path / "out")], [f"{path}:1: base: {reason}: "])


@pytest.mark.parametrize("command, what", [("sweep", "sweep fields"), ("benchmark", "benchmark suite fields")])
def test_a_file_that_is_a_list_says_what_it_should_map(tmp_path, command, what):
    path = tmp_path / "list.yaml"
    path.write_text("- a\n- b\n")
    one_line_exit_2([command, str(path), "--out", str(tmp_path / "out")],
                    [f"{path}:1: expected a mapping of {what} at the top level"])


@pytest.mark.parametrize("metrics", [[1], {"success": True}, {"collisions": 3}, None, "x"])
def test_tampered_benchmark_metrics_are_measured_again(tmp_path, metrics):
    from legbot.benchmark.logs import load_metrics, metrics_path, store_metrics
    from test_analysis import write_run

    log = tmp_path / "run.mcap"
    write_run(log)
    measured = store_metrics(log)
    metrics_path(log).write_text(json.dumps({**log_stamp(log), "metrics": metrics}))
    assert load_metrics(log) == measured
    assert json.loads(metrics_path(log).read_text())["metrics"] == measured  # and kept again


# fuzz3: a file of --out that legbot writes or reads back but is not a regular file is one line
# before the first run, not a sweep blocked for ever (a FIFO: SIGTERM does not end it either) or
# reading /dev/zero without end.

def _fifo(path):
    os.mkfifo(path)


OUT_FILES = [
    ("summary.json a FIFO", "sweep", "summary.json", _fifo),
    ("summary.csv a FIFO", "sweep", "summary.csv", _fifo),
    ("summary.json a directory", "sweep", "summary.json", os.mkdir),
    ("the log a FIFO", "sweep", "base-seed0.mcap", _fifo),
    ("the kept analysis a FIFO", "sweep", "base-seed0.analysis.json", _fifo),
    ("the kept analysis /dev/zero", "sweep", "base-seed0.analysis.json", lambda p: os.symlink("/dev/zero", p)),
    ("cells.json a FIFO", "benchmark", "cells.json", _fifo),
    ("the kept metrics a FIFO", "benchmark", "method=walk-robot=hexapod-course=flat-seed1.metrics.json", _fifo),
]


@pytest.mark.parametrize("label,command,name,make", OUT_FILES, ids=[c[0] for c in OUT_FILES])
def test_an_out_file_that_is_not_a_regular_file_is_one_line_before_the_first_run(tmp_path, base, label, command,
                                                                                   name, make):
    path = tmp_path / "in.yaml"
    if command == "sweep":
        path.write_text("base: base.yaml\n")
    else:
        shutil.copytree(REPO / "scenarios" / "benchmark" / "courses", tmp_path / "courses")
        path.write_text(SUITE)
    out = tmp_path / "out"
    out.mkdir()
    make(out / name)
    code, _, err = legbot(command, str(path), "--out", str(out), "--jobs", "1", timeout=60)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith(f"error: --out {out}: {name}: expected a regular file"), lines
    assert sorted(p.name for p in out.iterdir()) == [name]
