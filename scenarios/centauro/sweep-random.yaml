# Sizes no shipped scenario uses (issue 7: "the planner picks the right primitive for boxes of
# sizes and poses that no shipped scenario uses"), run in PyBullet: 14 boxes drawn once with
# Python's random.Random(2026), depth 0.08-1.6 m, width 0.5-1.3 m, height 0.06-0.26 m, yaw
# +-12 deg, centre 2 m + depth/2 ahead and +-0.1 m across; the goal 1.6 m past the far face.
# `make reproduce-centauro-random` runs
# them and the report (docs/results/centauro/random-boxes.md).
base: base.yaml
grid:
  box:
    - name: b0-0.26x0.9x0.16-yaw8.6
      set: {name: centauro-random-0, duration_s: 420, goal.position: [3.86, 0.0], obstacles: [{type: box, position: [2.130, -0.08], size: [0.26, 0.9, 0.16], yaw_deg: 8.6}]}
    - name: b1-0.42x0.98x0.17-yaw6.8
      set: {name: centauro-random-1, duration_s: 420, goal.position: [4.02, 0.0], obstacles: [{type: box, position: [2.210, 0.01], size: [0.42, 0.98, 0.17], yaw_deg: 6.8}]}
    - name: b2-1.19x1.11x0.21-yaw2.1
      set: {name: centauro-random-2, duration_s: 420, goal.position: [4.79, 0.0], obstacles: [{type: box, position: [2.595, -0.05], size: [1.19, 1.11, 0.21], yaw_deg: 2.1}]}
    - name: b3-1.01x0.59x0.22-yaw-1.2
      set: {name: centauro-random-3, duration_s: 420, goal.position: [4.61, 0.0], obstacles: [{type: box, position: [2.505, 0.06], size: [1.01, 0.59, 0.22], yaw_deg: -1.2}]}
    - name: b4-1.12x1.04x0.1-yaw-6.0
      set: {name: centauro-random-4, duration_s: 420, goal.position: [4.72, 0.0], obstacles: [{type: box, position: [2.560, 0.1], size: [1.12, 1.04, 0.1], yaw_deg: -6.0}]}
    - name: b5-1.49x1.14x0.26-yaw0.3
      set: {name: centauro-random-5, duration_s: 420, goal.position: [5.09, 0.0], obstacles: [{type: box, position: [2.745, -0.08], size: [1.49, 1.14, 0.26], yaw_deg: 0.3}]}
    - name: b6-0.6x0.95x0.12-yaw-1.0
      set: {name: centauro-random-6, duration_s: 420, goal.position: [4.2, 0.0], obstacles: [{type: box, position: [2.300, 0.08], size: [0.6, 0.95, 0.12], yaw_deg: -1.0}]}
    - name: b7-1.15x0.96x0.06-yaw5.1
      set: {name: centauro-random-7, duration_s: 420, goal.position: [4.75, 0.0], obstacles: [{type: box, position: [2.575, -0.03], size: [1.15, 0.96, 0.06], yaw_deg: 5.1}]}
    - name: b8-0.72x0.82x0.18-yaw-0.0
      set: {name: centauro-random-8, duration_s: 420, goal.position: [4.32, 0.0], obstacles: [{type: box, position: [2.360, -0.08], size: [0.72, 0.82, 0.18], yaw_deg: -0.0}]}
    - name: b9-0.85x1.1x0.18-yaw-0.2
      set: {name: centauro-random-9, duration_s: 420, goal.position: [4.45, 0.0], obstacles: [{type: box, position: [2.425, 0.08], size: [0.85, 1.1, 0.18], yaw_deg: -0.2}]}
    - name: b10-0.47x0.84x0.25-yaw-0.5
      set: {name: centauro-random-10, duration_s: 420, goal.position: [4.07, 0.0], obstacles: [{type: box, position: [2.235, 0.0], size: [0.47, 0.84, 0.25], yaw_deg: -0.5}]}
    - name: b11-0.12x0.68x0.09-yaw-10.8
      set: {name: centauro-random-11, duration_s: 420, goal.position: [3.72, 0.0], obstacles: [{type: box, position: [2.060, 0.04], size: [0.12, 0.68, 0.09], yaw_deg: -10.8}]}
    - name: b12-1.43x0.58x0.18-yaw-0.7
      set: {name: centauro-random-12, duration_s: 420, goal.position: [5.03, 0.0], obstacles: [{type: box, position: [2.715, -0.0], size: [1.43, 0.58, 0.18], yaw_deg: -0.7}]}
    - name: b13-0.43x1.21x0.19-yaw-1.0
      set: {name: centauro-random-13, duration_s: 420, goal.position: [4.03, 0.0], obstacles: [{type: box, position: [2.215, -0.01], size: [0.43, 1.21, 0.19], yaw_deg: -1.0}]}
