# AQuRo paper, Moving With a Leg Malfunction / Fig. 12C: the left hindlimb is injured at CPG
# time step 1400 during the S_STIM ramp.
extends: ramp.yaml
name: aquro-injured-lh
description: left hindlimb injured at CPG step 1400 (paper Fig. 12C)
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 0.0, per_step: 0.00083333, max: 4.0}
    injured: [{leg: LH, at_step: 1400}]
