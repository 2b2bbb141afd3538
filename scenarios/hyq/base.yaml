# Base of the HyQ experiments (hyq paper, sec. VII): the hyq robot trots along +x at a
# commanded forward velocity (duty factor 0.5, 1.7 Hz, step height 0.12 m) on flat ground and
# the run ends when its trunk has walked 10 m. Vision on: the RGB-D camera on the pan-tilt
# head (tilted 60 deg down; 160 x 120 px, the Xtion's 58 x 45 deg field of view, 2 cm depth
# noise) sees the ground from about 0.2 to 1.3 m ahead of the head, and the controller
# corrects the footholds from it; the joint encoders tell it where a foot lifts off.
name: hyq-base
description: HyQ reactive trot, flat ground, 10 m at 0.25 m/s (base of scenarios/hyq/)
seed: 0
duration_s: 60
robot:
  name: hyq
  start: {x: 0.0, y: 0.0, yaw_deg: 0}
terrain: {type: flat, friction: 1.0}
goal: {position: [10.0, 0.0], tolerance_m: 1.0}
controller:
  name: hyq
  rate_hz: 240
  params: {velocity_mps: 0.25, frequency_hz: 1.7, step_height_m: 0.12, vision: true}
sensors:
  - {name: pose, type: body_pose, rate_hz: 240}
  - {name: encoders, type: joint_state, rate_hz: 240}
  - {name: head_camera, type: camera, link: camera_link, xyz: [0.025, 0, 0], rpy_deg: [0, 60, 0], rate_hz: 10,
     width: 160, height: 120, hfov_deg: 58, vfov_deg: 45, near_m: 0.05, far_m: 3.0, depth_noise_std_m: 0.02}
