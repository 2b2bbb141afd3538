# A quick variant of the benchmark for the tests: one seed, few cells, courses at a third of their
# length (goal_scale), short time limits.
name: bench-quick
description: quick benchmark for the tests (one seed, few cells, short courses)
methods: [walk, hyq]
robots: [hyq, titan8]
courses: [flat, bars]
seeds: [1000]
scale: relative
goal_scale: 0.34
duration: {factor: 1.5, min_s: 5, max_s: 15}
recording: {transforms_rate_hz: 30, timing: true}
