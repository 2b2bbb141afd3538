# Control: flat ground, no obstacle. Goal distance and tolerance in stance lengths (front-most
# minus hind-most neutral foot x of the robot card).
name: flat
description: flat ground, no obstacle (control)
units: {height: standing_height, length: stance_length}
goal: {distance: 5.0, tolerance: 0.4}
