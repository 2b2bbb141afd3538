# A low deep box across the path, to step on or climb over (titan8 paper 6.2: 100 mm high,
# 400 mm deep on the titan8's 0.18 m standing height and 0.5 m stance). Height in standing
# heights, depth, width and position in stance lengths.
name: low-box
description: low deep box across the path (step on / climb over)
units: {height: standing_height, length: stance_length}
goal: {distance: 5.0, tolerance: 0.4}
obstacles:
  - {type: box, at: 2.2, size: [0.8, 4.0, 0.55]}
