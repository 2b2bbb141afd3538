# AQuRo paper, Avoiding a Sudden Obstacle / Fig. 13B: while the left fore paw swings, a small
# block (a few pieces of wood) drops on its intended foothold 0.1 s after the paw lifts. With
# seed 0 at S_STIM 2 and a 16 cm stride (so the landing point lies where the head's ToF sees
# past the swinging leg), LF's first swing after 6 s (the map has grown) starts at 7.417 s, its
# lift after the 0.48 s sway at 7.897 s, aiming at (0.505, 0.126) in the world (found from a
# blind run; tests/test_sudden_obstacle.py derives the same from a blind run of its own, so it
# works for other seeds and strides too). The DD-GNG map must see the block and the swing must
# be redirected to a safe node within 0.11 s of its appearance, and the redirected paw rises over
# it. (LF's earlier swing, at 4.6 s, is no trial: its aim then lies below the near edge of all
# four ToF views, no return closer than 0.43 m in the paw's lane with the block at 0.39-0.42 m.)
extends: tof-base.yaml
name: aquro-sudden-obstacle
description: a block appears on LF's intended foothold during its swing (paper Fig. 13B)
duration_s: 8.9
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 2.0}
    step_length_m: 0.16
    perception_hz: 30
obstacles:
  - {type: box, position: [0.505, 0.126], size: [0.03, 0.03, 0.02], appear_at_s: 7.997}
