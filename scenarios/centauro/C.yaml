# Obstacle C (paper sec. 3): 1.50 x 0.8 x 0.15 m, long: all four wheels go on top before stepping down.
extends: base.yaml
name: centauro-C
description: obstacle C, 1.50 x 0.8 x 0.15 m; expected StepOn with all four wheels, then StepDown
duration_s: 300
obstacles:
  - {type: box, position: [2.55, 0.0], size: [1.50, 0.8, 0.15]}
goal: {position: [4.9, 0.0], tolerance_m: 0.15}
