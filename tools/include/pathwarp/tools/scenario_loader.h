// Reading scenario files (YAML, INTERFACES.md section 3).
#ifndef PATHWARP_TOOLS_SCENARIO_LOADER_H_
#define PATHWARP_TOOLS_SCENARIO_LOADER_H_

#include <string>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/input_error.h"

namespace pathwarp {

// Thrown by a loader built without the sim library (PATHWARP_HAVE_SIM) for a
// scenario that names mesh files: the light `pathwarp` front end then hands
// the command to pathwarp-full (tools/front_end/main.cc).
class SimRequiredError : public InputError {
 public:
  using InputError::InputError;
};

// The largest planner.time_limit (s, wall clock of one plan): an hour. The
// loader rejects more (exit 1, naming the key and the maximum).
inline constexpr double kMaxTimeLimitS = 3600;

// Reads the scenario file at `path` into a Scenario: lengths stay in the
// file's units; angles in the file are degrees and are stored in radians
// (except simulation.max_heading_error_deg, which stays in degrees); start
// and goal become full state vectors in planner order (x, y, steering,
// heading, trailer headings, steerable trailers' wheel angles).
//
// Required keys: units (inch | m); vehicle.tractor.{wheelbase, length,
// width}; for every trailer {hitch_offset, length, width}; start and goal
// {x, y, heading}. Defaults for the others:
//   name                        the file name without its extension
//   tractor.rear_overhang       (length - wheelbase) / 2
//   tractor.wheel_radius        0.18 * tractor width
//   tractor.track               0.8 * tractor width
//   trailer.rear_overhang       0
//   trailer.body_length         length + rear_overhang (the body reaches the hitch)
//   trailer.steerable           false
//   trailer.wheel_radius/track  the tractor's
//   tractor/trailer mesh        none; a given mesh path is resolved against the
//                               scenario file's folder and must exist
//   start/goal steering         0
//   start/goal trailers         the tractor's heading (vehicle straight)
//   start/goal trailer_steering 0 for every steerable trailer
//   limits.*                    unconstrained (null also means unconstrained)
//   obstacles                   none
//   collision_points            28
//   planner.*                   as in PlannerSettings (scenario.h)
//   initial_guess segments      speed, steering_rate 0; trailer_steering_rates 0
//   simulation.*                as in SimulationSettings (scenario.h)
// initial_guess is a list of segments {until, speed, steering_rate,
// trailer_steering_rates}, with until increasing in (0, 1] and the last one
// 1; or {from: NAME}, another scenario NAME.yaml in the same folder (stored
// as NAME; the file must exist); or {from_plan: FILE}, stored resolved
// against the scenario file's folder, which must be a readable plan.json for
// the same vehicle (state and input names) and the same harmonics.
//
// Checks types, finiteness (.nan and .inf are rejected), signs, list sizes
// (one trailer heading per trailer, one trailer steering angle per steerable
// trailer), unknown and duplicate keys, and then ValidateScenario
// (plan_scenario.h). Throws InputError (input_error.h) naming the file, the
// YAML line when known, the key and the problem, on the first problem found,
// including a missing or unreadable file and malformed YAML.
Scenario LoadScenario(const std::string& path);

// As LoadScenario, for scenario text already in memory (YAML, or JSON, which
// is YAML too): `path` names it in messages, its folder resolves relative
// paths (meshes, initial_guess.from and .from_plan) and its stem is the
// default name. The file at `path` need not exist.
Scenario LoadScenarioFromText(const std::string& text, const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_SCENARIO_LOADER_H_
