# Issue 13, third calibration round, the decisive cell: the blind tripod over large obstacles on
# seed 2, where two obstacles hold both front legs from the fifth second to the end of the run
# (calibration.md). A subset of sweep-compliance.yaml (same grid points, same log names, so both
# files can share one output directory): the softest servo of the plausible range and the heaviest
# loose obstacle. Reasons for the values: sweep-compliance.yaml.
base: base.yaml
grid:
  variant:
    - {name: cal-kp-0.05, set: {robot.name: ../../sweeps/hexapod-variants/cal-kp-0.05/hexapod.yaml}}
    - {name: cal-mass-1.0, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml, obstacle_field.obstacle_mass_kg: 1.0}}
    - {name: cal-kp-0.07, set: {robot.name: ../../sweeps/hexapod-variants/cal-kp-0.07/hexapod.yaml}}
  controller.params.gait: [tripod]
  obstacle_field.density: [low]
  height:
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
  controller.params.enabled: [false]
seeds: [2]
