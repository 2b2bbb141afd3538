# Validation of the issue-13 calibration: the full design of sweep.yaml (16 conditions, method
# and blind) on seeds 10-11, which neither the calibration (seeds 0-2) nor any test uses. A
# reduced design (2 seeds instead of 9: 64 runs) because the CPU is shared;
# the 1 m conditions come first so that a cut-short run still covers both gaits.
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
seeds: {count: 2, start: 10}
