# A low thin bar across the path, to stride over (titan8 paper 6.1: 80 mm high, 80 mm deep on the
# titan8's 0.18 m standing height and 0.5 m stance). Height in standing heights, depth, width and
# position in stance lengths.
name: low-bar
description: low thin bar across the path (stride over)
units: {height: standing_height, length: stance_length}
goal: {distance: 4.5, tolerance: 0.4}
obstacles:
  - {type: box, at: 2.0, size: [0.16, 4.0, 0.44]}
