# A step up onto a platform three stance lengths long and down again (centauro paper obstacle B,
# 0.40 x 1 x 0.15 m, is stepped on and down: 0.21 of its 0.72 m standing height). Height in standing
# heights, depth, width and position in stance lengths.
name: step
description: step up onto a platform and down again
units: {height: standing_height, length: stance_length}
goal: {distance: 6.5, tolerance: 0.4}
obstacles:
  - {type: box, at: 3.5, size: [3.0, 4.0, 0.25]}
