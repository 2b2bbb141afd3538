# A tall column on the path, to walk around (titan8 paper 6.3: 250 x 250 x 400 mm on the titan8's
# 0.18 m standing height and 0.5 m stance). Height in standing heights (twice the body's), footprint
# and position in stance lengths.
name: column
description: tall column on the path (detour)
units: {height: standing_height, length: stance_length}
goal: {distance: 5.0, tolerance: 0.4}
obstacles:
  - {type: box, at: 2.5, size: [0.5, 0.5, 2.2]}
