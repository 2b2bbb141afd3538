# Sensor kit of the hexapod (tactile paper sec. 3.1): the front tactile plates of every leg, foot
# contacts and an IMU as in scenarios/hexapod/base.yaml; joint_state (torques for the cost of
# transport) and body_pose (ground truth for analysis, the walk baseline's steering) in every kit.
robot: hexapod
sensors:
  - {name: plates, type: tactile, rate_hz: 240}
  - {name: feet, type: foot_contact, rate_hz: 60}
  - {name: imu, type: imu, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 60}
  - {name: joints, type: joint_state, rate_hz: 120}
