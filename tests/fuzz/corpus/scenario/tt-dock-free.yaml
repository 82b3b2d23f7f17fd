# The paper's first docking case (Divelbiss & Wen 1997, Fig. 4): the
# tractor-trailer starts facing +x with the trailer in line and backs the
# trailer into a loading bay, ending facing +y. No limits, no obstacles: the
# solution's steering and jackknife angles are unrealistically large, which is
# what the constrained cases fix.
name: tt-dock-free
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
obstacles:                   # the loading dock: a U with a 34 in wide bay at x 63..97
  - [[-80, -60], [220, -60], [220, -14], [97, -14], [97, -42], [63, -42], [63, -14], [-80, -14]]
collision_points: 0          # the planner ignores the dock; the replay does not
planner:
  harmonics: 20              # 41 terms per input
  path_points: 101
  tolerance: 0.01
  max_iterations: 100
  rest_to_rest: true
  initial_guess:             # forward, backward, forward; no steering
    - {until: 0.333, speed: 150, steering_rate: 0}
    - {until: 0.667, speed: -150, steering_rate: 0}
    - {until: 1.0, speed: 150, steering_rate: 0}
simulation:
  max_speed: 0.5
