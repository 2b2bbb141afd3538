"""Hostile controller and sensor parameters (controller.params.*, a sensor type's fields): each refused
by `legbot validate` with one line naming the file and the field, exit code 2, before any simulation."""

import pytest

from test_hostile_scenario_fields import assert_one_line, validate

AQURO = "scenarios/aquro/base.yaml"
DEMO = "scenarios/demo.yaml"
CENTAURO = "scenarios/centauro/A.yaml"
HEXAPOD = "scenarios/hexapod/wave-low-small-1m.yaml"
HYQ = "scenarios/hyq/bars.yaml"

BAD = [
    # a name of another sensor's type stopped the run at its first step (KeyError 'force'), a name no
    # sensor has left the CPG without contact feedback for the whole run
    ("cpg contact_sensor of a body_pose", AQURO, "controller.params.contact_sensor=pose",
     "scenarios/aquro/base.yaml: controller.params.contact_sensor: expected the name of a foot_contact sensor "
     "(feet) or \"\" for the first, found 'pose'"),
    ("cpg contact_sensor unknown", AQURO, "controller.params.contact_sensor=nosuch",
     "controller.params.contact_sensor: expected the name of a foot_contact sensor (feet)"),
    # an injury after the longest run never came; a leg injured twice
    ("cpg injury past the longest run", AQURO, "controller.params.injured=[{leg: RF, at_step: 4611686018427387904}]",
     "controller.params.injured.0.at_step: expected a value <= 10000000, found 4611686018427387904"),
    ("cpg leg injured twice", AQURO, "controller.params.injured=[{leg: RF, at_step: 1}, {leg: RF, at_step: 5}]",
     "scenarios/aquro/base.yaml: controller.params.injured.1.leg: expected each leg once, found 'RF' again"),
    # a ramp starting above its cap began at the cap: start was silently ignored
    ("cpg ramp start above max", AQURO, "controller.params.stimulus={start: 5, per_step: 0.001, max: 4}",
     "controller.params.stimulus: max: expected a value >= start (5) for a ramp, found 4"),
    # feet the contact sensor does not sense read as swinging with no force for the whole run
    ("cpg contact sensor on one foot", AQURO, "sensors.0.links=[LF_foot]",
     "scenarios/aquro/base.yaml: sensors.feet.links: expected the foot links of every leg the cpg controller steps "
     "(RF_foot, LH_foot, RH_foot missing), found ['LF_foot']"),
    ("cpg contact sensor on shins", AQURO, "sensors.0.suffix=_shin",
     "sensors.feet.links: expected the foot links of every leg the cpg controller steps (LF_foot, RF_foot, LH_foot, "
     "RH_foot missing), found the links ending with '_shin'"),
    ("duplicate foot link", AQURO, "sensors.0.links=[LF_foot, RF_foot, LH_foot, RH_foot, LF_foot]",
     "sensors.feet.links.4: expected each link once, found 'LF_foot' again"),
    ("duplicate plate link", AQURO, "sensors.1.links=[LF_tactile, LF_tactile]",
     "sensors.hooks.links.1: expected each link once, found 'LF_tactile' again"),
    # the float z-buffer: NaN depths in every image
    ("camera near 1e-300", DEMO, "sensors.6.near_m=1.0e-300", "sensors.6.near_m: expected a value >= 0.001 m"),
    ("camera far 1e23", DEMO, "sensors.6.far_m=99999999999999999999999", "sensors.6.far_m: expected a value <= 1000.0 m"),
    # walk: a turn per stroke the legs cannot follow stopped the run (UnreachableError, exit 1); 1e23 deg
    # wrapped to a random angle
    ("walk turn 1e23 deg", DEMO, "controller.params.max_turn_deg=99999999999999999999999",
     "controller.params.max_turn_deg: expected a value <= 180 deg, found 1e+23"),
    ("walk turn beyond reach", DEMO, "controller.params.max_turn_deg=60",
     "scenarios/demo.yaml: controller.params.max_turn_deg: expected a turn per stroke the legs of robot 'hexapod' "
     "reach with step_length_m 0.05 m, found 60 deg: leg "),
    # a stroke ramp longer than the longest run: a walk that never got going, exit 0
    ("walk ramp 1e23 cycles", DEMO, "controller.params.ramp_cycles=99999999999999999999999",
     "scenarios/demo.yaml:16: controller.params: ramp_cycles: expected at most 26001 cycles of period_s 3.846 s "
     "(100,000 s, the longest run), found 1e+23"),
    # a gait cycle longer than the longest run: a walk that never took a step, exit 0
    ("tactile speed 1e-300", HEXAPOD, "controller.params.speed_mps=1.0e-300",
     "scenarios/hexapod/wave-low-small-1m.yaml: controller.params.speed_mps: expected a speed that completes a gait "
     "cycle within 100,000 s (the longest run) at 20 steps per metre, at least 5e-07 m/s, found 1e-300 m/s"),
    # hyq: a step frequency beyond the control rate samples the gait clock at random phases; a vision cap
    # below the blind step height lowers every swing it corrects
    ("hyq frequency 1e23", HYQ, "controller.params.frequency_hz=99999999999999999999999",
     "controller.params.frequency_hz: expected at most half the control rate (120 Hz, a stance and a swing of one "
     "control step each), found 1e+23 Hz"),
    ("hyq cap below step height", HYQ, "controller.params.max_step_height_m=0.05",
     "controller.params.max_step_height_m: expected at least step_height_m (0.12 m), found 0.05 m"),
    # centauro: an empty list of tries, an IndexError at the first plan
    ("centauro no tucks", CENTAURO, "controller.params.planner.tucks_m=[]",
     "controller.params.planner: tucks_m: expected a list of at least one distance, found an empty list"),
    ("centauro no top rollbacks", CENTAURO, "controller.params.planner.top_rollbacks_m=[]",
     "controller.params.planner: top_rollbacks_m: expected a list of at least one distance"),
    ("centauro no pelvis heights", CENTAURO, "controller.params.planner.body_heights_m=[]",
     "controller.params.planner: body_heights_m: expected a list of at least one distance"),
    ("centauro negative tuck", CENTAURO, "controller.params.planner.tucks_m=[-1]",
     "controller.params.planner.tucks_m: expected a value >= 0 m, found -1.0"),
    # a pelvis too high for the legs: NaN swing paths, no step ever planned
    ("centauro pelvis out of reach", CENTAURO, "controller.params.planner.body_heights_m=[0.719, 1.0]",
     "scenarios/centauro/A.yaml: controller.params.planner.body_heights_m.1: expected a pelvis height at which "
     "the legs reach the ground at step_half_track_m 0.35 m, found 1 m"),
    ("centauro negative pelvis", CENTAURO, "controller.params.planner.body_heights_m=[-1]",
     "controller.params.planner.body_heights_m: expected a value > 0 m, found -1.0"),
    # the segmentation: a reversed crop kept no point (the robot drove blind into the obstacle)
    ("centauro reversed crop ahead", CENTAURO, "controller.params.segmentation.crop_ahead_m=[2, 1]",
     "controller.params.segmentation: crop_ahead_m: expected a range [min, max] with min < max, found [2, 1]"),
    ("centauro empty crop z", CENTAURO, "controller.params.segmentation.crop_z_m=[1, 1]",
     "controller.params.segmentation: crop_z_m: expected a range [min, max] with min < max, found [1, 1]"),
    ("centauro crop beyond 100 m", CENTAURO, "controller.params.segmentation.crop_side_m=1.0e+200",
     "controller.params.segmentation.crop_side_m: expected a value <= 100.0 m"),
    # tiny cells: Open3D's 'voxel_size is too small', an int64 overflow of the height map, DBSCAN's
    # 'negative elements', numpy's 'Maximum allowed dimension exceeded' in the occupancy grid
    ("centauro voxel 1e-300", CENTAURO, "controller.params.segmentation.voxel_m=1.0e-300",
     "controller.params.segmentation.voxel_m: expected a value >= 0.001 m, found 1e-300"),
    ("centauro map cell 1e-300", CENTAURO, "controller.params.segmentation.cell_m=1.0e-300",
     "controller.params.segmentation.cell_m: expected a value >= 0.001 m"),
    ("centauro cluster eps 1e-300", CENTAURO, "controller.params.segmentation.cluster_eps_m=1.0e-300",
     "controller.params.segmentation.cluster_eps_m: expected a value >= 0.001 m"),
    ("centauro grid cell 1e-300", CENTAURO, "controller.params.grid_cell_m=1.0e-300",
     "controller.params.grid_cell_m: expected a value >= 0.01 m"),
    ("centauro inflation 1e23", CENTAURO, "controller.params.inflation_margin_m=99999999999999999999999",
     "controller.params.inflation_margin_m: expected a value <= 1.0 m"),
]


@pytest.mark.parametrize("scenario, setting, expected", [case[1:] for case in BAD], ids=[case[0] for case in BAD])
def test_hostile_param_is_refused_naming_the_field(scenario, setting, expected):
    code, lines, _ = validate(scenario, "--set", setting)
    assert_one_line(code, lines, expected)
