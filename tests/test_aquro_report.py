"""`legbot report aquro`: the report is built from logs alone and says when there are none."""

import pytest

from legbot.errors import UserError
from legbot.reports.aquro import write_report
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS


def test_report_from_a_ramp_log(tmp_path):
    logs = tmp_path / "logs"
    run_scenario(load_scenario(SCENARIOS / "aquro" / "ramp.yaml", ["duration_s=8",
                               "controller.params.stimulus={start: 1.5, per_step: 0.001}"]), logs / "ramp.mcap")
    text = write_report(logs, tmp_path / "out").read_text()
    assert "## Gaits along the S_STIM ramp" in text and "Scenario aquro-ramp (seed 0)" in text
    assert "| gait | start (s)" in text
    assert "lowest mean duty factor" in text  # what an amble (duty < 0.5) would need, from the log
    assert (tmp_path / "out" / "ramp.png").stat().st_size > 5000


def test_no_logs_is_a_one_line_error(tmp_path):
    with pytest.raises(UserError, match="no .mcap logs"):
        write_report(tmp_path, tmp_path / "out")
