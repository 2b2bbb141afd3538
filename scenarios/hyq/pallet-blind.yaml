# The pallet crossing with the blind trot (same gait, no foothold corrections, no camera).
extends: pallet.yaml
name: hyq-pallet-blind
description: HyQ crosses the pallet at 0.5 m/s with the blind trot
controller:
  params: {vision: false}
sensors:
  - {name: pose, type: body_pose, rate_hz: 240}
