"""Ctrl-C and SIGTERM: a sweep stops (running runs end `interrupted` with complete logs, queued
runs do not start, the summary is written, exit 130) and a re-run redoes what was stopped;
`legbot run` exits 130 after writing its complete log."""

import csv
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from legbot.analysis.analyze import analyze

from conftest import SCENARIOS

LIGHT = {"termination.stuck": False, "sensors": [{"name": "pose", "type": "body_pose"}]}


def write_sweep(path, duration_s):
    path.write_text(yaml.safe_dump({
        "base": str(SCENARIOS / "demo.yaml"),
        "grid": {"controller.params.step_length_m": [0.05, 0.08]},
        "seeds": [0, 1],
        "set": {**LIGHT, "duration_s": duration_s},
    }))
    return path


def start(*args):
    """The legbot CLI in its own process group, as a shell starts a foreground job."""
    return subprocess.Popen([sys.executable, "-m", "legbot.cli", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)


def wait_for_logs(directory, count, timeout=60.0):
    """Wait until ``count`` logs in ``directory`` have data (their runs are stepping)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        logs = [p for p in directory.glob("*.mcap") if p.stat().st_size > 50_000]
        if len(logs) >= count:
            return logs
        time.sleep(0.2)
    raise AssertionError(f"{count} runs did not start within {timeout} s")


@pytest.mark.parametrize("how", ["SIGINT to the process", "SIGTERM to the process", "Ctrl-C to the group"])
def test_a_stopped_sweep_writes_its_summary_and_exits_130(tmp_path, how):
    sweep, out = write_sweep(tmp_path / "sweep.yaml", 300.0), tmp_path / "out"
    process = start("sweep", str(sweep), "--jobs", "2", "--out", str(out))
    running = wait_for_logs(out, 2)
    if how == "Ctrl-C to the group":
        os.killpg(process.pid, signal.SIGINT)  # what a terminal sends: the sweep and its runs
    else:
        process.send_signal(signal.SIGINT if how.startswith("SIGINT") else signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "Traceback" not in err
    assert sorted(out.glob("*.mcap")) == sorted(running)  # the queued runs never started
    for log in running:
        result = analyze(log)
        assert (result.status, result.complete) == ("interrupted", True)
    with open(out / "summary.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [row["status"] for row in rows] == ["interrupted", "interrupted"]
    assert err.strip().splitlines()[-1].startswith("interrupted (2 runs stopped")

    if how != "SIGINT to the process":
        return
    stamps = {log: log.stat().st_mtime_ns for log in running}
    write_sweep(sweep, 1.0)  # same runs (same log names), shorter, so the re-run is quick
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "sweep", str(sweep), "--out", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert all(log.stat().st_mtime_ns != stamps[log] for log in running)  # interrupted: run again
    with open(out / "summary.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [row["status"] for row in rows] == ["timeout"] * 4


def test_ctrl_c_ends_a_run_with_a_complete_log_and_exit_130(tmp_path):
    log = tmp_path / "run.mcap"
    process = start("run", str(SCENARIOS / "demo.yaml"), "--out", str(log), "--set", "duration_s=300")
    wait_for_logs(tmp_path, 1)
    os.killpg(process.pid, signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert out.strip() == str(log) and "Traceback" not in err
    result = analyze(log)
    assert (result.status, result.complete) == ("interrupted", True)


#: The console script's body, with a line on stderr once the light entry module is in (a SIGINT before
#: that lands in Python's start-up or the script's own two imports, a few milliseconds legbot cannot guard;
#: the same holds for the few bytecodes between the line and main's try, so the test waits 10 ms at least).
ENTRY = "import sys; from legbot.entry import main; sys.stderr.write('up\\n'); sys.stderr.flush(); main()"


@pytest.mark.parametrize("delay_s", [0.01, 0.05, 0.15, 0.3])
def test_ctrl_c_while_the_cli_loads_is_one_line_and_exit_130(tmp_path, delay_s):
    # At 0 to 0.3 s the CLI is still importing click, yaml, numpy and pybullet; later it is running,
    # which ends with 130 too: whenever the signal lands, there is no traceback.
    process = subprocess.Popen([sys.executable, "-c", ENTRY, "run", str(SCENARIOS / "demo.yaml"),
                                "--out", str(tmp_path / "run.mcap"), "--set", "duration_s=300", "--set",
                                "sensors=[{name: pose, type: body_pose}]"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert process.stderr.readline() == "up\n"
    time.sleep(delay_s)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1] == "aborted" or "interrupted" in err, err


def test_the_console_script_is_the_light_entry_module():
    import tomllib

    with open(SCENARIOS.parent / "pyproject.toml", "rb") as handle:
        scripts = tomllib.load(handle)["project"]["scripts"]
    assert scripts["legbot"] == "legbot.entry:main"


LATE_SIGNAL = """
import os, signal, sys
from legbot.recording.writer import Recorder
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

close = Recorder.close


def close_after_a_late_signal(self):
    os.kill(os.getpid(), signal.SIGTERM)  # lands while the log is being closed
    close(self)


Recorder.close = close_after_a_late_signal
signal.signal(signal.SIGTERM, signal.default_int_handler)  # as in a sweep's worker
run_scenario(load_scenario(sys.argv[1], ["duration_s=0.5", "sensors=[{name: pose, type: body_pose}]"]), sys.argv[2])
"""


def test_a_signal_while_the_log_is_closed_does_not_cut_it(tmp_path):
    # A sweep's SIGTERM that follows a terminal's Ctrl-C can land late, after the step loop ended:
    # the run's signal handlers stay until its log is closed.
    log = tmp_path / "late.mcap"
    done = subprocess.run([sys.executable, "-c", LATE_SIGNAL, str(SCENARIOS / "demo.yaml"), str(log)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert analyze(log).complete
