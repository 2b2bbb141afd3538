"""From the log alone: the decision timeline, obstacle-estimation errors, the gait-cycle path
length, and a plot with decisions marked and obstacles in their scenario colours."""

import math

import cv2
import pytest

from legbot.analysis import decisions as timeline
from legbot.analysis import estimation, metrics
from legbot.analysis.analyze import analyze, format_table
from legbot.analysis.plot import plot_run
from legbot.recording import channels
from legbot.recording.writer import Recorder

METADATA = {"scenario_name": "crawl", "seed": "0", "scenario_yaml": "name: crawl\n",
            "legbot_version": "0.1.0", "git_commit": "abc123"}
BOX = {"type": "box", "position": [1.0, 0.0, 0.05], "yaw": 0.0, "size": [0.2, 0.6, 0.1],
       "color": [0.0, 0.0, 1.0, 1.0]}
PERIOD_S = 2.0


def test_equal_actions_collapse_into_runs():
    decided = ([(t, {"kind": "action", "action": "A1", "reason": "no echo"}) for t in range(5)]
               + [(5, {"kind": "action", "action": "A2", "reason": "rule of sec. 5 selected A2"})]
               + [(t, {"kind": "action", "action": "A1", "reason": "no echo"}) for t in range(6, 10)]
               + [(10, {"kind": "finished"})])
    runs = timeline.collapse(decided)
    assert [(r.label, r.count, r.t, r.t_end) for r in runs] == [
        ("A1", 5, 0, 4), ("A2", 1, 5, 5), ("A1", 4, 6, 9), ("", 1, 10, 10)]
    assert timeline.sequence(runs) == "A1x5 A2 A1x4"
    assert timeline.label_of({"kind": "step", "primitive": "climb_up"}) == "climb_up"
    lines = timeline.format_timeline(runs)
    assert "A1 x5" in lines[0] and "no echo" in lines[0] and "rule of sec. 5" in lines[1]


def write_crawl(path, estimates=()):
    """A body that advances 0.1 m/s and sways +-5 cm once per gait cycle for 20 s."""
    with Recorder(path, METADATA) as rec:
        rec.scene(0.0, [BOX], {"position": [2.0, 0.0], "tolerance_m": 0.1})
        for i in range(1201):
            t = i / 60
            rec.pose(t, (0.1 * t, 0.05 * math.sin(2 * math.pi * t / PERIOD_S), 0.15), (0, 0, 0, 1))
            if i % 30 == 0:
                rec.json(channels.STATE.topic, t, {"cycle": t / PERIOD_S})
        for k, t in enumerate((0.0, 2.0, 4.0, 6.0, 8.0, 10.0)):
            action = "A2" if k == 3 else "A1"
            rec.json(channels.DECISIONS.topic, t, {"t": t, "kind": "action", "action": action,
                                                   "reason": "echo" if action == "A2" else "no echo"})
        for estimate in estimates:
            rec.json(channels.ESTIMATES.topic, estimate["t"], estimate)
        rec.json(channels.RUN_STATUS.topic, 20.0, {"status": "timeout", "reason": "time", "t": 20.0})


def test_path_length_averages_the_sway_of_each_gait_cycle(tmp_path):
    path = tmp_path / "crawl.mcap"
    write_crawl(path)
    out = analyze(path).to_json()
    assert out["path_length_raw_m"] > 2.5  # 2 m of route plus 0.2 m of sway per cycle
    assert out["path_length_m"] == pytest.approx(2.0, abs=0.06) and out["path_length_basis"] == "gait_cycle_mean"
    assert out["mean_speed_mps"] == pytest.approx(out["path_length_m"] / 20.0)
    straight = metrics.cycle_mean_path([0, 1, 2], [[0, 0], [1, 0], [2, 0]], [], [])
    assert metrics.path_length(straight) == 2.0  # without a cycle counter: the raw path


def test_analyze_reports_the_decision_timeline(tmp_path):
    path = tmp_path / "crawl.mcap"
    write_crawl(path)
    result = analyze(path)
    decisions = result.to_json()["decisions"]
    assert decisions["count"] == 6 and decisions["sequence"] == "A1x3 A2 A1x2"
    assert decisions["timeline"][1] == {"t": 6.0, "t_end": 6.0, "kind": "action", "label": "A2", "count": 1,
                                        "reason": "echo", "reasons": ["echo"]}
    table = format_table(result)
    assert "6: A1x3 A2 A1x2" in table
    assert "decision timeline" in table and "A1 x3" in table


def test_ray_geometry_of_the_true_obstacle():
    assert estimation.ray_entry(BOX, (0.0, 0.0), 0.0) == pytest.approx(0.9)
    assert estimation.ray_entry(BOX, (0.0, 0.0), math.pi / 2) is None
    assert estimation.ray_entry(BOX, (0.0, 0.4), 0.0) is None  # passes beside the 0.6 m wide box
    turned = {**BOX, "yaw": math.pi / 2}
    view = estimation.true_view(turned, (0.0, 0.0), 0.0)
    assert (view["width_m"], view["depth_m"], view["height_m"]) == pytest.approx((0.2, 0.6, 0.1))
    assert view["distance_m"] == pytest.approx(0.7)


def test_estimation_scores_sensor_and_box_estimates_against_the_scene(tmp_path):
    seen = [{"t": t, "source": "camera", "origin": [0.1 * t, 0.0, 0.2], "heading": 0.0, "width_m": 0.62,
             "height_m": 0.1 + 0.01 * t, "depth_m": None, "distance_m": 0.9 - 0.1 * t + 0.02}
            for t in (1.0, 2.0, 3.0)]
    missed = {"t": 4.0, "source": "camera", "origin": [0.0, 3.0, 0.2], "heading": 0.0, "width_m": 0.5}
    box = {"t": 5.0, "source": "lidar", "center": [1.02, 0.0, 0.05], "size": [0.25, 0.6, None], "yaw": 0.0}
    path = tmp_path / "crawl.mcap"
    write_crawl(path, seen + [missed, box])
    result = analyze(path).to_json()["estimation"]
    assert (result["n_estimates"], result["n_matched"], result["sources"]) == (5, 4, ["camera", "lidar"])
    q = result["quantities"]
    assert q["width_m"]["mean_error_m"] == pytest.approx(0.02) and q["width_m"]["n"] == 3
    assert q["height_m"]["worst_error_m"] == pytest.approx(0.03) and q["height_m"]["worst_t_s"] == 3.0
    assert q["height_m"]["worst_at_distance_m"] == pytest.approx(0.6)
    assert q["distance_m"]["mean_abs_error_m"] == pytest.approx(0.02)
    assert "depth_m" not in q and "size_z_m" not in q
    assert q["center_m"]["mean_error_m"] == pytest.approx(0.02) and q["size_x_m"]["worst_error_m"] == pytest.approx(0.05)


def test_a_box_estimated_turned_by_90_degrees_compares_along_its_own_axes():
    turned = {"center": [1.0, 0.03], "size": [0.62, 0.21, 0.1], "yaw": math.pi / 2}
    found = estimation.errors(turned, [BOX])
    assert found["size_x_m"][0] == pytest.approx(0.02) and found["size_y_m"][0] == pytest.approx(0.01)
    assert found["center_m"][0] == pytest.approx(0.03) and found["size_z_m"][0] == pytest.approx(0.0)


def test_plot_marks_decisions_and_draws_obstacles_in_their_colours(tmp_path):
    path = tmp_path / "crawl.mcap"
    write_crawl(path)
    png = tmp_path / "crawl.png"
    plot_run(path, png)
    image = cv2.imread(str(png))  # BGR
    blue = (image[..., 0] > 200) & (image[..., 1] < 140) & (image[..., 2] < 140)
    orange = (image[..., 2] > 230) & (image[..., 1] > 110) & (image[..., 1] < 160) & (image[..., 0] < 60)
    assert blue.sum() > 200  # the blue box of the scenario, not the default brown
    assert orange.sum() > 20  # decision markers (matplotlib tab:orange)
