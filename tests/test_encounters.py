"""The per-encounter breakdown of lost distance (legbot.analysis.encounters) on known inputs."""

import math

import numpy as np
import pytest

from legbot.analysis import encounters
from legbot.analysis.encounters import Contact, breakdown, classify, contact_intervals


def test_contact_intervals_pair_begin_and_end_and_close_open_ones():
    events = [{"t": 1.0, "event": "begin", "link": "LF_tactile", "obstacle": 2},
              {"t": 2.0, "event": "begin", "link": "LF_foot", "obstacle": 2},
              {"t": 3.0, "event": "end", "link": "LF_tactile", "obstacle": 2}]
    assert contact_intervals(events, 9.0) == [("LF_tactile", 2, 1.0, 3.0), ("LF_foot", 2, 2.0, 9.0)]


def test_classify_by_link_and_foot_height():
    assert classify("base", None, 0.05) == "body"
    assert classify("RM_foot", 0.04, 0.05) == "foot_on_top"
    assert classify("RM_foot", 0.012, 0.05) == "leg_blocked"  # a foot low against the face
    assert classify("RM_tactile", 0.04, 0.05) == "leg_blocked"


def test_a_blocked_interval_is_charged_to_its_obstacle():
    # nominal 0.01 m/s for 10 s; the body stands still from t = 4 to 6 s while a plate touches obstacle 3
    t = np.arange(0.0, 10.01, 0.5)
    velocity = np.where((t >= 4.0) & (t < 6.0), 0.0, 0.01)
    progress = np.concatenate([[0.0], np.cumsum(velocity[:-1] * 0.5)])
    contacts = [Contact("LF_tactile", 3, 4.1, 5.9, "leg_blocked")]
    result = breakdown(t, progress, np.zeros_like(t), 0.01, (0.0, 10.0), contacts)
    assert result["deficit_m"] == pytest.approx(0.02)
    assert result["by_category_m"]["leg_blocked"] == pytest.approx(0.02)
    assert result["by_category_m"]["free"] == pytest.approx(0.0)
    (encounter,) = result["encounters"]
    assert encounter["obstacle"] == 3 and encounter["main"] == "leg_blocked"
    assert encounter["lost_m"] == pytest.approx(0.02)
    assert encounter["links"] == ["LF_tactile"]


def test_walking_at_a_turned_heading_is_charged_to_heading():
    # the body walks the nominal speed but turned 60 deg: half of the progress along x is lost
    t = np.arange(0.0, 10.01, 1.0)
    yaw = np.full_like(t, math.radians(60.0))
    progress = 0.01 * 0.5 * t
    result = breakdown(t, progress, yaw, 0.01, (0.0, 10.0), [])
    assert result["by_category_m"]["heading"] == pytest.approx(0.05)
    assert result["by_category_m"]["free"] == pytest.approx(0.0, abs=1e-12)
    assert result["encounters"] == []


def test_two_obstacles_in_contact_at_once_share_the_loss():
    t = np.array([0.0, 1.0, 2.0])
    progress = np.array([0.0, 0.0, 0.0])
    contacts = [Contact("LF_foot", 0, 0.0, 2.0, "foot_on_top"), Contact("RF_tactile", 1, 0.0, 2.0, "leg_blocked")]
    result = breakdown(t, progress, np.zeros(3), 0.01, (0.0, 2.0), contacts)
    # foot_on_top outranks leg_blocked for the interval's cause; each obstacle gets half the loss
    assert result["by_category_m"]["foot_on_top"] == pytest.approx(0.02)
    assert [e["lost_m"] for e in result["encounters"]] == pytest.approx([0.01, 0.01])


def test_a_blind_run_breakdown_adds_up_to_its_shortfall(tmp_path):
    """A short blind tripod run through one obstacle: the categories add up to the log's deficit."""
    from legbot.scenario import load_scenario
    from legbot.sim.loop import run_scenario

    scenario = load_scenario("scenarios/hexapod/tripod-low-large-1m.yaml",
                             ["controller.params.enabled=false", "goal.position=[0.4,0.0]",
                              "obstacles=[{type: ellipsoid, position: [0.3, 0.135], size: [0.025, 0.08, 0.07]}]",
                              "obstacle_field=null"])
    log = tmp_path / "run.mcap"
    run_scenario(scenario, log)
    result = encounters.encounter_breakdown(log)
    assert result["planned_m"] == pytest.approx(0.4, abs=0.02)
    assert result["deficit_m"] == pytest.approx(result["planned_m"] - result["progress_m"], abs=1e-6)
    assert sum(result["by_category_m"].values()) == pytest.approx(result["deficit_m"], abs=1e-6)
    (encounter,) = result["encounters"]
    assert encounter["obstacle"] == 0 and encounter["lost_m"] > 0.01  # the left front leg is held back
    from legbot.recording.reader import open_log

    heights = encounters._foot_heights(open_log(log))  # world z through the /tf_static + /tf tree
    assert len(heights) == 6 and all(np.median(z) < 0.03 for _, z in heights.values())


def test_sensitivity_tables_from_rows():
    """The calibration-cell tables of legbot.reports.hexapod_sensitivity on hand-made summary rows."""
    from legbot.reports import hexapod_sensitivity as report

    rows = []
    for variant, blind_dx in (("shipped", 0.50), ("plate-mu-0.2", 0.25)):
        for gait, height in report.CELLS:
            for enabled, dx in ((False, blind_dx), (True, 0.1)):
                rows.append({"variant": variant, report.GAIT: gait, report.HEIGHT: height, report.ENABLED: enabled,
                             "final_error.dx_m": -dx, "final_error.dy_m": 0.0, "final_error.dyaw_deg": 5.0,
                             "final_error.distance_m": dx})
    cells = report.cell_errors(rows)
    summary = report.variant_summary(cells, "plate-mu-0.2")
    assert summary["blind"] == pytest.approx(25.0) and summary["method"] == pytest.approx(10.0)
    assert summary["ratio"] == pytest.approx(0.4) and summary["runs"] == 8
    assert summary["worst_dx_ratio"] == pytest.approx(25.0 / 22.0)  # tripod large: paper |dx| 22 cm
    table = report.sensitivity_table(cells)
    assert "| plate-mu-0.2 | 8 | 25.0 | 25.0 | 10.0 | -25.0 | +0.0 | 0.40 | 1.14 |" in table
    assert "| wave | small | 1 | 50.0, 0.0, 5.0 | 25.2, 11.4, 17.4 | 1.98 | 10.0 (n=1) |" in report.calibration_table(
        cells, "shipped")
    targets = report.target_table(cells)  # 50 cm is 1.98-2.27x the paper, 25 cm 0.99-1.14x
    assert "| shipped | 4 | 50.0, 1.98 | 50.0, 2.23 | 50.0, 1.98 | 50.0, 2.27 | 0 of 4 |" in targets
    assert "| plate-mu-0.2 | 4 | 25.0, 0.99 | 25.0, 1.12 | 25.0, 0.99 | 25.0, 1.14 | 4 of 4 |" in targets
