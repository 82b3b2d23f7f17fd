# A tractor with two trailers (the second hitched in front of the first
# trailer's axle, gooseneck style) turning 90 degrees left in a yard.
name: tt2-turn
units: inch
vehicle:
  tractor:
    wheelbase: 26.5
    length: 48
    width: 22
    rear_overhang: 11
    wheel_radius: 4
    track: 18
  trailers:
    - hitch_offset: 12.25
      length: 39
      width: 22
      rear_overhang: 8
      body_length: 47
    - hitch_offset: -4
      length: 30
      width: 22
      rear_overhang: 6
      body_length: 40
start: {x: 0, y: 0, heading: 0, trailers: [0, 0]}
goal: {x: 150, y: 120, heading: 90, trailers: [90, 90]}
planner:
  harmonics: 20
  path_points: 101
  tolerance: 0.01
  initial_guess:
    - {until: 1.0, speed: 250, steering_rate: 0}
simulation:
  max_speed: 0.5
