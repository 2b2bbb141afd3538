"""`legbot validate` refuses what `legbot run` refuses, with the same lines, before any world
exists; sensor defaults are the devices' rates; slow sensors get a one-line cost estimate."""

import subprocess
import sys

import pytest

from legbot.errors import UserError
from legbot.preflight import check_runnable, cost_line, missing_meshes, sensor_cost
from legbot.scenario import default_rate, load_scenario

from conftest import SCENARIOS

DEMO = SCENARIOS / "demo.yaml"
TITAN8 = SCENARIOS / "titan8" / "6.1-stride.yaml"


def legbot(*args):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *args], capture_output=True, text=True,
                          timeout=120)
    return done.returncode, done.stdout, done.stderr


REFUSED = [
    ("walk without a body_pose sensor", DEMO, ["sensors=[{name: cam, type: camera}]"],
     "controller 'walk' needs sensors of type body_pose"),
    ("titan8 on the hexapod", TITAN8, ["robot.name=hexapod", "sensors.0.link=base", "sensors.1.link=base",
                                       "sensors.2.link=base", "sensors.3.link=base"],
     "controller titan8: robot 'hexapod' must have the legs LF, RF, LH, RH"),
    ("a sensor on a link the robot lacks", DEMO, ["sensors.1.link=tail"], "sensors.1.link: robot has no link 'tail'"),
    ("a sensor named like a link", DEMO, ["sensors.1.name=LF_foot"], "sensors.1.name: 'LF_foot' is a link"),
    ("contact links not found", DEMO, ["sensors.4.suffix=_plate"], "no link whose name ends with '_plate'"),
    ("a step beyond the legs' reach", DEMO, ["controller.params.step_length_m=0.1",
                                                  "controller.params.step_height_m=0.09"],
     "controller.params: step_length_m 0.1 m with step_height_m 0.09 m is beyond the reach"),
    ("titan8 camera parameter naming no camera", TITAN8, ["controller.params.camera=eye"],
     "controller.params.camera: expected the name of a camera sensor (camera), found 'eye'"),
]


@pytest.mark.parametrize("what, scenario, overrides, expected", REFUSED, ids=[r[0] for r in REFUSED])
def test_check_runnable_refuses_before_any_world(what, scenario, overrides, expected):
    loaded = load_scenario(scenario, overrides)
    with pytest.raises(UserError) as caught:
        check_runnable(loaded)
    assert any(expected in line and line.startswith(str(scenario)) for line in caught.value.problems), \
        caught.value.problems


def test_validate_and_run_print_the_same_lines(tmp_path):
    sets = ["--set", "sensors=[{name: cam, type: camera}]"]
    code_v, out_v, err_v = legbot("validate", str(DEMO), *sets)
    code_r, out_r, err_r = legbot("run", str(DEMO), "--quiet", "--out", str(tmp_path / "x.mcap"), *sets)
    assert code_v == code_r == 2
    assert "ok" not in out_v and out_r == ""
    assert err_v == err_r and err_v.count("\n") == 1 and "Traceback" not in err_v
    assert not (tmp_path / "x.mcap").exists()


def test_shipped_scenarios_pass_the_run_checks():
    for path in [DEMO, TITAN8, SCENARIOS / "hexapod" / "wave-high-large-1m.yaml"]:
        check_runnable(load_scenario(path))


def test_sensor_defaults_are_the_devices_rates_within_the_physics_rate():
    loaded = load_scenario(DEMO, ["sensors=[{name: pose, type: body_pose}, {name: l, type: lidar},"
                                  " {name: i, type: imu}, {name: t, type: tof}]"])
    rates = {s.name: s.rate_hz for s in loaded.sensors}
    assert rates == {"pose": 80.0, "l": 10.0, "i": 240.0, "t": 40.0}  # device 100, 10, 400, 45 Hz at 240 Hz physics
    assert default_rate(10.0, 1 / 1000) == 10.0 and default_rate(400.0, 1 / 1000) == pytest.approx(333.33, abs=0.01)
    explicit = load_scenario(DEMO)
    assert explicit.sensor("lidar").rate_hz == 2.0  # a rate the scenario sets is kept


def test_cost_estimate_only_for_slow_sensors():
    cheap = load_scenario(DEMO)
    assert cost_line(cheap) is None
    slow = load_scenario(DEMO, ["sensors.7.rate_hz=60", "sensors.7.horizontal_resolution_deg=0.2"])
    rays, pixels, wall = sensor_cost(slow)
    assert rays == pytest.approx(16 * 1800 * 60 + 19 * 10) and pixels == 160 * 120 * 2
    line = cost_line(slow)
    assert "1,728,190 rays" in line and "\n" not in line and f"{wall:.1f} s of wall time" in line
    code, out, err = legbot("validate", str(DEMO), "--set", "sensors.7.rate_hz=60",
                            "--set", "sensors.7.horizontal_resolution_deg=0.2")
    assert code == 0 and out.strip().endswith("ok") and err.strip() == line


def test_mesh_files_the_urdf_names_must_exist(tmp_path):
    (tmp_path / "leg.stl").write_bytes(b"solid x\nendsolid x\n")
    urdf = tmp_path / "r.urdf"
    urdf.write_text('<robot name="r"><link name="a"><visual><geometry><mesh filename="leg.stl"/></geometry>'
                    '</visual><collision><geometry><mesh filename="file://gone.obj"/></geometry></collision>'
                    '</link></robot>')
    assert missing_meshes(urdf) == [f"{urdf}: mesh filename 'file://gone.obj': file not found"]
