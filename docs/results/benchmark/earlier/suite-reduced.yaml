# Reduced real benchmark (issue 11): every method that walks on the four legged robots, all eight
# courses, one seed. The full suite (scenarios/benchmark/suite.yaml) does not fit the session's
# shared machine time, so this one shortens each course's free path (run-up and run-out at
# free_scale of their length, at least min_free stance lengths; the obstacles stay whole) and
# caps every cell's time limit.
name: bench-reduced
description: one seed, robots hexapod, titan8, hyq, aquro (centauro for its reasons), five methods, every course with a shortened free path
methods: [walk, tactile, titan8, hyq, cpg]
robots: [hexapod, titan8, hyq, aquro, centauro]
courses: [flat, scattered, low-bar, low-box, column, bars, pallet, step]
seeds: [1000]
scale: relative
courses_dir: ../../../../scenarios/benchmark/courses
free_scale: 0.2
min_free: 0.75
max_rate_hz: {camera: 2, tof: 2}
duration: {factor: 1.5, min_s: 10, max_s: 25}
recording: {transforms_rate_hz: 10, timing: true}
