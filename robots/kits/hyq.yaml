# Sensor kit of hyq (hyq paper sec. VII, as in scenarios/hyq/base.yaml): the RGB-D camera on the
# pan-tilt head tilted 60 deg down (160 x 120 px, the Xtion's 58 x 45 deg, 2 cm depth noise);
# foot contacts; body_pose at the trot's control rate; joint_state.
# Added for the benchmark (not on the paper's robot): sonar_left / sonar_right, two ultrasonic
# rangers of the HC-SR04 class (titan8's 600 mm range and 10 deg cone, a few grams against 80 kg)
# on the trunk's front face, so that the titan8 rule (camera + rangers) can run on HyQ.
robot: hyq
sensors:
  - {name: head_camera, type: camera, link: camera_link, xyz: [0.025, 0, 0], rpy_deg: [0, 60, 0], rate_hz: 10,
     width: 160, height: 120, hfov_deg: 58, vfov_deg: 45, near_m: 0.05, far_m: 3.0, depth_noise_std_m: 0.02}
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 240}
  - {name: joints, type: joint_state, rate_hz: 120}
  - {name: sonar_left, type: ultrasonic, xyz: [0.505, 0.1, -0.03], rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
  - {name: sonar_right, type: ultrasonic, xyz: [0.505, -0.1, -0.03], rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
