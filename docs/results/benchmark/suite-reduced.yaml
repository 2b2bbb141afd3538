# Reduced real benchmark (one seed, two robots, courses at 0.34 of their length, 120 s cap):
# the full suite does not fit the session's machine time.
name: bench-reduced
description: one seed, robots titan8 and hyq, every method that walks, every course at 0.34 length
methods: [walk, tactile, titan8, hyq, cpg]
robots: [titan8, hyq]
courses: [flat, scattered, low-bar, low-box, column, bars, pallet, step]
seeds: [1000]
scale: relative
courses_dir: ../../../scenarios/benchmark/courses
goal_scale: 0.34
duration: {factor: 2.0, min_s: 20, max_s: 120}
recording: {transforms_rate_hz: 30, timing: true}
