"""The run progress bar: towards the goal or the duration, whichever comes first; on a terminal
only, with an ETA; without a terminal, nothing but the final line."""

import os
import pty
import subprocess
import sys

import pytest

from legbot.progress import run_fraction

from conftest import SCENARIOS

RUN = [sys.executable, "-m", "legbot.cli", "run", str(SCENARIOS / "demo.yaml"), "--set", "duration_s=3"]


def test_fraction_is_the_larger_of_time_and_distance_to_the_goal():
    assert run_fraction(10.0, 100.0, (0.5, 0.0), (0.0, 0.0), (1.0, 0.0)) == pytest.approx(0.5)  # goal first
    assert run_fraction(80.0, 100.0, (0.1, 0.0), (0.0, 0.0), (1.0, 0.0)) == pytest.approx(0.8)  # time first
    assert run_fraction(5.0, 100.0, (-1.0, 0.0), (0.0, 0.0), (1.0, 0.0)) == pytest.approx(0.05)  # walked away
    assert run_fraction(200.0, 100.0, (1.0, 0.0), (0.0, 0.0), (1.0, 0.0)) == 1.0


def test_bar_on_a_terminal_and_only_the_final_line_without_one(tmp_path):
    plain = subprocess.run([*RUN, "--out", str(tmp_path / "a.mcap")], capture_output=True, text=True, timeout=120)
    assert plain.returncode == 0
    assert plain.stderr.count("\n") == 1 and plain.stderr.startswith("status timeout")
    leader, follower = pty.openpty()
    proc = subprocess.Popen([*RUN, "--out", str(tmp_path / "b.mcap")], stdout=subprocess.PIPE, stderr=follower,
                            env={**os.environ, "COLUMNS": "160"})
    os.close(follower)
    shown = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        shown += chunk
    proc.wait(timeout=120)
    text = shown.decode(errors="replace")
    assert proc.returncode == 0
    assert "ETA" in text and "m to the goal" in text and "%" in text and "status timeout" in text
