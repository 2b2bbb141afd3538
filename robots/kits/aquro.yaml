# Sensor kit of aquro (aquro paper, as in scenarios/aquro/tof-base.yaml): paw force spheres and hook
# switches, the quad-ToF head (62 x 45 deg, 0.1-4 m; 224 x 171 px subsampled to 56 x 43), body_pose
# and joint_state.
# Added for the benchmark (not on the paper's robot), so that the depth-camera and ranger methods
# can run on it, all within a few percent of its 7 kg:
# - head_camera: an RGB-D camera of the RealSense D435 class (72 g; 69 x 42 deg colour view,
#   0.2-3 m useful depth; images down-sampled to 160 x 120 like hyq's Xtion, 2 cm depth noise) on
#   top of the head, 35 deg below the horizon (the head is pitched 70 deg down): it sees the
#   ground from about 0.2 m to 1.5 m ahead, which the foothold classifier (hyq) and the
#   obstacle sizing of the titan8 rule both need. The ToF head is not a substitute: its pico
#   flexx boards give no colour image and look 70 deg down (the inner pair 90), at the fore
#   paws' landing points.
# - sonar_left / sonar_right: two ultrasonic rangers of the HC-SR04 class (8.5 g each; titan8's
#   600 mm range and 10 deg cone) on the body's front corners, beside the neck.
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
  - {name: head_camera, type: camera, link: head, xyz: [0, 0, 0.045], rpy_deg: [0, -35, 0], rate_hz: 10,
     width: 160, height: 120, hfov_deg: 69, vfov_deg: 42, near_m: 0.2, far_m: 3.0, depth_noise_std_m: 0.02}
  - {name: sonar_left, type: ultrasonic, xyz: [0.235, 0.07, -0.02], rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
  - {name: sonar_right, type: ultrasonic, xyz: [0.235, -0.07, -0.02], rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
