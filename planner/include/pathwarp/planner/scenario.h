// Plain description of a planning problem: vehicle geometry, start and goal,
// limits, obstacles, planner and simulation settings. No I/O here: the
// command-line tools read it from YAML (tools/scenario_loader.h); the planner
// and the MuJoCo model generator both read it, so they see the same vehicle.
#ifndef PATHWARP_PLANNER_SCENARIO_H_
#define PATHWARP_PLANNER_SCENARIO_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pathwarp {

enum class LengthUnit { kInch, kMeter };

// Meters per one file length unit (0.0254 for inch, 1 for m).
double MetersPerUnit(LengthUnit unit);
// "inch" or "m".
const char* LengthUnitName(LengthUnit unit);

// The replay's controller (simulation.controller): feed-forward plus a
// time-varying LQR on the tracking error, or feed-forward only.
enum class Controller { kTracking, kOpenLoop };

// "tracking", "open-loop"
const char* ControllerName(Controller controller);

// The controller of that name into *controller; false (and *controller
// untouched) when no controller has that name.
bool ParseController(const std::string& name, Controller* controller);

// All lengths in the scenario's units; all angles in radians.
struct TractorGeometry {
  double wheelbase = 0;      // rear axle to front axle (L)
  double length = 0;         // body length
  double width = 0;          // body width
  double rear_overhang = 0;  // body's rear edge behind the rear axle
  double wheel_radius = 0;   // used by the physics model
  double track = 0;          // left-right wheel distance
  // physical steering range of the vehicle (bicycle angle, radians; 0: not
  // given, the physics model then uses limits.steering); the planner's own
  // limit is limits.steering
  double max_steering = 0;
  std::string mesh;  // optional visual mesh (empty: none)
};

struct TrailerGeometry {
  double hitch_offset = 0;  // hitch behind the preceding body's rear axle (d); < 0: in front
  double length = 0;        // hitch to this trailer's axle (l)
  double width = 0;
  double rear_overhang = 0;  // body's rear edge behind this trailer's axle
  double body_length = 0;    // body from its rear edge forward
  double wheel_radius = 0;
  double track = 0;
  bool steerable = false;   // wheels steered by an extra input
  double max_steering = 0;  // physical wheel-angle range of a steerable trailer (rad; 0: not given)
  std::string mesh;
};

struct VehicleGeometry {
  TractorGeometry tractor;
  std::vector<TrailerGeometry> trailers;  // in order from the tractor

  int num_trailers() const { return static_cast<int>(trailers.size()); }
  int num_steerable() const;
  // state dimension: x, y, steering, heading, trailer headings, trailer wheel angles
  int num_states() const { return 4 + num_trailers() + num_steerable(); }
  // input dimension: speed, steering rate, one steering rate per steerable trailer
  int num_inputs() const { return 2 + num_steerable(); }
};

// Optional limits (radians); std::nullopt: unconstrained.
struct Limits {
  std::optional<double> steering;          // |phi| <= steering
  std::optional<double> jackknife;         // |theta_{i-1} - theta_i| <= jackknife at every hitch
  std::optional<double> trailer_steering;  // |alpha_i| <= trailer_steering
};

using Polygon = std::vector<Eigen::Vector2d>;  // simple polygon, file units, either orientation

// One piece of a piecewise-constant initial guess: inputs held until `until`.
struct GuessSegment {
  double until = 1.0;                          // normalized time in (0, 1]
  double speed = 0;                            // file units per unit normalized time
  double steering_rate = 0;                    // rad per unit normalized time
  std::vector<double> trailer_steering_rates;  // rad per unit time, one per steerable trailer
};

// With no segments and neither from_scenario nor from_plan the guess is
// automatic (`initial_guess: auto`, the default): the seed portfolio of
// seed_portfolio.h, starting with the global search.
struct InitialGuess {
  std::vector<GuessSegment> segments;  // used when from_scenario and from_plan are empty
  std::string from_scenario;           // name of another scenario in the same folder
  std::string from_plan;               // path to a plan.json (resolved by the loader)
};

inline constexpr int kMaxObjectiveRestarts = 2;  // planner.objective.restarts
// planner.objective's weights are unitless (each term is divided by its value
// at the feasibility-only plan), so only their ratios matter; this maximum
// keeps the weighted terms and their gradients far from overflow
inline constexpr double kMaxObjectiveWeight = 1e6;

// planner.objective: what the optimization stage (path_optimizer.h) minimizes
// once a plan is feasible. Each term is divided by its value on the
// feasibility-only plan (floored, see path_cost.h), so the weights are
// unitless shares; all weights 0 (the default) turns the stage off. The
// steering-rate terms need a length term beside them (ValidateScenario): the
// rates are per unit of normalized time, so on their own ever longer paths
// lower them.
struct ObjectiveSettings {
  double length = 0;           // tractor rear-axle path length
  double trailer_length = 0;   // last trailer's axle path length (the tractor's without trailers)
  double cusps = 0;            // smooth count of direction changes
  double cusp_sharpness = 0;   // steering angle squared at the direction changes
  double steering_effort = 0;  // integral of the squared steering rates
  double peak_steering_rate = 0;  // smooth maximum of |steering rate|
  double time_budget = 1;         // s of wall clock for the stage (within time_limit)
  // other starts: plans refined from this many length-first global searches
  // are descended too (beside the feasibility-only plan, on a second thread
  // and on the first once its descent has ended), and the cheapest plan
  // wins; 0 .. kMaxObjectiveRestarts
  int restarts = 2;
  bool enabled() const {
    return length > 0 || trailer_length > 0 || cusps > 0 || cusp_sharpness > 0 ||
           steering_effort > 0 || peak_steering_rate > 0;
  }
};

// The weights `pathwarp plan --optimize` uses for a scenario without any, and
// those docs/performance.md measures: length 1, trailer_length 0.5, cusps
// 0.2, steering_effort 0.05 (time_budget and restarts: their defaults).
inline ObjectiveSettings DefaultObjectiveWeights() {
  ObjectiveSettings o;
  o.length = 1;
  o.trailer_length = 0.5;
  o.cusps = 0.2;
  o.steering_effort = 0.05;
  return o;
}

// Switches the optimization on: `objective` unchanged when it has a weight,
// else DefaultObjectiveWeights() with its own time_budget and restarts
// (pathwarp plan --optimize, pathwarp.plan(..., optimize=True)).
inline void EnableObjective(ObjectiveSettings* objective) {
  if (objective->enabled()) return;
  ObjectiveSettings o = DefaultObjectiveWeights();
  o.time_budget = objective->time_budget;
  o.restarts = objective->restarts;
  *objective = o;
}

struct PlannerSettings {
  int harmonics = 20;       // K: 2K+1 Fourier terms per input
  int path_points = 101;    // N
  double tolerance = 0.01;  // end-point error and max violation
  int max_iterations = 100;
  bool rest_to_rest = true;  // speed zero at t = 0 and t = 1
  InitialGuess initial_guess;
  double time_limit = 10;  // s, wall clock for the whole job (search and refinement)
  ObjectiveSettings objective;
};

struct SimulationSettings {
  double max_speed = 0.5;  // m/s at the driven wheels: sets the real duration
  // the time schedule (time_schedule.h): with max_acceleration > 0 the
  // replay follows the time-optimal profile under max_speed, this
  // acceleration of the driven wheels (m/s^2) and max_steering_rate (rad/s,
  // 0: none); with max_acceleration 0 (the default) one constant scale puts
  // the peak driven-wheel speed at max_speed
  double max_acceleration = 0;
  double max_steering_rate = 0;
  double friction = 1.0;
  double timestep = 0.002;  // s
  Controller controller = Controller::kTracking;
  // thresholds (SI); see docs/scenario-format.md
  double max_position_error = 0.05;  // m
  double max_heading_error_deg = 2.0;
  double max_slip = 0.02;                  // m/s
  double max_final_position_error = 0.05;  // m
};

// Static surroundings from a mesh file (environment: {mesh, scale, up}).
struct EnvironmentSettings {
  std::string mesh;      // resolved path; empty: none
  double scale = 1;      // mesh units -> scenario units
  std::string up = "z";  // the mesh's up axis: x, y or z (+ or - prefix allowed)
};

// One perturbation's distribution (validation): a fixed value, uniform in
// [a, b], or normal with mean a and standard deviation b. Samples of a
// normal are clipped to the quantity's valid range (docs/scenario-format.md).
struct Distribution {
  enum class Kind { kFixed, kUniform, kNormal };
  Kind kind = Kind::kFixed;
  double a = 0, b = 0;
};

// Monte Carlo validation under model error (`pathwarp validate`): what may
// differ between the real vehicle and the planner's. Absent perturbations do
// not vary. Lengths in the scenario's units, angles in radians, times in s.
struct ValidationSettings {
  int samples = 100;  // default of --samples
  uint64_t seed = 1;  // default of --seed
  double min_success = 0.95;
  std::optional<Distribution> friction;  // tyre friction coefficient (absolute)
  // per body (tractor first): one distribution for every body, drawn
  // independently, or one per body
  std::vector<Distribution> mass_scale, inertia_scale;
  std::vector<Distribution> wheel_radius_error;     // relative
  std::vector<Distribution> hitch_offset_error;     // per trailer (one for all, or one each)
  std::optional<Distribution> steering_bias;        // rad
  std::optional<Distribution> steering_gain_error;  // relative
  std::optional<Distribution> actuator_delay;       // s
  std::optional<Distribution> start_x, start_y, start_heading;
  double feedback_position_noise = 0;  // standard deviation, scenario units
  double feedback_heading_noise = 0;   // rad
};

struct Scenario {
  std::string name;
  std::string source_path;  // file it was read from (for messages); may be empty
  LengthUnit units = LengthUnit::kInch;
  VehicleGeometry vehicle;
  // full state vectors in planner order (radians): x, y, steering, heading,
  // trailer headings (absolute), trailer wheel angles
  Eigen::VectorXd start;
  Eigen::VectorXd goal;
  Limits limits;
  std::vector<Polygon> obstacles;
  EnvironmentSettings environment;
  int collision_points = 28;
  PlannerSettings planner;
  SimulationSettings simulation;
  ValidationSettings validation;
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_SCENARIO_H_
