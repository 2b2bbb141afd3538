# A quick variant of the benchmark for the tests: one seed, few cells (the blind baseline, the
# hexapod paper's tactile reflexes carried to titan8 and HyQ's vision trot on HyQ and titan8, plus
# the one-line reasons of tactile on HyQ), courses at a third of their length (goal_scale), time
# limits of at most 8 s: about 80 simulated seconds in all.
name: bench-quick
description: quick benchmark for the tests (one seed, few cells, short courses)
methods: [walk, tactile, hyq]
robots: [titan8, hyq]
courses: [flat, bars]
seeds: [1000]
scale: relative
goal_scale: 0.34
duration: {factor: 1.5, min_s: 4, max_s: 8}
max_rate_hz: {camera: 2}  # the cameras render most of the time; 2 Hz keeps the test short
recording: {transforms_rate_hz: 10, timing: true}
