"""Files legbot may not read or write: a scenario, log, report input or summary without the
permission is one line naming the file and exit 2, never a traceback.

The tests run as root, whom file modes do not stop, so each command runs in a Python whose open()
refuses every file whose real path ends in ".locked" with the PermissionError the system gives a
user without the permission."""

import shutil
import subprocess
import sys

import pytest

SCENARIO = ("name: ok\nseed: 0\nduration_s: 0.2\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
            "controller: {name: walk, rate_hz: 120, params: {gait: wave}}\n"
            "sensors:\n  - {name: pose, type: body_pose, rate_hz: 60}\n")

REFUSING_OPEN = """
import builtins, io, os, sys
_open = io.open
def refusing_open(file, *args, **kwargs):
    if isinstance(file, (str, bytes, os.PathLike)) and os.path.realpath(os.fsdecode(file)).endswith(".locked"):
        raise PermissionError(13, "Permission denied", os.fsdecode(file))
    return _open(file, *args, **kwargs)
builtins.open = io.open = refusing_open
sys.argv[0] = "legbot"
from legbot.cli import main
main()
"""


def legbot(*args, cwd, refuse=True):
    command = [sys.executable, "-c", REFUSING_OPEN, *args] if refuse else [sys.executable, "-m", "legbot.cli", *args]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=cwd)
    return done.returncode, done.stdout, done.stderr


def one_error_line(code, err, expected_code=2):
    lines = err.strip().splitlines()
    assert code == expected_code and "Traceback" not in err and len(lines) == 1, err
    return lines[0]


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    """A finished two-run sweep of a short scenario, copied for each test that edits it."""
    root = tmp_path_factory.mktemp("sweep")
    (root / "s.yaml").write_text(SCENARIO)
    (root / "sw.yaml").write_text("base: s.yaml\nseeds: [0, 1]\n")
    code, _, err = legbot("sweep", "sw.yaml", "--out", "out", cwd=root, refuse=False)
    assert code == 0, err
    return root


@pytest.fixture
def workdir(tmp_path, sweep_dir):
    shutil.copytree(sweep_dir, tmp_path, dirs_exist_ok=True)
    return tmp_path


def lock(path):
    """Move ``path`` to PATH.locked and leave a symlink to it, so it is unreadable under its own name."""
    locked = path.with_name(path.name + ".locked")
    path.rename(locked)
    path.symlink_to(locked.name)


@pytest.mark.parametrize("command", [["run", "s.yaml"], ["validate", "s.yaml"], ["sweep", "sw.yaml"],
                                     ["benchmark", "s.yaml"]], ids=lambda c: c[0])
def test_an_unreadable_scenario_or_sweep_file_is_one_line(workdir, command):
    lock(workdir / command[1])
    line = one_error_line(*legbot(*command, cwd=workdir)[::2])
    assert line == f"error: {command[1]}: cannot read the file: Permission denied", line


def test_an_unreadable_base_scenario_names_the_extends_line(workdir):
    (workdir / "child.yaml").write_text("extends: s.yaml\nname: child\n")
    lock(workdir / "s.yaml")
    line = one_error_line(*legbot("validate", "child.yaml", cwd=workdir)[::2])
    assert line == "error: child.yaml:1: extends: s.yaml: cannot read the file: Permission denied", line


def test_an_unreadable_log_is_one_line(workdir):
    lock(workdir / "out" / "base-seed0.mcap")
    line = one_error_line(*legbot("analyze", "out/base-seed0.mcap", cwd=workdir)[::2])
    assert line == "error: out/base-seed0.mcap: cannot open the log: Permission denied", line


def test_an_unreadable_summary_stops_the_report_in_one_line(workdir):
    lock(workdir / "out" / "summary.json")
    line = one_error_line(*legbot("report", "hexapod", "out", cwd=workdir)[::2])
    assert line == "error: out/summary.json: cannot read the file: Permission denied", line


def test_a_summary_the_sweep_cannot_write_is_one_line_and_the_logs_stay(workdir):
    lock(workdir / "out" / "summary.json")
    line = one_error_line(*legbot("sweep", "sw.yaml", "--out", "out", cwd=workdir)[::2])
    assert line == "error: out/summary.json: cannot write the sweep's summary (Permission denied); the run " \
                   "logs are in out", line
    assert (workdir / "out" / "base-seed0.mcap").is_file() and (workdir / "out" / "base-seed1.mcap").is_file()


def test_an_unreadable_log_in_a_resumed_sweep_is_run_again(workdir):
    """The log cannot be read, so it is not known to be complete: the sweep runs it again, and a
    log it cannot write is that run's failure (exit 1), not the sweep's end."""
    (workdir / "out" / "base-seed0.analysis.json").unlink()
    lock(workdir / "out" / "base-seed0.mcap")
    code, _, err = legbot("sweep", "sw.yaml", "--out", "out", cwd=workdir)
    assert code == 1 and "Traceback" not in err, err
    assert "base-seed0.mcap: failed: " in err and "cannot write the log: Permission denied" in err, err
    assert "2 runs (1 failed)" in err, err
