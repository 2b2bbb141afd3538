# The four-bar crossing with the blind trot (same gait, no foothold corrections, no camera).
extends: bars.yaml
name: hyq-bars-blind
description: HyQ crosses the four bars at 0.25 m/s with the blind trot
controller:
  params: {vision: false}
sensors:
  - {name: pose, type: body_pose, rate_hz: 240}
