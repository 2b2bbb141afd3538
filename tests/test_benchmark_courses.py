"""Benchmark courses, kits, suites and cells (legbot.benchmark): sizes follow the robot at
relative scale and the stated metres at absolute scale, every cell of the full suite is a
runnable scenario or a one-line reason, bad files are one clear line."""

import pathlib

import pytest

from legbot.benchmark import kits
from legbot.benchmark.cells import cell_scenario
from legbot.benchmark.courses import course_lengths, load_course, robot_lengths, shorten
from legbot.benchmark.matrix import cell_outcomes, main as matrix_main, method_robot_rows
from legbot.benchmark.suite import Cell, load_suite
from legbot.errors import UserError
from legbot.preflight import check_runnable
from legbot.robots import ROBOTS, load_robot
from legbot.scenario import build_scenario

ROOT = pathlib.Path(__file__).resolve().parents[1]
SUITE = ROOT / "scenarios" / "benchmark" / "suite.yaml"
COURSES = ROOT / "scenarios" / "benchmark" / "courses"


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def _suite_text(**changes):
    fields = {"name": "t", "methods": "[walk]", "robots": "[hexapod, hyq]", "courses": "[low-bar]",
              "seeds": "[1000]", "courses_dir": str(COURSES)}
    fields.update(changes)
    return "".join(f"{k}: {v}\n" for k, v in fields.items() if v is not None)


def test_relative_scale_sizes_obstacles_to_each_robot(tmp_path):
    suite = load_suite(_write(tmp_path, "s.yaml", _suite_text()))
    bars = {}
    for robot in ("hexapod", "hyq"):
        data = cell_scenario(suite, Cell("walk", robot, "low-bar"), 1000)
        assert isinstance(data, dict), data
        bars[robot] = data["obstacles"][0]
    small, big = load_robot("hexapod"), load_robot("hyq")
    # course: height 0.44 standing heights, depth 0.16 and position 2.0 stance lengths
    assert bars["hexapod"]["size"][2] == pytest.approx(0.44 * small.standing_height_m, abs=1e-5)
    assert bars["hyq"]["size"][2] / bars["hexapod"]["size"][2] == pytest.approx(
        big.standing_height_m / small.standing_height_m, rel=1e-3)
    ratio = robot_lengths(big)["stance_length"] / robot_lengths(small)["stance_length"]
    assert bars["hyq"]["size"][0] / bars["hexapod"]["size"][0] == pytest.approx(ratio, rel=1e-3)
    assert bars["hyq"]["position"][0] / bars["hexapod"]["position"][0] == pytest.approx(ratio, rel=1e-3)
    assert ratio > 2  # the two robots really differ in size


def test_absolute_scale_gives_the_stated_metres_for_every_robot(tmp_path):
    suite = load_suite(_write(tmp_path, "s.yaml", _suite_text(scale="absolute", units_m="1.0")))
    for robot in ("hexapod", "hyq"):
        data = cell_scenario(suite, Cell("walk", robot, "low-bar"), 1000)
        assert data["obstacles"][0]["size"] == [0.16, 4.0, 0.44]
        assert data["obstacles"][0]["position"] == [2.0, 0.0]
        assert data["goal"]["position"] == [4.5, 0.0]
    mapped = load_suite(_write(tmp_path, "m.yaml", _suite_text(
        scale="absolute", units_m="{standing_height: 0.2, stance_length: 0.5}")))
    data = cell_scenario(mapped, Cell("walk", "hexapod", "low-bar"), 1000)
    assert data["obstacles"][0]["size"] == [0.08, 2.0, 0.088]


def test_scattered_field_is_drawn_from_the_seed_within_the_stated_class():
    course = load_course(COURSES / "scattered.yaml")
    lengths = robot_lengths(load_robot("titan8"))
    a, b, again = (course.instantiate(lengths, seed)["obstacles"] for seed in (1000, 1001, 1000))
    assert a == again and a != b and len(a) >= 10
    h = lengths["standing_height"]
    assert all(0.32 * h - 1e-5 <= o["size"][2] <= 0.53 * h + 1e-5 for o in a)
    stance = lengths["stance_length"]
    assert all(1.0 * stance - 1e-5 <= o["position"][0] <= 4.0 * stance + 1e-5 for o in a)


def test_start_jitter_moves_each_seeds_start_along_the_path_within_the_bound(tmp_path):
    seeds = list(range(1000, 1020))
    suite = load_suite(_write(tmp_path, "s.yaml", _suite_text(seeds=str(seeds), start_jitter=0.5)))
    still = load_suite(_write(tmp_path, "z.yaml", _suite_text(seeds=str(seeds))))
    stance = robot_lengths(load_robot("hyq"))["stance_length"]
    starts = [cell_scenario(suite, Cell("walk", "hyq", "low-bar"), seed)["robot"]["start"] for seed in seeds]
    assert starts == [cell_scenario(suite, Cell("walk", "hyq", "low-bar"), seed)["robot"]["start"] for seed in seeds]
    xs = [start["x"] for start in starts]
    assert all(abs(x) <= 0.5 * stance + 1e-4 for x in xs) and len(set(xs)) == len(seeds)
    assert min(xs) < -0.25 * stance and max(xs) > 0.25 * stance
    assert all(start["y"] == 0 and start["yaw_deg"] == 0 for start in starts)
    assert {cell_scenario(still, Cell("walk", "hyq", "low-bar"), seed)["robot"]["start"]["x"] for seed in seeds} == {0}


def test_every_cell_of_the_full_suite_is_a_runnable_scenario_or_one_line_reason():
    suite = load_suite(SUITE)
    assert len(suite.courses) >= 8 and len(suite.methods) >= 6 and len(suite.robots) >= 5
    assert min(suite.seeds) >= 1000  # seeds no test of a paper's scenarios uses
    outcomes = cell_outcomes(suite)
    for cell, result in outcomes.items():
        if isinstance(result, str):
            assert result and "\n" not in result and len(result) < 300, (cell, result)
        else:
            check_runnable(build_scenario(result, source=cell.key))
    runs = {(m, r) for m, r, text in method_robot_rows(suite, outcomes) if text == "runs"}
    assert {m for m, _ in runs} >= {"walk", "tactile", "titan8", "centauro", "hyq", "cpg"}
    assert len({r for m, r in runs if m == "walk"}) >= 4
    # the paper methods carried to robots other than their own (robot-card driven)
    assert {("tactile", "titan8"), ("hyq", "titan8"), ("cpg", "hyq"), ("cpg", "titan8")} <= runs
    # through the sensors their kits carry: plates, a depth camera, camera + rangers
    assert {("tactile", "aquro"), ("hyq", "aquro"), ("titan8", "aquro"), ("titan8", "hyq")} <= runs
    assert len({r for m, r in runs if m != "centauro"}) >= 4


def test_a_method_that_cannot_run_says_why_from_the_controller():
    suite = load_suite(SUITE)
    assert "lidar" in cell_scenario(suite, Cell("centauro", "hexapod", "flat"), 1000)
    assert "trot" in cell_scenario(suite, Cell("hyq", "hexapod", "flat"), 1000)


@pytest.mark.parametrize("changes, expected", [
    ({"methods": "[wlak]"}, "methods: unknown method 'wlak' (did you mean 'walk'?)"),
    ({"courses": "[nowhere]"}, "courses: course 'nowhere': file not found"),
    ({"seeds": "[-1]"}, "seeds: expected a value >= 0"),
    ({"scale": "absolute"}, "units_m: scale absolute needs units_m"),
    ({"robots": None}, "robots: required field missing"),
])
def test_a_bad_suite_file_is_one_clear_line(tmp_path, changes, expected):
    path = _write(tmp_path, "bad.yaml", _suite_text(**changes))
    with pytest.raises(UserError) as info:
        load_suite(path)
    assert len(info.value.problems) == 1
    line = info.value.problems[0]
    assert str(path) in line and expected in line, line


def test_the_matrix_command_exits_2_with_one_line_on_a_bad_suite(tmp_path, capsys):
    path = _write(tmp_path, "bad.yaml", _suite_text(scale="absolute", units_m="-3"))
    assert matrix_main([str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "units_m" in err and str(path) in err


def test_a_bad_course_file_is_one_clear_line(tmp_path):
    path = _write(tmp_path, "c.yaml", "name: c\nunits: {height: hip, length: stance_length}\n"
                                      "goal: {distance: 1, tolerance: 0.1}\n")
    with pytest.raises(UserError) as info:
        load_course(path)
    assert len(info.value.problems) == 1 and "units.height" in info.value.problems[0]
    assert "expected one of standing_height" in info.value.problems[0]


def test_every_robot_has_a_kit_with_joint_state_and_body_pose(tmp_path, monkeypatch):
    for robot in ROBOTS.names():
        types = {s["type"] for s in kits.load_kit(robot)}
        assert {"joint_state", "body_pose"} <= types, robot
    monkeypatch.setattr(kits, "KITS_DIR", tmp_path)
    _write(tmp_path, "hexapod.yaml", "robot: hexapod\nsensors:\n  - {name: pose, type: body_pose}\n")
    with pytest.raises(UserError, match="expected sensors of type joint_state in every kit"):
        kits.load_kit("hexapod")


def test_absolute_lengths_name_every_unit_a_course_uses(tmp_path):
    suite = load_suite(_write(tmp_path, "s.yaml", _suite_text(scale="absolute", units_m="{stance_length: 0.5}")))
    with pytest.raises(UserError, match="uses standing_height"):
        cell_scenario(suite, Cell("walk", "hexapod", "low-bar"), 1000)
    assert course_lengths(suite, load_robot("hyq"))["m"] == 1.0


def test_the_hyq_vision_trot_carried_to_titan8_walks_forward(tmp_path):
    """A cross-robot cell really runs in PyBullet: HyQ's trot with the foothold classifier,
    its speed and frequency at HyQ's Froude number, on titan8's card and its camera."""
    from legbot.recording.reader import open_log
    from legbot.sim.loop import run_scenario

    suite = load_suite(SUITE.with_name("suite-quick.yaml"))
    data = cell_scenario(suite, Cell("hyq", "titan8", "flat"), 1000)
    assert isinstance(data, dict), data
    data["duration_s"] = 5.0
    log = tmp_path / "cell.mcap"
    result = run_scenario(build_scenario(data, source="quick"), log)
    assert result.status != "fall"
    xs = [p.pose.position.x for _, _, p in open_log(log).messages(["/robot/pose"])]
    # commanded 0.138 m/s, ramped up over 1.5 s: at least 0.3 m in 5 s, straight ahead
    assert xs[-1] - xs[0] > 0.3


@pytest.mark.parametrize("method, robot, expected", [
    ("walk", "hexapod", {"gait": "wave", "step_length_m": 0.05, "step_height_m": 0.03}),  # scenarios/demo.yaml
    ("tactile", "hexapod", {"gait": "wave", "speed_mps": 0.013, "steps_per_m": 20.0, "step_height_m": 0.02}),
    ("titan8", "titan8", {"act_distance_m": 0.6, "detour_height_m": 0.15, "climb_depth_m": 0.11}),
    ("hyq", "hyq", {"velocity_mps": 0.25, "frequency_hz": 1.7, "step_height_m": 0.12, "vision": True}),
    ("cpg", "aquro", {"step_length_m": 0.08, "step_height_m": 0.04, "sway_m": 0.03, "perception_hz": 30}),
])
def test_each_method_keeps_its_papers_parameters_on_its_own_robot(method, robot, expected):
    data = cell_scenario(load_suite(SUITE), Cell(method, robot, "flat"), 1000)
    params = data["controller"]["params"]
    params = {**params, **params.get("thresholds", {})}
    assert {k: params[k] for k in expected} == pytest.approx(expected, abs=1e-3)


def test_cells_are_the_same_for_the_same_seed_and_name_their_papers_courses():
    suite = load_suite(SUITE)
    cell = Cell("tactile", "titan8", "scattered")
    assert cell_scenario(suite, cell, 1003) == cell_scenario(suite, cell, 1003)
    assert cell_scenario(suite, cell, 1003)["obstacles"] != cell_scenario(suite, cell, 1004)["obstacles"]
    assert suite.paper_courses(suite.baseline) == ()
    for method in suite.methods:
        if method != suite.baseline:
            assert suite.paper_courses(method) and set(suite.paper_courses(method)) <= set(suite.courses)


def _box(at, depth, height=0.1):
    return {"type": "box", "position": [at, 0.0], "size": [depth, 1.0, height], "yaw_deg": 0.0}


def test_a_shortened_course_keeps_its_obstacles_whole_and_in_the_path():
    laid = {"goal": {"position": [6.0, 0.0], "tolerance_m": 0.4}, "max_obstacle_height_m": 0.1,
            "obstacles": [_box(2.0, 0.2), _box(3.0, 0.4)]}  # free path: 1.9 before, 2.8 after
    short = shorten(laid, 0.5, 0.5)
    xs = [o["position"][0] for o in short["obstacles"]]
    assert xs == pytest.approx([1.05, 2.05])  # run-up 0.95: the same gap between the obstacles
    assert [o["size"] for o in short["obstacles"]] == [o["size"] for o in laid["obstacles"]]
    assert short["goal"]["position"][0] == pytest.approx(2.25 + 1.4)  # run-out 2.8 -> 1.4
    assert short["goal"]["tolerance_m"] == 0.4 and laid["goal"]["position"][0] == 6.0  # input untouched
    tight = shorten(laid, 0.1, 0.5)  # never shorter than the minimum, never longer than it was
    assert tight["obstacles"][0]["position"][0] - 0.1 == pytest.approx(0.5)
    assert tight["goal"]["position"][0] - (tight["obstacles"][1]["position"][0] + 0.2) == pytest.approx(0.5)
    assert shorten(laid, 0.1, 5.0)["obstacles"][0]["position"][0] == 2.0
    flat = {"goal": {"position": [5.0, 0.0], "tolerance_m": 0.4}, "obstacles": [], "max_obstacle_height_m": 0}
    assert shorten(flat, 0.3, 1.0)["goal"]["position"][0] == pytest.approx(1.5)


def test_a_suites_free_scale_shortens_every_cell_but_keeps_the_obstacle(tmp_path):
    full = load_suite(_write(tmp_path, "a.yaml", _suite_text()))
    short = load_suite(_write(tmp_path, "b.yaml", _suite_text(free_scale=0.3, min_free=0.75)))
    for robot in ("hexapod", "hyq"):
        a, b = (cell_scenario(s, Cell("walk", robot, "low-bar"), 1000) for s in (full, short))
        stance = robot_lengths(load_robot(robot))["stance_length"]
        assert b["obstacles"][0]["size"] == a["obstacles"][0]["size"]
        assert b["obstacles"][0]["position"][0] - b["obstacles"][0]["size"][0] / 2 == pytest.approx(0.75 * stance)
        assert b["obstacles"][0]["position"][0] < b["goal"]["position"][0] < a["goal"]["position"][0]


def test_a_suite_caps_the_rates_of_the_sensor_types_it_names(tmp_path):
    suite = load_suite(_write(tmp_path, "s.yaml", _suite_text(**{"max_rate_hz": "{camera: 5}"})))
    rates = {s["name"]: s["rate_hz"] for s in cell_scenario(suite, Cell("walk", "hyq", "low-bar"), 1000)["sensors"]}
    assert rates["head_camera"] == 5 and rates["feet"] == 120 and rates["pose"] == 240
    with pytest.raises(UserError, match="max_rate_hz: camera: expected a finite rate in Hz >= 1e-05"):
        load_suite(_write(tmp_path, "bad.yaml", _suite_text(**{"max_rate_hz": "{camera: 0}"})))


def test_the_titan8_rule_sizes_obstacles_with_the_kits_camera_at_its_body_mount():
    suite = load_suite(SUITE)
    params = {r: cell_scenario(suite, Cell("titan8", r, "flat"), 1000)["controller"]["params"]
              for r in ("titan8", "aquro", "hyq")}
    assert (params["titan8"]["camera"], params["titan8"]["camera_link"]) == ("camera", "camera_link")
    assert (params["aquro"]["camera"], params["aquro"]["camera_link"]) == ("head_camera", "head")
    # hyq's camera_link sits on the pan-tilt unit, which is fixed to the trunk
    assert (params["hyq"]["camera"], params["hyq"]["camera_link"]) == ("head_camera", "ptu_link")


@pytest.mark.parametrize("key", ["height", "obstacle_length", "obstacle_width"])
def test_a_reversed_range_of_a_scattered_field_is_one_line(tmp_path, key):
    text = (COURSES / "scattered.yaml").read_text()
    spec = load_course(COURSES / "scattered.yaml").spec.scattered
    low, high = getattr(spec, key)
    path = _write(tmp_path, "scattered.yaml", text.replace(f"{key}: [{low:g}, {high:g}]", f"{key}: [{high:g}, {low:g}]"))
    with pytest.raises(UserError) as info:
        load_course(path)
    assert info.value.problems == [f"{path}:{_line_of(path, key)}: scattered.{key}: expected a range [min, max] with "
                                   f"min <= max, found [{high:g}, {low:g}]"]


def _line_of(path, key):
    return next(n for n, line in enumerate(path.read_text().splitlines(), 1) if line.strip().startswith(f"{key}:"))
