# AQuRo paper, Avoiding a Sudden Obstacle / Fig. 13B: while the left fore paw swings, a small
# block (a few pieces of wood) drops on its intended foothold (the paper: 0.1 s after the swing
# starts; here a third of the way through the paw's flight, legbot.analysis.redirects.
# FLIGHT_FRACTION). With seed 0 at S_STIM 2 and a 16 cm stride, LF's first swing after 6 s
# starts at 6.825 s, the paw flies from 7.226 to 7.430 s, and its predicted foothold (the
# controller's ``landing``) at 7.294 s is (0.430, 0.107) in the world
# (legbot.analysis.redirects.swing_aims on a blind run; tests/test_sudden_obstacle.py and
# bench/aquro_sudden_trials.py derive their trials the same way, for other swings, legs and
# seeds). The DD-GNG map must see the block and the swing must be redirected to a safe node
# within 0.11 s of its appearance.
extends: tof-base.yaml
name: aquro-sudden-obstacle
description: a block appears on LF's intended foothold during its swing (paper Fig. 13B)
duration_s: 8.3
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 2.0}
    step_length_m: 0.16
    perception_hz: 30
obstacles:
  - {type: box, position: [0.430, 0.107], size: [0.03, 0.03, 0.02], appear_at_s: 7.294}
