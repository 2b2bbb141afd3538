"""Hostile input around runs and their outputs (sensor loads, robot URDFs, --out and --plot paths,
report inputs, log metadata): one line naming the file and exit 2, never a traceback."""

import subprocess
import sys

import pytest

from conftest import SCENARIOS

MINIMAL = ("name: t\nduration_s: 0.2\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
           "controller: {name: walk, rate_hz: 120}\nsensors: [{name: pose, type: body_pose, rate_hz: 60}]\n")


def legbot(*args):
    """(exit code, stdout, stderr) of the CLI."""
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=120)
    return done.returncode, done.stdout, done.stderr


def assert_one_line(code, err, *expected):
    """Exit 2 and one error line holding each of ``expected``."""
    lines = err.strip().splitlines()
    assert code == 2 and "Traceback" not in err and len(lines) == 1, err
    assert all(text in lines[0] for text in expected), err


LIDARS = [("fine resolution", "1.0e-7", "found 57,600,000,000"), ("subnormal resolution", "5.0e-324", "found inf")]


@pytest.mark.parametrize("label,resolution,found", LIDARS, ids=[c[0] for c in LIDARS])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_lidar_casting_too_many_rays_is_refused(tmp_path, label, resolution, found, command):
    path = tmp_path / "s.yaml"
    path.write_text(MINIMAL)
    lidar = (f"sensors=[{{name: pose, type: body_pose, rate_hz: 60}}, "
             f"{{name: lidar, type: lidar, rate_hz: 10, horizontal_resolution_deg: {resolution}}}]")
    extra = ["--out", tmp_path / "x.mcap"] if command == "run" else []
    code, out, err = legbot(command, path, "--set", lidar, *extra)
    assert_one_line(code, err, f"{path}: sensors.1: rays per read: expected at most 1,048,576", found)
    assert not (tmp_path / "x.mcap").exists()


def test_the_largest_real_lidars_pass():
    from legbot.preflight import check_runnable
    from legbot.scenario import load_scenario

    check_runnable(load_scenario(SCENARIOS / "demo.yaml", ["sensors.7.n_beams=128",
                                                           "sensors.7.horizontal_resolution_deg=0.1"]))
