# Issue 13, second calibration round: the calibrated robot (plate friction 0.2, servo gain 0.15;
# variant `cal` = robots/hexapod.urdf) combined with the four numbers that each moved the blind
# error by about 10 cm alone in sweep-sensitivity.yaml. Only the four blind low-density 1 m
# cells of Fig. 16 (the calibration set). Variants are written first:
#   python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal
#   python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal-short plate_length=0.07 plate_center_z=-0.06
# Reasons (docs/results/hexapod/sensitivity.md): obstacle friction 0.4 = printed plastic / varnished
# wood against the plate and foot; h_i 3 cm = "set to minimum" (eq 5) for a 3-cm obstacle class;
# plate short = its lower edge 2.5 cm above the ground, as the paper's sensor "did not reach the
# surface" (sec. 2.2); 1/480 s = a finer solver step (the 1/240 s result is not converged).
base: base.yaml
grid:
  variant:
    - {name: cal, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml}}
    - {name: cal+mu0.4, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml, obstacle_field.obstacle_friction: 0.4}}
    - {name: cal+short, set: {robot.name: ../../sweeps/hexapod-variants/cal-short/hexapod.yaml}}
    - {name: cal+short+mu0.4, set: {robot.name: ../../sweeps/hexapod-variants/cal-short/hexapod.yaml, obstacle_field.obstacle_friction: 0.4}}
    - {name: cal+h3+mu0.4, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml, obstacle_field.obstacle_friction: 0.4, controller.params.step_height_m: 0.03}}
    - {name: cal+dt480, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml, physics.timestep_s: 0.0020833333333333333}}
  controller.params.gait: [wave, tripod]
  obstacle_field.density: [low]
  height:
    - {name: small, set: {obstacle_field.height: small, controller.params.max_obstacle_height_m: 0.05}}
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
  controller.params.enabled: [false]
seeds: [0, 1]
# Outcome (seeds 0-1, docs/results/hexapod/calibration.md): on the calibrated robot none of these
# moves the four-cell blind error by more than 4.5 cm, within the seed noise; none was adopted.
