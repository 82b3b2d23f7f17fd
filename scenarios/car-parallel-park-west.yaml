# car-parallel-park facing -x: the same manoeuvre (one car width to the
# driver's left) with every heading near 180 deg, so the planned headings
# cross +-180 deg while the simulator's lie in (-180, 180]. Holds the
# tracking controller's heading wrap to account in the regression suite.
name: car-parallel-park-west
units: m
vehicle:
  tractor:
    wheelbase: 2.7
    length: 4.5
    width: 1.8
    rear_overhang: 0.9
    wheel_radius: 0.32
    track: 1.55
start: {x: 0, y: 0, heading: 180}
goal: {x: 0, y: -2.2, heading: 180}
planner:
  harmonics: 10
  path_points: 101
  tolerance: 0.01
  initial_guess:
    - {until: 0.5, speed: 8, steering_rate: 0}
    - {until: 1.0, speed: -8, steering_rate: 0}
simulation:
  max_speed: 1.0
