# Issue 13, third calibration round: servo compliance and heavy but movable obstacles on the
# calibrated robot (variant `cal` = robots/hexapod.urdf and robots/hexapod.yaml: plate friction 0.2,
# position gain 0.15, effort 2.0 N m, obstacles fixed). Only the four low-density 1 m cells of
# Fig. 16 (the calibration set), blind, seeds 0-2, one number at a time. What is left of
# the blind error is a leg pinned 10-17 s against a 6-8 cm face while the body turns 30-47 deg
# (calibration.md); a real servo that yields, or a real obstacle that gives way, frees it sooner.
# Robot variants are written first (robots/make_hexapod.py --variant; the committed robot is untouched):
#   python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal
#   python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal-kp-0.10 position_gain=0.10
#     (likewise cal-kp-0.07, cal-kp-0.05)
#   python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal-effort-1.5 joint_effort=1.5
#     (likewise cal-effort-1.25, cal-effort-1.0)
# Plausible ranges (the robot's servo is the AX-12, paper sec. 3.1, at 10-12 V):
# - position gain: PyBullet's position motor drives the joint at kp * error / dt, so its tracking
#   time constant is dt / kp = 28 ms at 0.15, 42 ms at 0.10, 60 ms at 0.07, 83 ms at 0.05 (dt 1/240 s).
#   The AX-12 is proportional over its compliance slope (default 32 units = 9.3 deg; 64 = 18.6 deg)
#   and turns at most 59 rpm = 6.2 rad/s unloaded: 26 ms unloaded at slope 32, 50-100 ms under load
#   or at slope 64. So 0.05-0.15.
# - effort (the motor's force cap, N m): AX-12A stall torque 1.5 N m at 12 V (ROBOTIS e-manual),
#   about 1.25 N m at 10 V; 1.0 N m is the low edge (10 V and some gear loss). The shipped 2.0 lies
#   above the datasheet (a margin for simulation). With PyBullet's motor this cap, not the gain, is
#   what makes a pinned leg yield.
# - obstacle mass (loose obstacles; 0 = fixed): the paper's blind robot "pushes itself backward" at
#   an obstacle (sec. 4), so its obstacles stayed put under a leg; 20-80 g loose ones are shoved
#   aside (sensitivity.md). Its ellipsoids (L 2-3 cm, W 3-10 cm, H 3-8 cm; obstacle_field.py) hold
#   9-126 cm3 (mean about 34 cm3 small, 60 cm3 large): wood or printed plastic 5-155 g, stone
#   (2.7 g/cm3) 25-340 g, solid steel (7.8 g/cm3) 75-980 g. So 0.2 kg is a stone of typical size,
#   0.5 kg a steel one of the larger sizes, 1 kg the upper edge. Obstacle friction stays 0.8.
#   Only 1 kg is run: a loose ellipsoid of these proportions (H > L) rests on its lowest point and
#   falls flat at any tilt whatever its mass (a 3 deg tilt lays every size down, 2.5-3.6 cm high), so
#   lighter ones behave as the 20-80 g rows of sensitivity.md. The variant `cal` (the shipped robot)
#   gives the same logs as the shipped runs of sweep.yaml, seed for seed.
base: base.yaml
grid:
  variant:
    - {name: cal-effort-1.25, set: {robot.name: ../../sweeps/hexapod-variants/cal-effort-1.25/hexapod.yaml}}
    - {name: cal-effort-1.0, set: {robot.name: ../../sweeps/hexapod-variants/cal-effort-1.0/hexapod.yaml}}
    - {name: cal-kp-0.07, set: {robot.name: ../../sweeps/hexapod-variants/cal-kp-0.07/hexapod.yaml}}
    - {name: cal-kp-0.05, set: {robot.name: ../../sweeps/hexapod-variants/cal-kp-0.05/hexapod.yaml}}
    - {name: cal-mass-1.0, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml, obstacle_field.obstacle_mass_kg: 1.0}}
    - {name: cal, set: {robot.name: ../../sweeps/hexapod-variants/cal/hexapod.yaml}}
    - {name: cal-effort-1.5, set: {robot.name: ../../sweeps/hexapod-variants/cal-effort-1.5/hexapod.yaml}}
    - {name: cal-kp-0.10, set: {robot.name: ../../sweeps/hexapod-variants/cal-kp-0.10/hexapod.yaml}}
  controller.params.gait: [wave, tripod]
  obstacle_field.density: [low]
  height:
    - {name: small, set: {obstacle_field.height: small, controller.params.max_obstacle_height_m: 0.05}}
    - {name: large, set: {obstacle_field.height: large, controller.params.max_obstacle_height_m: 0.08}}
  distance:
    - {name: 1m, set: {goal.position: [1.0, 0.0], obstacle_field.length_m: 0.75}}
  controller.params.enabled: [false]  # blind: the calibration target; the method runs in the validation
seeds: [0, 1, 2]
# Outcome (docs/results/hexapod/sensitivity.md, third round): stopped after 31 runs for the CPU
# (effort 1.25 and 1.0 complete; gain 0.07 partly; the rest not run; the seed-2 tripod-large cell
# of gain 0.05, gain 0.07 and 1 kg in sweep-compliance-trap.yaml). Effort 1.0-1.25 N m: 4 of 4 cells
# within 1.5x on seeds 0-1, 2 of 4 on seeds 0-2 (seed 2 traps both front legs in the large cells
# whatever the servo); 1 kg loose obstacles topple (tripod large 0.46x). Nothing was adopted.
