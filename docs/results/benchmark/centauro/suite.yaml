# The full suite's 24 centauro-on-CENTAURO runs, re-run apart with the full suite's settings
# (scenarios/benchmark/suite.yaml: same seeds, scale, durations, jitter, recording) on the
# planner that came after the reference copy's runs (high boxes, a blocked detour target moved
# on: docs/results/centauro/method.md), so each run is the run the full suite would make now.
name: bench-centauro
description: centauro on CENTAURO on every course, on the current planner
methods: [centauro]
robots: [centauro]
courses: [flat, scattered, low-bar, low-box, column, bars, pallet, step]
seeds: [1000, 1001, 1002]
scale: relative
courses_dir: ../../../../scenarios/benchmark/courses
duration: {factor: 3.0, min_s: 20, max_s: 600}
recording: {transforms_rate_hz: 30, timing: true}
start_jitter: 0.5
unread_sensors: skip
keep_logs: representative
