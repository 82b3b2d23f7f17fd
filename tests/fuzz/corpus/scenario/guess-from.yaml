units: inch
vehicle: {tractor: {wheelbase: 25, length: 38, width: 22}}
start: {x: 0, y: 0, heading: 0}
goal: {x: 100, y: 20, heading: 0}
planner: {initial_guess: {from: tt-dock-free}}
environment: {mesh: dock.obj, scale: 2.5, up: -y}
