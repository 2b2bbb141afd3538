# AQuRo with its quad-ToF head: four tof sensors (paper Table 3: 62 x 45 deg, 0.1-4 m; the
# 224 x 171 pixels are subsampled 4x per axis to 56 x 43 here to keep runs fast) merged into one
# cloud, a DD-GNG topological map over it at 30 Hz (the sensors run up to 45 fps), step-on affordances from its facets.
extends: base.yaml
name: aquro-tof
description: CPG walking with the quad-ToF DD-GNG map (no obstacle)
duration_s: 12
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 2.0}
    perception_hz: 30
sensors:
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: hooks, type: tactile, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 60}
  - {name: tof_outer_left, type: tof, link: tof_outer_left_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_inner_left, type: tof, link: tof_inner_left_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_inner_right, type: tof, link: tof_inner_right_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_outer_right, type: tof, link: tof_outer_right_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
