# A row of four low bars (hyq paper sec. VII-A, Fig. 9 bottom: 10 cm high, 5 cm deep, centres
# 0.35, 0.40, 0.45 m apart, on HyQ's 0.5975 m standing height and 0.74 m stance). Heights in
# standing heights, depths, spacings and widths in stance lengths.
name: bars
description: row of four low bars (HyQ)
units: {height: standing_height, length: stance_length}
goal: {distance: 6.0, tolerance: 0.4}
obstacles:
  - {type: box, at: 2.0, size: [0.07, 3.0, 0.17]}
  - {type: box, at: 2.47, size: [0.07, 3.0, 0.17]}
  - {type: box, at: 3.01, size: [0.07, 3.0, 0.17]}
  - {type: box, at: 3.62, size: [0.07, 3.0, 0.17]}
