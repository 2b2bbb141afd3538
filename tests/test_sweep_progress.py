"""The sweep's progress: on a terminal runs done, failed and running with an ETA (rich); without
one, nothing but failures and the final line."""

import io
import pathlib
import subprocess
import sys

import yaml
from rich.console import Console

from legbot.sweep import RunSpec
from legbot.sweep_progress import SweepProgress

from conftest import SCENARIOS


def run_named(name):
    return RunSpec((), (), 0, pathlib.Path(f"/tmp/{name}.mcap"))


def test_terminal_bar_shows_done_failed_running_and_eta():
    screen = io.StringIO()
    progress = SweepProgress(Console(file=screen, force_terminal=True, width=140, color_system=None))
    progress.start(total=5, done=1)  # one run complete from an earlier sweep
    a, b, c = run_named("a"), run_named("b"), run_named("c")
    for run in (a, b, c):
        progress.started(run)
    progress.finished(a, None)
    progress.finished(b, "ValueError: boom")
    progress.tick()
    progress.close()
    text = screen.getvalue()
    last = text.rsplit("\r", 1)[-1]
    assert "b.mcap: failed: ValueError: boom" in text
    assert "3/5 runs" in last and "1 failed" in last and "1 running" in last and "ETA" in last


def test_without_a_terminal_only_the_final_line(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump({"base": str(SCENARIOS / "demo.yaml"), "seeds": [0, 1],
                                     "set": {"duration_s": 0.5, "sensors": [{"name": "pose", "type": "body_pose"}]}}))
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "sweep", str(sweep), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stderr.strip().splitlines() == [f"2 runs (0 failed); summary in {tmp_path / 'o' / 'summary.csv'}"]
