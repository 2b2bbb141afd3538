"""CENTAURO end to end in PyBullet: driving to a goal on steered, velocity-controlled wheels,
obstacle D driven around, the box estimate scored from the log, repeatability and a clear
one-line error. (Obstacle A is stepped over in tests/test_centauro_stepping.py.)"""

import math
import pathlib

import numpy as np
import pytest

from legbot.analysis.analyze import analyze
from legbot.errors import UserError
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

CENTAURO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "centauro"


def _run(tmp_path_factory, name, overrides=()):
    log = tmp_path_factory.mktemp(name) / f"{name}.mcap"
    result = run_scenario(load_scenario(CENTAURO / f"{name}.yaml", overrides), log)
    return result, log


def _decisions(log, kind):
    return [p for topic, t, p in open_log(log).messages(["/controller/decisions"]) if p["kind"] == kind]


def _non_wheel_contacts(log):
    wheels = {f"{leg}_wheel" for leg in ("FL", "FR", "HL", "HR")}
    return [p for topic, t, p in open_log(log).messages(["/contacts"])
            if p["event"] == "begin" and p["link"] not in wheels]


@pytest.fixture(scope="module")
def drive_log(tmp_path_factory):
    return _run(tmp_path_factory, "base", ["goal.position=[1.5, 0.3]", "duration_s=25"])


@pytest.fixture(scope="module")
def d_log(tmp_path_factory):
    return _run(tmp_path_factory, "D")


def test_wheels_drive_the_robot_to_a_goal_on_flat_ground(drive_log):
    result, log = drive_log
    assert result.status == "goal"
    report = analyze(log).to_json()
    assert report["final_error"]["distance_m"] < 0.15 and report["falls"] == 0
    wheels = [p["wheels"] for topic, t, p in open_log(log).messages(["/controller/commands"]) if "wheels" in p]
    assert wheels and max(abs(v) for w in wheels for v in w.values()) > 1.0  # rad/s: the wheels turned
    assert all("FL_wheel" not in p["joints"] for topic, t, p in open_log(log).messages(["/controller/commands"]))


def test_obstacle_d_is_driven_around_without_touching_it(d_log):
    result, log = d_log
    assert result.status == "goal"
    plans = _decisions(log, "plan")
    assert [p["primitives"] for p in plans] == [["DriveAround"]]
    assert not _non_wheel_contacts(log) and not [e for topic, t, e in open_log(log).messages(["/contacts"])]
    states = [p for topic, t, p in open_log(log).messages(["/controller/state"])]
    assert all("support_margin_m" in s for s in states) and min(s["support_margin_m"] for s in states) > 0


def test_analyze_scores_the_box_estimate_against_the_scene(d_log):
    report = analyze(d_log[1]).to_json()
    scored = report["estimation"]
    assert scored["n_estimates"] == scored["n_matched"] == 1 and scored["sources"] == ["lidar"]
    errors = {key: q["mean_abs_error_m"] for key, q in scored["quantities"].items()}
    assert errors["size_z_m"] < 0.02 and errors["size_x_m"] < 0.05 and errors["center_m"] < 0.05
    assert report["plans"][0]["primitives"] == ["DriveAround"] and report["plans"][0]["planning_ms"] > 0


def test_each_plan_logs_planes_boxes_and_the_inflated_grid_in_the_world_frame(d_log):
    log = open_log(d_log[1])
    got = {topic: [] for topic in ("points", "scene", "grid")}
    for topic, t, message in log.messages([f"/sensors/centauro_segmented/{k}" for k in got]):
        got[topic.rsplit("/", 1)[1]].append(message)
    (cloud,), (scene,), (grid,) = got["points"], got["scene"], got["grid"]  # one plan: D driven around
    # the schemas the log declares
    assert (scene.DESCRIPTOR.full_name, grid.DESCRIPTOR.full_name) == ("foxglove.SceneUpdate", "foxglove.Grid")
    assert cloud.frame_id == grid.frame_id == "world"
    entity, = scene.entities
    assert entity.frame_id == "world" and entity.id == "centauro_segmented"
    plan, = _decisions(d_log[1], "plan")
    planes = [c for c in entity.cubes if c.size.z < 0.01]
    boxes = [c for c in entity.cubes if c.size.z >= 0.01]
    values, = [p for topic, t, p in open_log(d_log[1]).messages(["/sensors/centauro_segmented"])]
    assert len(planes) == len(values["planes_z"]) >= 1 and len(boxes) == values["n_boxes"] >= 1
    assert [c.pose.position.z for c in planes] == pytest.approx(values["planes_z"])
    obstacle = plan["obstacle"]
    drawn = min(boxes, key=lambda c: math.dist((c.pose.position.x, c.pose.position.y), obstacle["center_xy"]))
    assert (drawn.size.x, drawn.size.y, drawn.size.z) == pytest.approx(
        (obstacle["depth_m"], obstacle["width_m"], obstacle["height_m"]))
    assert 2 * math.degrees(math.atan2(drawn.pose.orientation.z, drawn.pose.orientation.w)) == pytest.approx(
        obstacle["yaw_deg"])
    ground = planes[0]
    assert ground.size.x > 1.0 and ground.size.y > 1.0  # the ground spans the crop ahead
    assert drawn.pose.position.z - drawn.size.z / 2 == pytest.approx(ground.pose.position.z, abs=1e-6)
    cells = np.frombuffer(grid.data, "<f4").reshape(-1, grid.column_count)  # rows along y, columns along x
    assert grid.cell_size.x == pytest.approx(0.08) and cells.shape[0] * grid.column_count * 4 == len(grid.data)
    assert set(np.unique(cells)) <= {0.0, 0.5, 1.0} and (cells == 1.0).any() and (cells == 0.5).sum() > (cells == 1.0).sum()
    ox, oy = grid.pose.position.x, grid.pose.position.y
    i = int((obstacle["center_xy"][0] - ox) / grid.cell_size.x)
    j = int((obstacle["center_xy"][1] - oy) / grid.cell_size.y)
    assert cells[j, i] > 0  # the obstacle's centre is blocked on the grid


def test_report_puts_table_1_from_the_log_beside_the_paper(d_log, tmp_path):
    from legbot.reports.centauro import write_report

    result, log = d_log
    report = write_report(log.parent, tmp_path / "report").read_text()
    height = next(line for line in report.splitlines() if line.startswith("| height |"))
    ours_max = float(height.split("|")[3])
    assert ours_max < 0.02  # the D estimate's height error, m, from /perception/obstacle_estimates
    assert "DriveAround" in report and "1 estimates scored" in report
    assert "| centauro-D | 1 | 1 | 0 | 1 | 1 |" in report  # D driven around: the paper's plan
    assert "1 of 1 runs reached the goal, 1 of them with the paper's plans." in report


def test_wheel_traces_follow_the_ground_while_driving_around(d_log):
    from legbot.reports.centauro import WHEEL_LINKS, wheel_traces

    traces = wheel_traces(d_log[1])
    for name in WHEEL_LINKS:
        z = np.array([row[3] for row in traces[name]])
        assert len(z) > 10 and np.median(np.abs(z)) < 0.02, name  # world z of the contact point, m


def test_a_scenario_without_lidar_fails_with_one_line(tmp_path):
    text = (CENTAURO / "D.yaml").read_text()
    path = tmp_path / "nolidar.yaml"
    base = (CENTAURO / "base.yaml").read_text().replace("  - {name: lidar, type: lidar", "  - {name: lidar2, type: imu")
    base = base.replace("rpy_deg: [0, 40, 0], rate_hz: 10, n_beams: 16,\n     vertical_fov_deg: 30, horizontal_fov_deg: 120, "
                        "horizontal_resolution_deg: 0.2,\n     min_range_m: 0.3, max_range_m: 8.0, range_noise_std_m: 0.03}",
                        "rate_hz: 10}")
    (tmp_path / "base.yaml").write_text(base)
    path.write_text(text)
    with pytest.raises(UserError, match="needs sensors of type lidar") as info:
        run_scenario(load_scenario(path), tmp_path / "x.mcap")
    assert all("\n" not in line for line in info.value.problems)


@pytest.mark.parametrize("key, name", [("pose", "lidar"), ("lidar", "pose")])
def test_a_sensor_name_of_the_wrong_type_is_refused_before_the_run(key, name):
    from legbot.preflight import check_runnable

    with pytest.raises(UserError) as info:
        check_runnable(load_scenario(CENTAURO / "A.yaml", [f"controller.params.{key}={name}"]))
    assert info.value.problems == [f"{CENTAURO / 'A.yaml'}: controller.params.{key}: expected the name of a "
                                   f"{'body_pose' if key == 'pose' else 'lidar'} sensor, found {name!r}, a "
                                   f"{'lidar' if key == 'pose' else 'body_pose'} sensor"]


def test_same_seed_same_run(tmp_path):
    finals = []
    for k in range(2):
        scenario = load_scenario(CENTAURO / "D.yaml", ["duration_s=4"])
        run_scenario(scenario, tmp_path / f"{k}.mcap")
        status = [p for topic, t, p in open_log(tmp_path / f"{k}.mcap").messages(["/run/status"])][-1]
        finals.append((status["final_position"], status["final_yaw"]))
    assert finals[0] == finals[1]


def test_the_blind_walk_steps_centauro_forward_on_its_legs(tmp_path):
    """`walk` on CENTAURO, whose legs FL..HR take the crawl's LF..RH phases by where they stand:
    it steps one leg at a time in PyBullet and carries the pelvis forward at the gait's speed."""
    overrides = ["controller.name=walk", "goal.position=[3.0, 0.0]", "duration_s=12",
                 "controller.params={gait: intermittent_crawl, step_length_m: 0.1, step_height_m: 0.12, period_s: 3.846}",
                 "sensors=[{name: pose, type: body_pose, rate_hz: 60}]"]
    log = tmp_path / "walk.mcap"
    result = run_scenario(load_scenario(CENTAURO / "base.yaml", overrides), log)
    report = analyze(log)
    assert result.status == "timeout" and report.falls == 0
    travelled = 3.0 + report.final_error.dx_m  # 0.1 m / (0.875 x 3.846 s) = 0.03 m/s, the first cycle ramping
    assert 0.15 < travelled < 0.45 and abs(report.final_error.dy_m) < 0.05
