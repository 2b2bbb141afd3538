# AQuRo paper, Avoiding a Sudden Obstacle / Fig. 13B: while the left fore paw swings, a small
# block (a few pieces of wood) drops next to its intended foothold, 0.1 s after the paw lifts
# (LF's swing starts at 3.96 s at S_STIM 2 with seed 0; its lift begins after the 0.48 s sway).
# The DD-GNG map must see it and the swing must land on a safe node within 0.11 s.
extends: tof-base.yaml
name: aquro-sudden-obstacle
description: a block appears at LF's intended foothold during its swing (paper Fig. 13B)
duration_s: 6
obstacles:
  - {type: box, position: [0.255, 0.125], size: [0.03, 0.03, 0.02], appear_at_s: 4.54}
