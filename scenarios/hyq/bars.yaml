# hyq paper sec. VII-A, Fig. 9 bottom: four bars 10 cm high, spaced 0.30, 0.35 and 0.40 m
# (the free gaps between 5 cm deep bars), at 0.25 m/s, with vision.
extends: base.yaml
name: hyq-bars
description: HyQ crosses four 10 cm bars spaced 0.30, 0.35, 0.40 m at 0.25 m/s, with vision (paper Fig. 9-10 bottom)
duration_s: 40
goal: {position: [4.5, 0.0], tolerance_m: 1.0}
controller:
  params: {velocity_mps: 0.25}
obstacles:
  - {type: box, position: [1.700, 0.0], size: [0.05, 2.0, 0.10]}
  - {type: box, position: [2.050, 0.0], size: [0.05, 2.0, 0.10]}
  - {type: box, position: [2.450, 0.0], size: [0.05, 2.0, 0.10]}
  - {type: box, position: [2.900, 0.0], size: [0.05, 2.0, 0.10]}
termination: {stuck_window_s: 8.0, stuck_min_progress_m: 0.05}
recording: {transforms_rate_hz: 60}
