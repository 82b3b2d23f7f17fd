# A car alone (no trailers), metric: parallel parking one car width to the left.
name: car-parallel-park
units: m
vehicle:
  tractor:
    wheelbase: 2.7
    length: 4.5
    width: 1.8
    rear_overhang: 0.9
    wheel_radius: 0.32
    track: 1.55
start: {x: 0, y: 0, heading: 0}
goal: {x: 0, y: 2.2, heading: 0}
planner:
  harmonics: 10
  path_points: 101
  tolerance: 0.01
  initial_guess:
    - {until: 0.5, speed: 8, steering_rate: 0}
    - {until: 1.0, speed: -8, steering_rate: 0}
simulation:
  max_speed: 1.0
