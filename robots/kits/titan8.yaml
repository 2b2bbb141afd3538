# Sensor kit of titan8 (titan8 paper sec. 2-3, as in scenarios/titan8/base.yaml): the 320 x 240 camera
# on the body front pitched 15 deg down, ultrasonic rangers (600 mm) on both front leg tips and the
# body front; the card's front tactile plates and foot contacts; joint_state and body_pose.
robot: titan8
sensors:
  - {name: camera, type: camera, link: camera_link, rpy_deg: [0, 15, 0], rate_hz: 4,
     width: 320, height: 240, hfov_deg: 40, vfov_deg: 30, near_m: 0.05, far_m: 5.0}
  - {name: sonar_left, type: ultrasonic, link: LF_sonar, rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
  - {name: sonar_right, type: ultrasonic, link: RF_sonar, rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
  - {name: sonar_front, type: ultrasonic, link: front_sonar, rate_hz: 10, cone_deg: 10, max_range_m: 0.6}
  - {name: plates, type: tactile, rate_hz: 240}
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 60}
  - {name: joints, type: joint_state, rate_hz: 120}
