# A pallet across the path (hyq paper sec. VII-A, Fig. 9 top: 10 cm high, 70 cm deep on HyQ's
# 0.5975 m standing height and 0.74 m stance): lower and longer than the low box, walked over.
# Height in standing heights, depth, width and position in stance lengths.
name: pallet
description: pallet across the path (HyQ)
units: {height: standing_height, length: stance_length}
goal: {distance: 6.0, tolerance: 0.4}
obstacles:
  - {type: box, at: 2.8, size: [0.95, 3.0, 0.17]}
