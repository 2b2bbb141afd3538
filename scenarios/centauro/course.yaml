# The paper's three-obstacle course (sec. 3, Fig. 13): obstacles ~1.8 m apart, crossed by driving
# around (D), stepping on (B) and stepping over (A), in that order.
extends: base.yaml
name: centauro-course
description: three obstacles ~1.8 m apart; expected DriveAround, StepOn/StepDown, StepOver
duration_s: 600
obstacles:
  - {type: box, position: [2.0, 0.0], size: [0.15, 0.45, 0.19]}
  - {type: box, position: [3.8, 0.0], size: [0.40, 1.0, 0.15]}
  - {type: box, position: [5.6, 0.0], size: [0.20, 1.0, 0.15]}
goal: {position: [7.0, 0.0], tolerance_m: 0.2}
