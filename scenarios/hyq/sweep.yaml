# Every hyq experiment (paper sec. VII) with vision and blind, trials at different step-cycle
# phases (the start phase is drawn from the seed): `make reproduce-hyq`.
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
  mode:
    - {name: vision, set: {controller.params.vision: true}}
    - {name: blind, set: {controller.params.vision: false, sensors: [{name: pose, type: body_pose, rate_hz: 240}]}}
seeds: {count: 3}
set: {goal.tolerance_m: 1.0, termination.stuck_window_s: 8.0, termination.stuck_min_progress_m: 0.05, recording.transforms_rate_hz: 60}
