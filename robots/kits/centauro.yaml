# Sensor kit of centauro (centauro paper sec. 3, as in scenarios/centauro/base.yaml): the VLP-16 LiDAR
# on the head pitched 40 deg down (16 beams, +-15 deg, 0.2 deg steps over the forward 120 deg, 10 Hz,
# 1.5 cm range noise); body_pose standing in for SLAM; joint_state.
robot: centauro
sensors:
  - {name: lidar, type: lidar, link: lidar_mount, rpy_deg: [0, 40, 0], rate_hz: 10, n_beams: 16,
     vertical_fov_deg: 30, horizontal_fov_deg: 120, horizontal_resolution_deg: 0.2,
     min_range_m: 0.3, max_range_m: 8.0, range_noise_std_m: 0.015}
  - {name: pose, type: body_pose, rate_hz: 60}
  - {name: joints, type: joint_state, rate_hz: 120}
