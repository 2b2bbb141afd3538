# Base of the CENTAURO experiments (centauro paper, sec. 3): the centauro robot on flat ground,
# a VLP-16 LiDAR on the head (16 beams over +-15 deg, 0.2 deg steps, 10 Hz, ~3 cm range noise)
# pitched down 40 deg so its fan sweeps the ground ahead (the paper turns the head/robot to scan;
# here the merged map grows as the robot drives), and a body pose sensor standing in for SLAM.
# Only the forward 120 deg of each revolution is cast: the rest sees sky, the robot or far ground.
name: centauro-base
description: CENTAURO primitive planning, flat ground, no obstacle (base of scenarios/centauro/)
seed: 0
duration_s: 120
robot:
  name: centauro
  start: {x: 0.0, y: 0.0, yaw_deg: 0}
terrain: {type: flat, friction: 1.0}
goal: {position: [3.0, 0.0], tolerance_m: 0.15}
controller:
  name: centauro
  rate_hz: 60
sensors:
  - {name: lidar, type: lidar, link: lidar_mount, rpy_deg: [0, 40, 0], rate_hz: 10, n_beams: 16,
     vertical_fov_deg: 30, horizontal_fov_deg: 120, horizontal_resolution_deg: 0.2,
     min_range_m: 0.3, max_range_m: 8.0, range_noise_std_m: 0.03}
  - {name: pose, type: body_pose, rate_hz: 60}
termination:
  stuck: false  # the robot stands still while it scans and while it steps
