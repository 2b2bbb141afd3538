# The full suite's cpg-on-AQuRo obstacle cells that its reference copy (../report.md) lacks, run
# apart with the full suite's settings (scenarios/benchmark/suite.yaml: same seeds, scale,
# durations, jitter, recording), so each run is the run the full suite would make. Seed 1000
# first: a cpg run on AQuRo takes ~25-40 min of wall time on the 2-core machine; adding seeds
# 1001 and 1002 later runs only the new runs (the suite resumes).
name: bench-cpg-aquro
description: cpg on AQuRo on the obstacle courses the full reference copy had not run
methods: [cpg]
robots: [aquro]
courses: [low-box, column, bars, pallet, step]
seeds: [1000]
scale: relative
courses_dir: ../../../../scenarios/benchmark/courses
duration: {factor: 3.0, min_s: 20, max_s: 600}
recording: {transforms_rate_hz: 30, timing: true}
start_jitter: 0.5
unread_sensors: skip
keep_logs: representative
