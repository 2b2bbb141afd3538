# AQuRo paper, Avoiding a Sudden Obstacle / Fig. 13B: while the left fore paw swings, a small
# block (a few pieces of wood) drops on its intended foothold 0.1 s after the paw lifts. With
# seed 0 at S_STIM 2 and a 16 cm stride (so the landing point lies where the head's ToF sees
# past the swinging leg), LF's first swing after 3 s starts at 4.733 s, its lift after the 0.48 s sway at
# 5.213 s, aiming at (0.453, 0.015) in the world (found from a blind run; tests/test_sudden_obstacle.py
# derives the same from a blind run of its own, so it works for other seeds and strides too). The DD-GNG map must see the block and the
# swing must be redirected to a safe node within 0.11 s of its appearance.
extends: tof-base.yaml
name: aquro-sudden-obstacle
description: a block appears on LF's intended foothold during its swing (paper Fig. 13B)
duration_s: 6.2
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 2.0}
    step_length_m: 0.16
    perception_hz: 30
obstacles:
  - {type: box, position: [0.453, 0.015], size: [0.03, 0.03, 0.02], appear_at_s: 5.313}
