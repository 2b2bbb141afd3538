# AQuRo paper, Moving on Natural Terrain / Fig. 12A: S_STIM ramped from 0 as CPG time step / 1200
# (0.01 s per step: S_STIM = 1 at 12 s, 3 at 36 s); nothing else changes during the run.
extends: base.yaml
name: aquro-ramp
description: CPG gaits along the S_STIM ramp (paper Fig. 12A)
duration_s: 40
controller:
  name: cpg
  rate_hz: 120
  params:
    stimulus: {start: 0.0, per_step: 0.00083333, max: 4.0}
