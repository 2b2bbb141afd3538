# Seeds 1001 and 1002 of the full suite's cpg-on-AQuRo obstacle cells (seed 1000: ../cpg-aquro/),
# run apart with the full suite's settings (scenarios/benchmark/suite.yaml: same scale,
# durations, jitter, recording), so each run is the run the full suite would make
# (tests/test_benchmark_partial_suites.py). Its name is the seed-1000 suite's, as it was run.
name: bench-cpg-aquro
description: cpg on AQuRo on the obstacle courses the full reference copy had not run
methods: [cpg]
robots: [aquro]
courses: [low-box, column, bars, pallet, step]
seeds: [1001, 1002]
scale: relative
courses_dir: ../../../../scenarios/benchmark/courses
duration: {factor: 3.0, min_s: 20, max_s: 600}
recording: {transforms_rate_hz: 30, timing: true}
start_jitter: 0.5
unread_sensors: skip
keep_logs: representative
