# AQuRo paper, Climbing on Vertical Ladder / Fig. 14A (detection only): the robot stands before a
# vertical ladder (rails and four 2.5 cm rungs 0.2 m apart) and finds its rungs in the DD-GNG map.
# The neck's sagittal actuator is emulated by mounting the four ToF sensors 70 deg up from the
# head's 70 deg down (level; the inner pair 90 deg up from its extra 20 deg tilt,
# robots/make_aquro.py), so they see the ladder 0.65 m ahead rather than the feet.
extends: tof-base.yaml
name: aquro-ladder
description: vertical-ladder rung detection from the topological map (paper Fig. 14A)
duration_s: 4
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 0.0}
    perception_hz: 30
    detect_rungs: true
sensors:
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 60}
  - {name: tof_outer_left, type: tof, link: tof_outer_left_mount, rpy_deg: [0, -70, 0], rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_inner_left, type: tof, link: tof_inner_left_mount, rpy_deg: [0, -90, 0], rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_inner_right, type: tof, link: tof_inner_right_mount, rpy_deg: [0, -90, 0], rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_outer_right, type: tof, link: tof_outer_right_mount, rpy_deg: [0, -70, 0], rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
obstacles:
  - {type: box, position: [1.0, 0.23], size: [0.03, 0.03, 1.0]}
  - {type: box, position: [1.0, -0.23], size: [0.03, 0.03, 1.0]}
  - {type: box, position: [1.0, 0.0], size: [0.025, 0.43, 0.025], z: 0.15}
  - {type: box, position: [1.0, 0.0], size: [0.025, 0.43, 0.025], z: 0.35}
  - {type: box, position: [1.0, 0.0], size: [0.025, 0.43, 0.025], z: 0.55}
  - {type: box, position: [1.0, 0.0], size: [0.025, 0.43, 0.025], z: 0.75}
