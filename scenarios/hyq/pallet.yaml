# hyq paper sec. VII-A, Fig. 9 top: cross a pallet 10 cm high and 70 cm long at 0.5 m/s, with vision.
extends: base.yaml
name: hyq-pallet
description: HyQ crosses a 10 cm x 70 cm pallet at 0.5 m/s, with vision (paper Fig. 9-10 top)
duration_s: 30
goal: {position: [4.5, 0.0], tolerance_m: 1.0}
controller:
  params: {velocity_mps: 0.5}
obstacles:
  - {type: box, position: [2.35, 0.0], size: [0.70, 2.0, 0.10]}
termination: {stuck_window_s: 8.0, stuck_min_progress_m: 0.05}
recording: {transforms_rate_hz: 60}
