# The calibration set of issue 13: only the four blind low-density 1 m cells of Fig. 16 (both
# gaits, both height classes), plus the method in the same cells, 3 seeds (obstacle layouts).
# The calibrated numbers live in base.yaml and robots/make_hexapod.py; this file changes none.
base: base.yaml
grid:
  controller.params.gait: [wave, tripod]
  obstacle_field.density: [low]
  height:
    - {name: small, set: {obstacle_field.height: small, controller.params.max_obstacle_height_m: 0.05}}
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
  controller.params.enabled: [false, true]
seeds: {count: 3}
