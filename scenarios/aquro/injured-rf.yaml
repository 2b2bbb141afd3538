# AQuRo paper, Moving With a Leg Malfunction / Fig. 12B: the right forelimb is injured at CPG
# time step 1380 during the S_STIM ramp; the CPG sends it nothing more, its joints hold.
extends: ramp.yaml
name: aquro-injured-rf
description: right forelimb injured at CPG step 1380 (paper Fig. 12B)
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 0.0, per_step: 0.00083333, max: 4.0}
    injured: [{leg: RF, at_step: 1380}]
