# Obstacle A (paper sec. 3): 0.20 x 1 x 0.15 m (depth x width x height), crossed by stepping over.
extends: base.yaml
name: centauro-A
description: obstacle A, 0.20 x 1.0 x 0.15 m; expected StepOver with every leg
obstacles:
  - {type: box, position: [2.0, 0.0], size: [0.20, 1.0, 0.15]}
goal: {position: [3.6, 0.0], tolerance_m: 0.15}
