# The single bar with the blind trot (same gait, no foothold corrections, no camera).
extends: single-bar.yaml
name: hyq-single-bar-blind
description: HyQ crosses a single bar at 0.25 m/s with the blind trot
controller:
  params: {vision: false}
sensors:
  - {name: pose, type: body_pose, rate_hz: 240}
