# Base of the AQuRo experiments: the cat-like quadruped walks straight ahead on flat ground,
# driven by the Matsuoka CPG (paper eqs 1-7, Table 6) with real foot forces fed back.
name: aquro-base
description: AQuRo CPG walking on flat ground at a constant S_STIM
seed: 0
duration_s: 20
robot:
  name: aquro
  start: {x: 0.0, y: 0.0, yaw_deg: 0}
terrain: {type: flat, friction: 1.0}
goal: {position: [5.0, 0.0], tolerance_m: 0.2}
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 2.0}
sensors:
  - {name: feet, type: foot_contact, rate_hz: 120}
  - {name: hooks, type: tactile, rate_hz: 120}
  - {name: pose, type: body_pose, rate_hz: 60}
termination:
  stuck: false  # a slow stimulus walks slower than the stuck detector's default progress
