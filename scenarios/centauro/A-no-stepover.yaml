# Obstacle A with StepOver disabled (paper sec. 3): the planner crosses it with StepOn + StepDown.
extends: A.yaml
name: centauro-A-no-stepover
description: obstacle A with StepOver disabled; expected StepOn then StepDown
duration_s: 240
controller:
  name: centauro
  rate_hz: 60
  params: {disabled_primitives: [StepOver]}
