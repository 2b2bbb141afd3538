# Base of the HyQ experiments (hyq paper, sec. VII): the hyq robot trots along +x at a
# commanded forward velocity (duty factor 0.5, 1.7 Hz, step height 0.12 m) on flat ground and
# the run ends when its trunk has walked 10 m.
name: hyq-base
description: HyQ reactive trot, flat ground, 10 m at 0.25 m/s (base of scenarios/hyq/)
seed: 0
duration_s: 60
robot:
  name: hyq
  start: {x: 0.0, y: 0.0, yaw_deg: 0}
terrain: {type: flat, friction: 1.0}
goal: {position: [10.0, 0.0], tolerance_m: 0.5}
controller:
  name: hyq
  rate_hz: 240
  params: {velocity_mps: 0.25, frequency_hz: 1.7, step_height_m: 0.12}
sensors:
  - {name: pose, type: body_pose, rate_hz: 240}
