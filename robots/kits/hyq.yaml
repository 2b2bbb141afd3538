# Sensor kit of hyq (hyq paper sec. VII, as in scenarios/hyq/base.yaml): the RGB-D camera on the
# pan-tilt head tilted 60 deg down (160 x 120 px, the Xtion's 58 x 45 deg, 2 cm depth noise);
# foot contacts; body_pose at the trot's control rate; joint_state.
robot: hyq
sensors:
  - {name: head_camera, type: camera, link: camera_link, xyz: [0.025, 0, 0], rpy_deg: [0, 60, 0], rate_hz: 10,
     width: 160, height: 120, hfov_deg: 58, vfov_deg: 45, near_m: 0.05, far_m: 3.0, depth_noise_std_m: 0.02}
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 240}
  - {name: joints, type: joint_state, rate_hz: 120}
