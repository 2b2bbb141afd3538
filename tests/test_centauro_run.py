"""CENTAURO end to end in PyBullet: driving to a goal on steered, velocity-controlled wheels,
obstacle D driven around, the box estimate scored from the log, repeatability and a clear
one-line error. (Obstacle A is not here: its rear-pair StepOver still tips the robot in some
runs, see the README.)"""

import pathlib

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


def test_report_puts_table_1_from_the_log_beside_the_paper(d_log, tmp_path):
    from legbot.reports.centauro import write_report

    result, log = d_log
    report = write_report(log.parent, tmp_path / "report").read_text()
    height = next(line for line in report.splitlines() if line.startswith("| height |"))
    ours_max = float(height.split("|")[3])
    assert ours_max < 0.02  # the D estimate's height error, m, from /perception/obstacle_estimates
    assert "DriveAround" in report and "1 estimates scored" in report


def test_a_scenario_without_lidar_fails_with_one_line(tmp_path):
    text = (CENTAURO / "D.yaml").read_text()
    path = tmp_path / "nolidar.yaml"
    base = (CENTAURO / "base.yaml").read_text().replace("  - {name: lidar, type: lidar", "  - {name: lidar2, type: imu")
    base = base.replace("rpy_deg: [0, 40, 0], rate_hz: 10, n_beams: 16,\n     vertical_fov_deg: 30, horizontal_fov_deg: 120, "
                        "horizontal_resolution_deg: 0.2,\n     min_range_m: 0.3, max_range_m: 8.0, range_noise_std_m: 0.015}",
                        "rate_hz: 10}")
    (tmp_path / "base.yaml").write_text(base)
    path.write_text(text)
    with pytest.raises(UserError, match="needs sensors of type lidar") as info:
        run_scenario(load_scenario(path), tmp_path / "x.mcap")
    assert all("\n" not in line for line in info.value.problems)


def test_same_seed_same_run(tmp_path):
    finals = []
    for k in range(2):
        scenario = load_scenario(CENTAURO / "D.yaml", ["duration_s=4"])
        run_scenario(scenario, tmp_path / f"{k}.mcap")
        status = [p for topic, t, p in open_log(tmp_path / f"{k}.mcap").messages(["/run/status"])][-1]
        finals.append((status["final_position"], status["final_yaw"]))
    assert finals[0] == finals[1]
