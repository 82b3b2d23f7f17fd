name: all-keys
units: m
vehicle:
  tractor: {wheelbase: 2.5, length: 4, width: 1.8, rear_overhang: 0.7, wheel_radius: 0.3, track: 1.5, max_steering: 35}
  trailers:
    - {hitch_offset: 0.5, length: 3, width: 1.8, rear_overhang: 0.5, body_length: 3.6, wheel_radius: 0.3, track: 1.5}
    - {hitch_offset: -0.3, length: 2.5, width: 1.6, steerable: true, max_steering: 30}
start: {x: 0, y: 0, heading: 0, steering: 0, trailers: [0, 0], trailer_steering: [0]}
goal: {x: 12, y: 3, heading: 10, trailers: [5, 0], trailer_steering: [0]}
limits: {steering: 30, jackknife: 60, trailer_steering: 25}
obstacles:
  - [[5, 6], [8, 6], [8, 8], [5, 8]]
  - [[-3, -6], [3, -6], [0, -4]]
collision_points: 12
planner:
  harmonics: 4
  path_points: 41
  tolerance: 0.02
  max_iterations: 30
  rest_to_rest: false
  initial_guess:
    - {until: 0.5, speed: 8, steering_rate: 10, trailer_steering_rates: [0]}
    - {until: 1, speed: 8, steering_rate: -10, trailer_steering_rates: [2]}
simulation: {max_speed: 0.5, friction: 1.0, timestep: 0.002, controller: open-loop, max_position_error: 0.05, max_heading_error_deg: 2, max_slip: 0.02, max_final_position_error: 0.05}
