# tt-dock-collision with the loading dock as a mesh file (models/dock.obj, the
# same U extruded to 12 in, written by models/make_dock.py) instead of a
# polygon. The loader turns the mesh's footprint between just above the ground
# and the vehicle's height into obstacles, so it plans, replays and renders
# like its polygon twin; the replay collides against the same footprint and
# shows the mesh.
name: tt-dock-mesh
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
environment: {mesh: ../models/dock.obj, scale: 1, up: z}   # inch, z up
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
