# Validation of the issue-13 calibration: the full design of sweep.yaml (16 conditions, method
# and blind) on seeds 10-12, which neither the calibration (seeds 0-2) nor any test uses. A
# reduced design (3 seeds instead of 9: 96 runs) because the CPU is shared.
base: base.yaml
grid:
  controller.params.gait: [wave, tripod]
  obstacle_field.density: [low, high]
  height:
    - {name: small, set: {obstacle_field.height: small, controller.params.max_obstacle_height_m: 0.05}}
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
    - {name: 2m, set: {goal.position: [2.0, 0.0], obstacle_field.length_m: 1.75}}
  controller.params.enabled: [true, false]
seeds: {count: 3, start: 10}
