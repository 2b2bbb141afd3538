"""The quick variant of `make reproduce-hexapod`: a real sweep of the tactile method against
the blind baseline, and the report written from its logs."""

import pytest

from legbot.reports.hexapod import _usable, load_rows, relative_errors, write_report
from legbot.sweep import load_sweep, run_sweep

from conftest import SCENARIOS


@pytest.fixture(scope="module")
def quick_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("hexapod-quick")
    rows = run_sweep(load_sweep(SCENARIOS / "hexapod" / "sweep-quick.yaml"), out, jobs=2)
    assert not [r for r in rows if r["error"]]
    return out


def test_method_beats_the_blind_baseline(quick_sweep):
    method, blind, ratio = relative_errors(load_rows(quick_sweep))
    assert method["n"] == blind["n"] == 4
    assert ratio < 0.8  # the paper halves it (0.5); the issue asks for <= 0.6 over the full design


def test_report_is_written_with_tables_and_plots(quick_sweep, tmp_path):
    path = write_report(quick_sweep, tmp_path / "report")
    text = path.read_text()
    assert "| with the method |" in text and "| low density, small, 1m | wave |" in text
    for png in ("conditions.png", "quadrants.png"):
        assert (tmp_path / "report" / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_an_interrupted_run_is_not_a_result():
    """A run stopped by Ctrl-C ends mid-walk: its error must not enter the report's means."""
    rows = [{"status": status, "final_error.distance_m": 0.2, "relative_error": 0.2, "controller.params.enabled": True}
            for status in ("finished", "goal", "fall", "interrupted")]
    assert [r["status"] for r in _usable(rows)] == ["finished", "goal", "fall"]
