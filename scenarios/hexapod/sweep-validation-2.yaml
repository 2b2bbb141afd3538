# Second validation block of the issue-13 calibration (robot unchanged since sweep-validation.yaml
# ran on seeds 10-11): the same full design of sweep.yaml (16 conditions, method and blind) on
# seeds 12-13, which no test, calibration or sensitivity run uses. 64 runs; the CPU is shared,
# so 2 seeds again; the 1 m conditions come first so that a cut-short run still covers both gaits.
base: base.yaml
grid:
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
    - {name: 2m, set: {goal.position: [2.0, 0.0], obstacle_field.length_m: 1.75}}
  obstacle_field.density: [low, high]
  height:
    - {name: small, set: {obstacle_field.height: small, controller.params.max_obstacle_height_m: 0.05}}
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  controller.params.gait: [wave, tripod]
  controller.params.enabled: [true, false]
seeds: {count: 2, start: 12}
