# hyq paper sec. VII-B, Figs. 11-12 (the real-robot experiment): one 10 cm bar at 0.25 m/s, with vision.
extends: base.yaml
name: hyq-single-bar
description: HyQ crosses a single 10 cm bar at 0.25 m/s, with vision (paper Fig. 11)
duration_s: 35
goal: {position: [3.5, 0.0], tolerance_m: 1.0}
controller:
  params: {velocity_mps: 0.25}
obstacles:
  - {type: box, position: [1.8, 0.0], size: [0.08, 2.0, 0.10]}
termination: {stuck_window_s: 8.0, stuck_min_progress_m: 0.05}
recording: {transforms_rate_hz: 60}
