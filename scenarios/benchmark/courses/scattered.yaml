# A scattered field of small ellipsoids (tactile hexapod paper sec. 2.2, low density, small
# class), drawn from the seed. Heights in standing heights: the paper's 3-5 cm on the hexapod's
# 0.095 m are 0.32-0.53. Spacings, sizes and the field in stance lengths: the paper's R >= 15 cm,
# L 2-3 cm, W 3-10 cm and 0.5 m corridor on the hexapod's 0.26 m stance.
name: scattered
description: scattered field of small obstacles (hexapod paper, low density, small height class)
units: {height: standing_height, length: stance_length}
goal: {distance: 5.0, tolerance: 0.4}
scattered:
  start: 1.0
  length: 3.0
  width: 1.9
  spacing: [0.58, null]
  height: [0.32, 0.53]
  obstacle_length: [0.08, 0.12]
  obstacle_width: [0.12, 0.38]
