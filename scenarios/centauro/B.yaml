# Obstacle B (paper sec. 3): 0.40 x 1 x 0.15 m, stepped on and down, front pair then rear pair.
extends: base.yaml
name: centauro-B
description: obstacle B, 0.40 x 1.0 x 0.15 m; expected StepOn/StepDown front pair then rear pair
duration_s: 240
obstacles:
  - {type: box, position: [2.0, 0.0], size: [0.40, 1.0, 0.15]}
goal: {position: [3.8, 0.0], tolerance_m: 0.15}
