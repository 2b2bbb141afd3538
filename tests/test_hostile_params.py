"""Hostile controller and sensor parameters (controller.params.*, a sensor type's fields): each refused
by `legbot validate` with one line naming the file and the field, exit code 2, before any simulation."""

import pytest

from test_hostile_scenario_fields import assert_one_line, validate

AQURO = "scenarios/aquro/base.yaml"
DEMO = "scenarios/demo.yaml"

BAD = [
    # a name of another sensor's type stopped the run at its first step (KeyError 'force'), a name no
    # sensor has left the CPG without contact feedback for the whole run
    ("cpg contact_sensor of a body_pose", AQURO, "controller.params.contact_sensor=pose",
     "scenarios/aquro/base.yaml: controller.params.contact_sensor: expected the name of a foot_contact sensor "
     "(feet) or \"\" for the first, found 'pose'"),
    ("cpg contact_sensor unknown", AQURO, "controller.params.contact_sensor=nosuch",
     "controller.params.contact_sensor: expected the name of a foot_contact sensor (feet)"),
    # the float z-buffer: NaN depths in every image
    ("camera near 1e-300", DEMO, "sensors.6.near_m=1.0e-300", "sensors.6.near_m: expected a value >= 0.001 m"),
    ("camera far 1e23", DEMO, "sensors.6.far_m=99999999999999999999999", "sensors.6.far_m: expected a value <= 1000.0 m"),
]


@pytest.mark.parametrize("scenario, setting, expected", [case[1:] for case in BAD], ids=[case[0] for case in BAD])
def test_hostile_param_is_refused_naming_the_field(scenario, setting, expected):
    code, lines, _ = validate(scenario, "--set", setting)
    assert_one_line(code, lines, expected)
