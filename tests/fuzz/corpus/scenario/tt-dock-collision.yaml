# The paper's third docking case (Fig. 7): the limits of tt-dock-limits and
# collision of 28 points on the body outlines (and of the dock's corners
# with the body rectangles) against a contour map of the dock.
# Unlike the paper, it does not start from the tt-dock-limits result: that
# path ends driving forward, so its trailer reaches the bay through the
# dock's back wall, and Newton stays in that local minimum. A forward-then-
# backward guess (drive past the bay, back in) converges.
name: tt-dock-collision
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
start: {x: 0, y: 0, heading: 0, steering: 0, trailers: [0]}
# trailer axle at (80, -31.25), its rear edge at y = -39.25: inside the bay
goal: {x: 80, y: 20, heading: 90, steering: 0, trailers: [90]}
limits:
  steering: 30
  jackknife: 60
obstacles:                   # the loading dock: a U with a 34 in wide bay at x 63..97
  - [[-80, -60], [220, -60], [220, -14], [97, -14], [97, -42], [63, -42], [63, -14], [-80, -14]]
collision_points: 28
planner:
  harmonics: 20              # 41 terms per input
  path_points: 101
  tolerance: 0.01
  max_iterations: 100
  rest_to_rest: true
  initial_guess:             # forward past the bay, then back into it
    - {until: 0.5, speed: 150, steering_rate: 0}
    - {until: 1.0, speed: -150, steering_rate: 0}
simulation:
  max_speed: 0.5
