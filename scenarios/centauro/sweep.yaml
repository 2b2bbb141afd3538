# The paper's robustness test (sec. 3, Fig. 11): eight obstacle arrangements, each run 5 times
# with the start moved within 0.7 m of the zero position along x and y. Fig. 11's exact layouts
# are not in the text: these arrangements combine the paper's obstacles A-D (sizes of sec. 3)
# the way its text describes them (a side obstacle driven around, then a step over, as in F and
# H; step on/down, drive around and step over in a row, as in B), plus two of our own (a box
# turned 15 deg, two bars). The five starts were drawn once, uniformly in the 0.7 m disc
# (numpy default_rng(7)). `legbot sweep scenarios/centauro/sweep.yaml --out logs/centauro-sweep`
# then `legbot report centauro logs/centauro-sweep` counts the runs that reached the goal.
base: base.yaml
grid:
  arrangement:
    - name: A
      set: {name: centauro-sweep-A, duration_s: 240, goal.position: [3.6, 0.0],
            obstacles: [{type: box, position: [2.0, 0.0], size: [0.20, 1.0, 0.15]}]}
    - name: B
      set: {name: centauro-sweep-B, duration_s: 300, goal.position: [3.8, 0.0],
            obstacles: [{type: box, position: [2.0, 0.0], size: [0.40, 1.0, 0.15]}]}
    - name: C
      set: {name: centauro-sweep-C, duration_s: 360, goal.position: [4.9, 0.0],
            obstacles: [{type: box, position: [2.55, 0.0], size: [1.50, 0.8, 0.15]}]}
    - name: D
      set: {name: centauro-sweep-D, duration_s: 120, goal.position: [3.0, 0.0],
            obstacles: [{type: box, position: [2.0, 0.0], size: [0.15, 0.45, 0.19]}]}
    - name: side-D-then-A
      set: {name: centauro-sweep-side-D-then-A, duration_s: 300, goal.position: [5.0, 0.0],
            obstacles: [{type: box, position: [1.8, 0.35], size: [0.15, 0.45, 0.19]},
                        {type: box, position: [3.6, 0.0], size: [0.20, 1.0, 0.15]}]}
    - name: B-D-A
      set: {name: centauro-sweep-B-D-A, duration_s: 600, goal.position: [7.0, 0.0], goal.tolerance_m: 0.2,
            obstacles: [{type: box, position: [2.0, 0.0], size: [0.40, 1.0, 0.15]},
                        {type: box, position: [3.8, 0.0], size: [0.15, 0.45, 0.19]},
                        {type: box, position: [5.6, 0.0], size: [0.20, 1.0, 0.15]}]}
    - name: A-turned
      set: {name: centauro-sweep-A-turned, duration_s: 240, goal.position: [3.6, 0.0],
            obstacles: [{type: box, position: [2.0, 0.0], size: [0.20, 1.2, 0.15], yaw_deg: 15}]}
    - name: two-bars
      set: {name: centauro-sweep-two-bars, duration_s: 420, goal.position: [5.4, 0.0],
            obstacles: [{type: box, position: [2.0, 0.0], size: [0.20, 1.0, 0.15]},
                        {type: box, position: [3.8, 0.0], size: [0.20, 1.0, 0.15]}]}
  start:
    - {name: s1, set: {robot.start.x: 0.18, robot.start.y: 0.56}}
    - {name: s2, set: {robot.start.x: 0.39, robot.start.y: -0.38}}
    - {name: s3, set: {robot.start.x: -0.28, robot.start.y: 0.52}}
    - {name: s4, set: {robot.start.x: 0.42, robot.start.y: -0.04}}
    - {name: s5, set: {robot.start.x: -0.28, robot.start.y: -0.31}}
