# The vision trot on the three shipped courses and five layouts no shipped scenario uses
# (docs/results/hyq/own-layouts.md), seeds 0-2: the 24 runs each change of
# docs/results/hyq/vision-collisions.md round 6 was measured on (a copy with seeds: {count: 3,
# start: 3} gives its seeds 3-5). `legbot sweep scenarios/hyq/sweep-vision-layouts.yaml --jobs 2`.
# L1-L5 name the layouts as own-layouts.md orders them.
base: base.yaml
grid:
  experiment:
    - name: pallet
      set: {name: hyq-pallet, duration_s: 30, goal.position: [4.5, 0.0], controller.params.velocity_mps: 0.5,
            obstacles: [{type: box, position: [2.35, 0.0], size: [0.70, 2.0, 0.10]}]}
    - name: bars
      set: {name: hyq-bars, duration_s: 40, goal.position: [4.5, 0.0], controller.params.velocity_mps: 0.25,
            obstacles: [{type: box, position: [1.70, 0.0], size: [0.05, 2.0, 0.10]},
                        {type: box, position: [2.05, 0.0], size: [0.05, 2.0, 0.10]},
                        {type: box, position: [2.45, 0.0], size: [0.05, 2.0, 0.10]},
                        {type: box, position: [2.90, 0.0], size: [0.05, 2.0, 0.10]}]}
    - name: single-bar
      set: {name: hyq-single-bar, duration_s: 35, goal.position: [3.5, 0.0], controller.params.velocity_mps: 0.25,
            obstacles: [{type: box, position: [1.8, 0.0], size: [0.08, 2.0, 0.10]}]}
    - name: L1-8cm
      set: {name: L1, duration_s: 40, goal.position: [4.8, 0.0], controller.params.velocity_mps: 0.25,
            obstacles: [{type: box, position: [1.70, 0.0], size: [0.05, 2.0, 0.08]}, {type: box, position: [2.20, 0.0], size: [0.05, 2.0, 0.08]},
                        {type: box, position: [2.70, 0.0], size: [0.05, 2.0, 0.08]}, {type: box, position: [3.20, 0.0], size: [0.05, 2.0, 0.08]}]}
    - name: L2-12cm
      set: {name: L2, duration_s: 40, goal.position: [4.5, 0.0], controller.params.velocity_mps: 0.25,
            obstacles: [{type: box, position: [1.70, 0.0], size: [0.05, 2.0, 0.12]}, {type: box, position: [2.00, 0.0], size: [0.05, 2.0, 0.12]},
                        {type: box, position: [2.30, 0.0], size: [0.05, 2.0, 0.12]}, {type: box, position: [2.60, 0.0], size: [0.05, 2.0, 0.12]}]}
    - name: L3-pallet12
      set: {name: L3, duration_s: 30, goal.position: [4.8, 0.0], controller.params.velocity_mps: 0.5,
            obstacles: [{type: box, position: [2.5, 0.0], size: [1.0, 2.0, 0.12]}]}
    - name: L4-11cm
      set: {name: L4, duration_s: 35, goal.position: [3.0, 0.0], controller.params.velocity_mps: 0.25,
            obstacles: [{type: box, position: [1.60, 0.0], size: [0.06, 2.0, 0.11]}, {type: box, position: [2.08, 0.0], size: [0.06, 2.0, 0.11]}]}
    - name: L5-9cm
      set: {name: L5, duration_s: 40, goal.position: [4.2, 0.0], controller.params.velocity_mps: 0.25,
            obstacles: [{type: box, position: [1.75, 0.0], size: [0.07, 2.0, 0.09]}, {type: box, position: [2.13, 0.0], size: [0.07, 2.0, 0.09]},
                        {type: box, position: [2.51, 0.0], size: [0.07, 2.0, 0.09]}]}
seeds: {count: 3}
set: {controller.params.vision: true, goal.tolerance_m: 1.0, termination.stuck_window_s: 8.0, termination.stuck_min_progress_m: 0.05, recording.transforms_rate_hz: 60}
