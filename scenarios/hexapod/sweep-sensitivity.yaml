# Sensitivity of the calibration cells (blind and method, low density, 1 m, both gaits, both
# height classes; Fig. 16) to the physical numbers the paper does not give. One variant at a
# time moves from the shipped value across its plausible range (docs/results/hexapod/sensitivity.md
# gives the reasons), around the robot BEFORE the issue-13 calibration (variant `shipped`, which
# every row uses unless it names its own variant). Robot variants are written first by `make sensitivity-hexapod`
# (robots/make_hexapod.py --variant sweeps/hexapod-variants/<name> ...) (card paths are relative to this directory).
base: base.yaml
grid:
  variant:
    - {name: shipped, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml}}
    - {name: obstacle-mass-0.02, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, obstacle_field.obstacle_mass_kg: 0.02}}
    - {name: obstacle-mass-0.08, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, obstacle_field.obstacle_mass_kg: 0.08}}
    - {name: plate-mu-0.2, set: {robot.name: ../../sweeps/hexapod-variants/plate-mu-0.2/hexapod.yaml}}
    - {name: plate-mu-1.0, set: {robot.name: ../../sweeps/hexapod-variants/plate-mu-1.0/hexapod.yaml}}
    - {name: servo-kp-0.15, set: {robot.name: ../../sweeps/hexapod-variants/servo-kp-0.15/hexapod.yaml}}
    - {name: obstacle-mu-0.4, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, obstacle_field.obstacle_friction: 0.4}}
    - {name: h_i-0.03, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, controller.params.step_height_m: 0.03}}
    - {name: dt-1_480, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, physics.timestep_s: 0.0020833333333333333}}
    - {name: foot-r-0.015, set: {robot.name: ../../sweeps/hexapod-variants/foot-r-0.015/hexapod.yaml}}
    - {name: plate-short, set: {robot.name: ../../sweeps/hexapod-variants/plate-short/hexapod.yaml}}
    - {name: h_i-0.01, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, controller.params.step_height_m: 0.01}}
    - {name: foot-mu-0.6, set: {robot.name: ../../sweeps/hexapod-variants/foot-mu-0.6/hexapod.yaml}}
    - {name: obstacle-mu-1.2, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, obstacle_field.obstacle_friction: 1.2}}
    - {name: solver-100, set: {robot.name: ../../sweeps/hexapod-variants/shipped/hexapod.yaml, physics.solver_iterations: 100}}
    - {name: foot-r-0.007, set: {robot.name: ../../sweeps/hexapod-variants/foot-r-0.007/hexapod.yaml}}
  controller.params.gait: [wave, tripod]
  obstacle_field.density: [low]
  height:
    - {name: small, set: {obstacle_field.height: small, controller.params.max_obstacle_height_m: 0.05}}
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
  controller.params.enabled: [false, true]
seeds: [0]  # one seed (obstacle layout) per cell, the same for every variant: CPU is shared
