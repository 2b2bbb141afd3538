# Sensor kit of aquro (aquro paper, as in scenarios/aquro/tof-base.yaml): paw force spheres and hook
# switches, the quad-ToF head (62 x 45 deg, 0.1-4 m; 224 x 171 px subsampled to 56 x 43), body_pose
# and joint_state.
robot: aquro
sensors:
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: hooks, type: tactile, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 60}
  - {name: joints, type: joint_state, rate_hz: 120}
  - {name: tof_outer_left, type: tof, link: tof_outer_left_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_inner_left, type: tof, link: tof_inner_left_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_inner_right, type: tof, link: tof_inner_right_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
  - {name: tof_outer_right, type: tof, link: tof_outer_right_mount, rate_hz: 30, width: 56, height: 43, hfov_deg: 62, vfov_deg: 45, min_range_m: 0.1, max_range_m: 4.0}
