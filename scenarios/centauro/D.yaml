# Obstacle D (paper sec. 3): 0.15 x 0.45 x 0.19 m, narrow: driven around (A* on the inflated grid).
extends: base.yaml
name: centauro-D
description: obstacle D, 0.15 x 0.45 x 0.19 m; expected DriveAround
obstacles:
  - {type: box, position: [2.0, 0.0], size: [0.15, 0.45, 0.19]}
goal: {position: [3.6, 0.0], tolerance_m: 0.15}
