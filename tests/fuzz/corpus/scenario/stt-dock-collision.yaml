# The paper's steerable-trailer docking with collision (Fig. 9): the limits
# of stt-dock-limits plus the dock, 28 body points. Like tt-dock-collision
# (and unlike the paper) it starts from a forward-backward guess, not from
# the stt-dock-limits result, which ends driving forward through the bay's
# back wall.
name: stt-dock-collision
units: inch
vehicle:
  tractor:
    wheelbase: 26.5
    length: 48
    width: 22
    rear_overhang: 11
    wheel_radius: 4
    track: 18
    max_steering: 30         # the steering linkage stops at 30 deg (bicycle angle)
  trailers:
    - hitch_offset: 12.25
      length: 39
      width: 22
      rear_overhang: 8
      body_length: 47
      steerable: true
      max_steering: 30
start: {x: 0, y: 0, heading: 0, steering: 0, trailers: [0], trailer_steering: [0]}
# trailer axle at (80, -31.25), its rear edge at y = -39.25: inside the bay
goal: {x: 80, y: 20, heading: 90, steering: 0, trailers: [90], trailer_steering: [0]}
limits:
  steering: 30
  jackknife: 30
  trailer_steering: 30
obstacles:                   # the loading dock: a U with a 34 in wide bay at x 63..97
  - [[-80, -60], [220, -60], [220, -14], [97, -14], [97, -42], [63, -42], [63, -14], [-80, -14]]
collision_points: 28
planner:
  harmonics: 15              # 31 terms per input
  path_points: 101
  tolerance: 0.01
  max_iterations: 100
  rest_to_rest: true
  initial_guess:             # forward past the bay, then back into it
    - {until: 0.5, speed: 150, steering_rate: 0, trailer_steering_rates: [0]}
    - {until: 1.0, speed: -150, steering_rate: 0, trailer_steering_rates: [0]}
simulation:
  max_speed: 0.5
