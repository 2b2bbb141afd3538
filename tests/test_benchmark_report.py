"""`legbot report benchmark`: every cell of every course table shows a number or its reason,
the ranking orders methods by success rate, and the baseline line says plainly where a paper
method does and does not beat the blind `walk` (synthetic cells.json with known answers)."""

import json

from legbot.reports.benchmark import baseline_lines, cell_success_rate, heat_label, ranking, write_report


def _cell(method, robot, course, rate=None, reason=None, cot=1.0):
    if reason:
        return {"method": method, "robot": robot, "course": course, "reason": reason}
    metrics = {"n": 2, "success_rate": rate, "time_to_goal_s": 10.0 if rate else None, "final_error_m": 0.1,
               "falls": 0, "collisions": {"frontal_foot": 1.0, "leg": 0.0, "body": 0.0},
               "cost_of_transport": cot, "step_time_s": 0.001}
    runs = [{"seed": 1000, "status": "goal"}, {"seed": 1001, "status": "goal" if rate == 1.0 else "stuck"}]
    return {"method": method, "robot": robot, "course": course, "reason": None, "runs": runs, "failed": [],
            "metrics": metrics, "representative_log": f"{method}-{robot}-{course}.mcap"}


def _table():
    return {"suite": "suite.yaml", "name": "t", "methods": ["walk", "hyq", "tactile"], "robots": ["hyq", "hexapod"],
            "courses": ["flat", "bars"], "seeds": [1000, 1001], "baseline": "walk",
            "paper_courses": {"walk": [], "hyq": ["bars"], "tactile": ["bars"]},
            "descriptions": {"walk": "blind", "hyq": "heightmap", "tactile": "plates"},
            "cells": [_cell("walk", r, c, 0.5) for r in ("hyq", "hexapod") for c in ("flat", "bars")]
            + [_cell("hyq", "hyq", "flat", 1.0), _cell("hyq", "hyq", "bars", 1.0, cot=2.0),
               _cell("hyq", "hexapod", "flat", reason="hyq needs a depth camera; hexapod has none"),
               _cell("hyq", "hexapod", "bars", reason="hyq needs a depth camera; hexapod has none")]
            + [_cell("tactile", r, c, 0.5) for r in ("hyq", "hexapod") for c in ("flat", "bars")]}


def test_matrix_ranking_and_baseline_verdicts(tmp_path):
    (tmp_path / "bench").mkdir()
    (tmp_path / "bench" / "cells.json").write_text(json.dumps(_table()))
    text = write_report(tmp_path / "bench", tmp_path / "report").read_text()
    bars = text.split("### bars")[1].split("###")[0]
    assert "| hyq | [1.00 (10 s, CoT 2.00)](../bench/hyq-hyq-bars.mcap) | hyq needs a depth camera; hexapod has none |" in bars
    assert [r[0] for r in ranking(_table())] == ["hyq", "walk", "tactile"]  # tie at 0.50: lower CoT first
    hyq, tactile = baseline_lines(_table())
    assert hyq.startswith("- **hyq** beats `walk` on a course of its paper's obstacles (bars): **yes**, on bars on hyq "
                          "(1.00 vs 0.50).")
    assert "Not on: bars on hexapod: cannot run (hyq needs a depth camera; hexapod has none)" in hyq
    assert "**no**" in tactile and "bars on hyq: 0.50 vs 0.50" in tactile
    # and why: how the runs of both ended
    assert ("bars on hyq: 0.50 vs 0.50 (tactile reached the goal (1 of 2), got stuck (no progress) (1 of 2), "
            "0.10 m from the goal; walk reached the goal (1 of 2)") in tactile
    for png in ("success_rate.png", "cost_of_transport.png"):
        assert (tmp_path / "report" / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_cell_not_run_yet_is_pending_not_unrunnable():
    table = _table()
    pending = {"method": "tactile", "robot": "hexapod", "course": "bars", "reason": None, "runs": [], "failed": [],
               "pending": 2, "metrics": None, "representative_log": None}
    table["cells"] = [pending if (c["method"], c["robot"], c["course"]) == ("tactile", "hexapod", "bars") else c
                      for c in table["cells"]]
    tactile = baseline_lines(table)[1]
    assert "bars on hexapod: not run yet" in tactile and "cannot run (not run yet)" not in tactile


def test_heat_map_cells_say_cannot_run_apart_from_runs_left():
    assert heat_label(float("nan"), 0, ".2f") == "n/a"
    assert heat_label(float("nan"), 3, ".2f") == "3 left"
    assert heat_label(0.0, 2, ".2f") == "0.00 (2 left)"
    assert heat_label(0.5, 0, ".2f") == "0.50"


def test_a_failed_run_counts_as_no_success_in_the_ranking():
    table = _table()
    failed = {"method": "hyq", "robot": "hyq", "course": "bars", "reason": None, "runs": [], "pending": 0,
              "failed": [{"seed": 1000, "log": "a.mcap", "error": "controller hyq: no foothold"},
                         {"seed": 1001, "log": "b.mcap", "error": "controller hyq: no foothold"}],
              "metrics": None, "representative_log": None}
    table["cells"] = [failed if (c["method"], c["robot"], c["course"]) == ("hyq", "hyq", "bars") else c
                      for c in table["cells"]]
    hyq = next(r for r in ranking(table) if r[0] == "hyq")
    assert hyq[1:4] == (0.5, 2, 4)  # flat 1.00 and bars 0.00 (both runs failed), of 4 cells
    half = dict(_cell("hyq", "hyq", "bars", 1.0), failed=failed["failed"][:1])  # 2 at the goal, 1 failed
    assert cell_success_rate(half) == 2 / 3 and cell_success_rate(failed) == 0.0


def test_a_cell_with_a_failed_run_shows_it_as_no_success_everywhere(tmp_path):
    table = _table()
    for cell in table["cells"]:
        if (cell["method"], cell["robot"], cell["course"]) == ("tactile", "hyq", "bars"):  # 1 of 2 at the goal
            cell["failed"] = [{"seed": 1002, "log": "c.mcap", "error": "controller tactile: no plate"}]
    (tmp_path / "bench").mkdir()
    (tmp_path / "bench" / "cells.json").write_text(json.dumps(table))
    text = write_report(tmp_path / "bench", tmp_path / "report").read_text()
    bars = text.split("### bars")[1].split("###")[0]
    assert "| tactile | [0.33 (10 s, CoT 1.00, 1 failed)]" in bars  # 1 of 3, not 1 of the 2 measured
    assert "| tactile | hyq | bars | 3 | 0.33 |" in text
    tactile = baseline_lines(table)[1]
    assert ("bars on hyq: 0.33 vs 0.50 (tactile reached the goal (1 of 3), got stuck (no progress) (1 of 3), "
            "failed (1 of 3)") in tactile
