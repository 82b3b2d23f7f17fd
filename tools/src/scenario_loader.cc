#include "pathwarp/tools/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/input_limits.h"
#include "pathwarp/planner/plan_scenario.h"
#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/mesh_footprint.h"
#include "pathwarp/sim/mesh_import.h"
#endif
#include "pathwarp/tools/initial_guess.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// 1-based line of a parsed node; 0 when unknown
int LineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string Join(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

std::string Index(const std::string& parent, size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

// what a node holds, for messages
std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  double number = 0;
  const bool plain_number = node.Tag() != "!" && YAML::convert<double>::decode(node, number);
  return plain_number ? text : "\"" + text + "\"";
}

// a mapping node with its values by key, in file order checked for unknown
// and duplicate keys
struct Map {
  std::string key;  // dotted path of the mapping; empty at the top level
  YAML::Node node;
  std::map<std::string, YAML::Node> values;

  bool Has(const std::string& name) const { return values.count(name) > 0; }
  // the value, or an undefined node when absent
  YAML::Node Get(const std::string& name) const {
    const auto it = values.find(name);
    return it == values.end() ? YAML::Node(YAML::NodeType::Undefined) : it->second;
  }
};

class Loader {
 public:
  explicit Loader(std::string path, const std::string* text = nullptr)
      : path_(std::move(path)), text_(text) {
    dir_ = fs::path(path_).parent_path();
  }

  Scenario Load();

 private:
  [[noreturn]] void Fail(const YAML::Node& where, const std::string& key,
                         const std::string& problem) const {
    throw InputError(path_, key, problem, LineOf(where));
  }

  // checks the node is a mapping whose keys are all in `allowed`
  Map OpenMap(const YAML::Node& node, const std::string& key,
              std::initializer_list<const char*> allowed);
  YAML::Node Required(const Map& map, const char* name) const;

  // scalars; each records the line of `key`
  double Number(const YAML::Node& node, const std::string& key);
  double Positive(const YAML::Node& node, const std::string& key);
  double NonNegative(const YAML::Node& node, const std::string& key);
  // an angle in degrees in (0, 90), returned in radians
  double SteeringRange(const YAML::Node& node, const std::string& key);
  int Integer(const YAML::Node& node, const std::string& key, int min_value);
  bool Bool(const YAML::Node& node, const std::string& key);
  std::string String(const YAML::Node& node, const std::string& key);
  std::vector<YAML::Node> List(const YAML::Node& node, const std::string& key);
  // a list of `count` numbers (degrees when `degrees`, stored in radians)
  std::vector<double> Numbers(const YAML::Node& node, const std::string& key, size_t count,
                              const std::string& what, bool degrees);
  // a file path resolved against the scenario's folder
  std::string ResolvePath(const std::string& file) const;

  void LoadVehicle(const YAML::Node& node, VehicleGeometry* vehicle);
  Eigen::VectorXd LoadState(const YAML::Node& node, const std::string& key,
                            const VehicleGeometry& vehicle);
  void LoadLimits(const YAML::Node& node, Limits* limits);
  void LoadObstacles(const YAML::Node& node, std::vector<Polygon>* obstacles);
  void LoadPlanner(const YAML::Node& node, const VehicleGeometry& vehicle, Scenario* scenario);
  void LoadObjective(const YAML::Node& node, ObjectiveSettings* objective);
  void LoadInitialGuess(const YAML::Node& node, const VehicleGeometry& vehicle, Scenario* scenario);
  void LoadSimulation(const YAML::Node& node, SimulationSettings* simulation);
  void LoadEnvironment(const YAML::Node& node, EnvironmentSettings* environment);
  // validation: (Monte Carlo under model error)
  void LoadValidation(const YAML::Node& node, const VehicleGeometry& vehicle,
                      ValidationSettings* validation);
  // a number, {uniform: [lo, hi]} or {normal: [mean, sd]}, times `scale`;
  // values (bounds, the mean) must lie above `min` (at or above when
  // `min_inclusive`)
  Distribution LoadDistribution(const YAML::Node& node, const std::string& key, double scale,
                                double min, bool min_inclusive);
  // one distribution for all `count` items, or a list of `count`
  std::vector<Distribution> LoadDistributions(const YAML::Node& node, const std::string& key,
                                              size_t count, const std::string& what, double min,
                                              bool min_inclusive);
  // checks the mesh files import; appends the environment's footprint to the obstacles
  void LoadMeshes(Scenario* scenario);
  void CheckGuessPlan(const Scenario& scenario);
  [[noreturn]] void FailValidation(const std::string& problem) const;

  std::string path_;
  const std::string* text_ = nullptr;  // the file's text, when given instead of the file
  fs::path dir_;
  std::map<std::string, int> lines_;              // key -> line, for ValidateScenario's messages
  YAML::Node from_plan_node_;                     // where initial_guess.from_plan was given
  std::map<std::string, YAML::Node> mesh_nodes_;  // key -> where a mesh file was given
};

Map Loader::OpenMap(const YAML::Node& node, const std::string& key,
                    std::initializer_list<const char*> allowed) {
  if (!node.IsMap()) {
    Fail(node, key, "expected a mapping, got " + Describe(node));
  }
  lines_[key] = LineOf(node);
  Map map;
  map.key = key;
  map.node = node;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node name_node = it->first;  // a copy: the iterator yields temporaries
    if (!name_node.IsScalar()) {
      Fail(name_node, key, "expected keys to be names, got " + Describe(name_node));
    }
    const std::string name = name_node.Scalar();
    bool known = false;
    for (const char* a : allowed) known = known || name == a;
    if (!known) {
      std::string names;
      for (const char* a : allowed) names += std::string(names.empty() ? "" : ", ") + a;
      Fail(name_node, Join(key, name), "unknown key (expected one of: " + names + ")");
    }
    if (map.Has(name)) Fail(name_node, Join(key, name), "duplicate key");
    map.values[name] = it->second;
  }
  return map;
}

YAML::Node Loader::Required(const Map& map, const char* name) const {
  if (!map.Has(name)) {
    // the line of the enclosing mapping, except at the top level
    throw InputError(path_, Join(map.key, name), "missing required key",
                     map.key.empty() ? 0 : LineOf(map.node));
  }
  return map.Get(name);
}

double Loader::Number(const YAML::Node& node, const std::string& key) {
  lines_[key] = LineOf(node);
  double value = 0;
  if (!node.IsScalar() || node.Tag() == "!" || !YAML::convert<double>::decode(node, value)) {
    Fail(node, key, "expected a number, got " + Describe(node));
  }
  if (!std::isfinite(value)) Fail(node, key, "expected a finite number, got " + Describe(node));
  return value;
}

double Loader::Positive(const YAML::Node& node, const std::string& key) {
  const double value = Number(node, key);
  if (!(value > 0)) Fail(node, key, "expected a positive number, got " + Describe(node));
  return value;
}

double Loader::SteeringRange(const YAML::Node& node, const std::string& key) {
  const double value = Number(node, key);
  if (!(value > 0 && value < 90)) {
    Fail(node, key, "expected an angle in degrees between 0 and 90, got " + Describe(node));
  }
  return value * kRadPerDeg;
}

double Loader::NonNegative(const YAML::Node& node, const std::string& key) {
  const double value = Number(node, key);
  if (value < 0) Fail(node, key, "expected a number >= 0, got " + Describe(node));
  return value;
}

int Loader::Integer(const YAML::Node& node, const std::string& key, int min_value) {
  lines_[key] = LineOf(node);
  double value = 0;
  if (!node.IsScalar() || node.Tag() == "!" || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value) || value != std::floor(value)) {
    Fail(node, key, "expected an integer, got " + Describe(node));
  }
  if (value < min_value || value > std::numeric_limits<int>::max()) {
    Fail(node, key,
         "expected an integer >= " + std::to_string(min_value) + ", got " + Describe(node));
  }
  return static_cast<int>(value);
}

bool Loader::Bool(const YAML::Node& node, const std::string& key) {
  lines_[key] = LineOf(node);
  bool value = false;
  if (!node.IsScalar() || node.Tag() == "!" || !YAML::convert<bool>::decode(node, value)) {
    Fail(node, key, "expected true or false, got " + Describe(node));
  }
  return value;
}

std::string Loader::String(const YAML::Node& node, const std::string& key) {
  lines_[key] = LineOf(node);
  if (!node.IsScalar()) Fail(node, key, "expected a string, got " + Describe(node));
  return node.Scalar();
}

std::vector<YAML::Node> Loader::List(const YAML::Node& node, const std::string& key) {
  lines_[key] = LineOf(node);
  if (!node.IsSequence()) Fail(node, key, "expected a list, got " + Describe(node));
  std::vector<YAML::Node> items;
  for (const YAML::Node& item : node) items.push_back(item);
  return items;
}

std::vector<double> Loader::Numbers(const YAML::Node& node, const std::string& key, size_t count,
                                    const std::string& what, bool degrees) {
  const std::vector<YAML::Node> items = List(node, key);
  if (items.size() != count) {
    Fail(
        node, key,
        "expected " + std::to_string(count) + " " + what + ", got " + std::to_string(items.size()));
  }
  std::vector<double> values;
  for (size_t i = 0; i < items.size(); ++i) {
    const double v = Number(items[i], Index(key, i));
    values.push_back(degrees ? v * kRadPerDeg : v);
  }
  return values;
}

std::string Loader::ResolvePath(const std::string& file) const {
  const fs::path p(file);
  return (p.is_absolute() ? p : dir_ / p).lexically_normal().string();
}

void Loader::LoadVehicle(const YAML::Node& node, VehicleGeometry* vehicle) {
  const Map v = OpenMap(node, "vehicle", {"tractor", "trailers"});

  // tractor
  const Map m = OpenMap(Required(v, "tractor"), "vehicle.tractor",
                        {"wheelbase", "length", "width", "rear_overhang", "wheel_radius", "track",
                         "max_steering", "mesh"});
  TractorGeometry& t = vehicle->tractor;
  t.wheelbase = Positive(Required(m, "wheelbase"), "vehicle.tractor.wheelbase");
  t.length = Positive(Required(m, "length"), "vehicle.tractor.length");
  t.width = Positive(Required(m, "width"), "vehicle.tractor.width");
  t.rear_overhang = m.Has("rear_overhang")
                        ? NonNegative(m.Get("rear_overhang"), "vehicle.tractor.rear_overhang")
                        : (t.length - t.wheelbase) / 2;
  t.wheel_radius = m.Has("wheel_radius")
                       ? Positive(m.Get("wheel_radius"), "vehicle.tractor.wheel_radius")
                       : 0.18 * t.width;
  t.track = m.Has("track") ? Positive(m.Get("track"), "vehicle.tractor.track") : 0.8 * t.width;
  if (m.Has("max_steering"))
    t.max_steering = SteeringRange(m.Get("max_steering"), "vehicle.tractor.max_steering");
  if (m.Has("mesh")) {
    t.mesh = ResolvePath(String(m.Get("mesh"), "vehicle.tractor.mesh"));
    mesh_nodes_["vehicle.tractor.mesh"] = m.Get("mesh");
    if (!fs::is_regular_file(t.mesh)) {
      Fail(m.Get("mesh"), "vehicle.tractor.mesh", "no such file: " + t.mesh);
    }
  }

  // trailers
  if (!v.Has("trailers")) return;
  const std::vector<YAML::Node> items = List(v.Get("trailers"), "vehicle.trailers");
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string key = Index("vehicle.trailers", i);
    const Map r = OpenMap(items[i], key,
                          {"hitch_offset", "length", "width", "rear_overhang", "body_length",
                           "steerable", "wheel_radius", "track", "max_steering", "mesh"});
    TrailerGeometry trailer;
    trailer.hitch_offset = Number(Required(r, "hitch_offset"), key + ".hitch_offset");
    trailer.length = Positive(Required(r, "length"), key + ".length");
    trailer.width = Positive(Required(r, "width"), key + ".width");
    trailer.rear_overhang =
        r.Has("rear_overhang") ? NonNegative(r.Get("rear_overhang"), key + ".rear_overhang") : 0;
    trailer.body_length = r.Has("body_length")
                              ? Positive(r.Get("body_length"), key + ".body_length")
                              : trailer.length + trailer.rear_overhang;
    trailer.steerable = r.Has("steerable") ? Bool(r.Get("steerable"), key + ".steerable") : false;
    trailer.wheel_radius = r.Has("wheel_radius")
                               ? Positive(r.Get("wheel_radius"), key + ".wheel_radius")
                               : t.wheel_radius;
    trailer.track = r.Has("track") ? Positive(r.Get("track"), key + ".track") : t.track;
    if (r.Has("max_steering"))
      trailer.max_steering = SteeringRange(r.Get("max_steering"), key + ".max_steering");
    if (r.Has("mesh")) {
      trailer.mesh = ResolvePath(String(r.Get("mesh"), key + ".mesh"));
      mesh_nodes_[key + ".mesh"] = r.Get("mesh");
      if (!fs::is_regular_file(trailer.mesh)) {
        Fail(r.Get("mesh"), key + ".mesh", "no such file: " + trailer.mesh);
      }
    }
    vehicle->trailers.push_back(trailer);
  }
}

Eigen::VectorXd Loader::LoadState(const YAML::Node& node, const std::string& key,
                                  const VehicleGeometry& vehicle) {
  const Map m =
      OpenMap(node, key, {"x", "y", "heading", "steering", "trailers", "trailer_steering"});
  const int num_trailers = vehicle.num_trailers();
  const int num_steerable = vehicle.num_steerable();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(vehicle.num_states());
  x(0) = Number(Required(m, "x"), key + ".x");
  x(1) = Number(Required(m, "y"), key + ".y");
  x(2) = m.Has("steering") ? Number(m.Get("steering"), key + ".steering") * kRadPerDeg : 0;
  x(3) = Number(Required(m, "heading"), key + ".heading") * kRadPerDeg;

  // trailer headings: absolute; default: in line with the tractor
  for (int i = 0; i < num_trailers; ++i) x(4 + i) = x(3);
  if (m.Has("trailers")) {
    const std::vector<double> headings =
        Numbers(m.Get("trailers"), key + ".trailers", static_cast<size_t>(num_trailers),
                "headings (one per trailer in vehicle.trailers)", true);
    for (int i = 0; i < num_trailers; ++i) x(4 + i) = headings[static_cast<size_t>(i)];
  }

  // wheel angles of the steerable trailers
  if (m.Has("trailer_steering")) {
    const std::vector<double> angles = Numbers(
        m.Get("trailer_steering"), key + ".trailer_steering", static_cast<size_t>(num_steerable),
        "angles (one per steerable trailer in vehicle.trailers)", true);
    for (int j = 0; j < num_steerable; ++j) {
      x(4 + num_trailers + j) = angles[static_cast<size_t>(j)];
    }
  }
  return x;
}

void Loader::LoadLimits(const YAML::Node& node, Limits* limits) {
  const Map m = OpenMap(node, "limits", {"steering", "jackknife", "trailer_steering"});
  // a limit in degrees in (0, max) or (0, max]; null or absent: unconstrained
  auto angle = [&](const char* name, double max_deg, bool max_allowed) -> std::optional<double> {
    const YAML::Node value = m.Get(name);
    if (!value.IsDefined() || value.IsNull()) return std::nullopt;
    const std::string key = Join("limits", name);
    const double deg = Number(value, key);
    if (!(deg > 0 && (deg < max_deg || (max_allowed && deg == max_deg)))) {
      Fail(value, key,
           "expected an angle in (0, " + FormatNumber(max_deg) + (max_allowed ? "]" : ")") +
               " degrees, got " + Describe(value));
    }
    return deg * kRadPerDeg;
  };
  limits->steering = angle("steering", 90, false);
  limits->jackknife = angle("jackknife", 180, true);
  limits->trailer_steering = angle("trailer_steering", 90, false);
}

void Loader::LoadObstacles(const YAML::Node& node, std::vector<Polygon>* obstacles) {
  const std::vector<YAML::Node> polygons = List(node, "obstacles");
  for (size_t i = 0; i < polygons.size(); ++i) {
    const std::string key = Index("obstacles", i);
    const std::vector<YAML::Node> points = List(polygons[i], key);
    if (points.size() < 3) {
      Fail(polygons[i], key,
           "expected a polygon of at least 3 points [[x, y], ...], got " +
               std::to_string(points.size()) + " points");
    }
    Polygon polygon;
    for (size_t j = 0; j < points.size(); ++j) {
      const std::vector<double> p =
          Numbers(points[j], Index(key, j), 2, "coordinates [x, y]", false);
      polygon.emplace_back(p[0], p[1]);
    }
    obstacles->push_back(std::move(polygon));
  }
}

void Loader::LoadPlanner(const YAML::Node& node, const VehicleGeometry& vehicle,
                         Scenario* scenario) {
  const Map m = OpenMap(node, "planner",
                        {"harmonics", "path_points", "tolerance", "max_iterations", "rest_to_rest",
                         "initial_guess", "time_limit", "objective"});
  PlannerSettings& p = scenario->planner;
  if (m.Has("harmonics")) p.harmonics = Integer(m.Get("harmonics"), "planner.harmonics", 1);
  if (m.Has("path_points")) {
    p.path_points = Integer(m.Get("path_points"), "planner.path_points", 2);
  }
  if (m.Has("tolerance")) p.tolerance = Positive(m.Get("tolerance"), "planner.tolerance");
  if (m.Has("max_iterations")) {
    p.max_iterations = Integer(m.Get("max_iterations"), "planner.max_iterations", 0);
  }
  if (m.Has("rest_to_rest")) p.rest_to_rest = Bool(m.Get("rest_to_rest"), "planner.rest_to_rest");
  if (m.Has("time_limit")) {
    p.time_limit = Positive(m.Get("time_limit"), "planner.time_limit");
    if (p.time_limit > kMaxTimeLimitS) {
      Fail(m.Get("time_limit"), "planner.time_limit",
           Describe(m.Get("time_limit")) + " s, more than the maximum of " +
               FormatNumber(kMaxTimeLimitS) + " s");
    }
  }
  if (m.Has("initial_guess")) LoadInitialGuess(m.Get("initial_guess"), vehicle, scenario);
  if (m.Has("objective")) LoadObjective(m.Get("objective"), &p.objective);
}

void Loader::LoadObjective(const YAML::Node& node, ObjectiveSettings* objective) {
  const Map m = OpenMap(node, "planner.objective",
                        {"length", "trailer_length", "cusps", "cusp_sharpness", "steering_effort",
                         "effort", "peak_steering_rate", "time_budget", "restarts"});
  // `effort` is the name INTERFACES.md gives the steering effort's weight
  if (m.Has("effort") && m.Has("steering_effort")) {
    Fail(m.Get("effort"), "planner.objective.effort",
         "expected either effort or steering_effort (the same weight), got both");
  }
  const char* effort_key = m.Has("effort") ? "effort" : "steering_effort";
  for (const auto& [name, value] :
       {std::pair{"length", &objective->length},
        std::pair{"trailer_length", &objective->trailer_length},
        std::pair{"cusps", &objective->cusps},
        std::pair{"cusp_sharpness", &objective->cusp_sharpness},
        std::pair{effort_key, &objective->steering_effort},
        std::pair{"peak_steering_rate", &objective->peak_steering_rate}}) {
    if (!m.Has(name)) continue;
    *value = Number(m.Get(name), Join("planner.objective", name));
    if (!(*value >= 0 && *value <= kMaxObjectiveWeight)) {
      Fail(m.Get(name), Join("planner.objective", name),
           "expected a number from 0 to " + FormatNumber(kMaxObjectiveWeight) + ", got " +
               Describe(m.Get(name)));
    }
  }
  if (m.Has("time_budget")) {
    objective->time_budget = Positive(m.Get("time_budget"), "planner.objective.time_budget");
  }
  if (m.Has("restarts")) {
    const YAML::Node& n = m.Get("restarts");
    objective->restarts = Integer(n, "planner.objective.restarts", 0);
    if (objective->restarts > kMaxObjectiveRestarts) {
      Fail(n, "planner.objective.restarts",
           "expected an integer from 0 to " + std::to_string(kMaxObjectiveRestarts) + ", got " +
               Describe(n));
    }
  }
}

void Loader::LoadInitialGuess(const YAML::Node& node, const VehicleGeometry& vehicle,
                              Scenario* scenario) {
  const std::string key = "planner.initial_guess";
  InitialGuess& guess = scenario->planner.initial_guess;

  // auto: the seed portfolio (the default when the key is absent)
  if (node.IsScalar() && node.Scalar() == "auto") return;

  // {from: NAME} or {from_plan: FILE}
  if (node.IsMap()) {
    const Map m = OpenMap(node, key, {"from", "from_plan"});
    if (m.Has("from") == m.Has("from_plan")) {
      Fail(node, key, "expected exactly one of from: NAME or from_plan: FILE");
    }
    if (m.Has("from")) {
      const std::string name = String(m.Get("from"), key + ".from");
      if (name.empty() || name == "." || name == ".." ||
          name.find_first_of("/\\") != std::string::npos) {
        Fail(m.Get("from"), key + ".from",
             "expected the name of a scenario in the same folder, got \"" + name + "\"");
      }
      guess.from_scenario = name;
      const std::string file = InitialGuessScenarioPath(*scenario);
      if (!fs::is_regular_file(file)) {
        Fail(m.Get("from"), key + ".from", "no scenario file " + file);
      }
    } else {
      const std::string file = String(m.Get("from_plan"), key + ".from_plan");
      if (file.empty()) Fail(m.Get("from_plan"), key + ".from_plan", "expected a file name");
      guess.from_plan = ResolvePath(file);
      from_plan_node_ = m.Get("from_plan");  // checked once the vehicle is validated
    }
    return;
  }

  // piecewise-constant inputs
  if (!node.IsSequence()) {
    Fail(node, key,
         "expected auto, a list of segments {until, speed, steering_rate}, {from: NAME} or "
         "{from_plan: FILE}, got " +
             Describe(node));
  }
  const std::vector<YAML::Node> items = List(node, key);
  if (items.empty()) Fail(node, key, "expected at least one segment");
  const size_t num_steerable = static_cast<size_t>(vehicle.num_steerable());
  double previous = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string k = Index(key, i);
    const Map m =
        OpenMap(items[i], k, {"until", "speed", "steering_rate", "trailer_steering_rates"});
    GuessSegment segment;
    const YAML::Node until = Required(m, "until");
    segment.until = Number(until, k + ".until");
    if (!(segment.until > previous && segment.until <= 1)) {
      Fail(until, k + ".until",
           "expected a time in (" + FormatNumber(previous) + ", 1] (increasing), got " +
               Describe(until));
    }
    if (i + 1 == items.size() && segment.until != 1) {
      Fail(until, k + ".until", "expected the last segment to end at 1, got " + Describe(until));
    }
    previous = segment.until;
    if (m.Has("speed")) segment.speed = Number(m.Get("speed"), k + ".speed");
    if (m.Has("steering_rate")) {
      segment.steering_rate = Number(m.Get("steering_rate"), k + ".steering_rate") * kRadPerDeg;
    }
    segment.trailer_steering_rates.assign(num_steerable, 0.0);
    if (m.Has("trailer_steering_rates")) {
      segment.trailer_steering_rates =
          Numbers(m.Get("trailer_steering_rates"), k + ".trailer_steering_rates", num_steerable,
                  "rates (one per steerable trailer in vehicle.trailers)", true);
    }
    guess.segments.push_back(std::move(segment));
  }
}

void Loader::LoadSimulation(const YAML::Node& node, SimulationSettings* simulation) {
  const Map m = OpenMap(node, "simulation",
                        {"max_speed", "friction", "timestep", "controller", "max_position_error",
                         "max_heading_error_deg", "max_slip", "max_final_position_error",
                         "max_acceleration", "max_steering_rate"});
  SimulationSettings& s = *simulation;
  auto positive = [&](const char* name, double* value) {
    if (m.Has(name)) *value = Positive(m.Get(name), Join("simulation", name));
  };
  positive("max_speed", &s.max_speed);
  positive("friction", &s.friction);
  positive("timestep", &s.timestep);
  positive("max_position_error", &s.max_position_error);
  positive("max_heading_error_deg", &s.max_heading_error_deg);
  positive("max_slip", &s.max_slip);
  positive("max_final_position_error", &s.max_final_position_error);
  positive("max_acceleration", &s.max_acceleration);
  if (m.Has("max_steering_rate")) {
    s.max_steering_rate =
        Positive(m.Get("max_steering_rate"), "simulation.max_steering_rate") * kRadPerDeg;
  }
  if (m.Has("controller")) {
    const std::string name = String(m.Get("controller"), "simulation.controller");
    if (!ParseController(name, &s.controller)) {
      Fail(m.Get("controller"), "simulation.controller",
           "expected tracking or open-loop, got \"" + name + "\"");
    }
  }
}

void Loader::LoadEnvironment(const YAML::Node& node, EnvironmentSettings* environment) {
  const Map m = OpenMap(node, "environment", {"mesh", "scale", "up"});
  const YAML::Node mesh = Required(m, "mesh");
  const std::string file = String(mesh, "environment.mesh");
  if (file.empty()) Fail(mesh, "environment.mesh", "expected a file name");
  environment->mesh = ResolvePath(file);
  if (!fs::is_regular_file(environment->mesh)) {
    Fail(mesh, "environment.mesh", "no such file: " + environment->mesh);
  }
  mesh_nodes_["environment.mesh"] = mesh;
  if (m.Has("scale")) environment->scale = Positive(m.Get("scale"), "environment.scale");
  if (m.Has("up")) {
    environment->up = String(m.Get("up"), "environment.up");
    const std::string& up = environment->up;
    if (up != "x" && up != "y" && up != "z" && up != "-x" && up != "-y" && up != "-z") {
      Fail(m.Get("up"), "environment.up",
           "expected x, y, z, -x, -y or -z, got " + Describe(m.Get("up")));
    }
  }
}

Distribution Loader::LoadDistribution(const YAML::Node& node, const std::string& key, double scale,
                                      double min, bool min_inclusive) {
  const auto in_range = [&](double v) { return min_inclusive ? v >= min : v > min; };
  const std::string range =
      std::isinf(min) ? "" : std::string(min_inclusive ? " >= " : " > ") + FormatNumber(min);
  Distribution dist;
  if (node.IsScalar()) {
    dist.a = Number(node, key);
    if (!in_range(dist.a)) Fail(node, key, "expected a number" + range + ", got " + Describe(node));
    dist.a *= scale;
    return dist;
  }
  if (!node.IsMap() || node.size() != 1) {
    Fail(node, key,
         "expected a number, {uniform: [lo, hi]} or {normal: [mean, sd]}, got " + Describe(node));
  }
  const Map m = OpenMap(node, key, {"uniform", "normal"});
  if (m.Has("uniform")) {
    const std::string k = Join(key, "uniform");
    const std::vector<double> v = Numbers(m.Get("uniform"), k, 2, "numbers [lo, hi]", false);
    if (!in_range(v[0]) || !in_range(v[1])) {
      Fail(m.Get("uniform"), k, "expected bounds" + range + ", got " + Describe(m.Get("uniform")));
    }
    if (v[1] < v[0]) {
      Fail(m.Get("uniform"), k,
           "expected lo <= hi, got [" + FormatNumber(v[0]) + ", " + FormatNumber(v[1]) + "]");
    }
    dist.kind = Distribution::Kind::kUniform;
    dist.a = v[0] * scale;
    dist.b = v[1] * scale;
  } else {
    const std::string k = Join(key, "normal");
    const std::vector<double> v = Numbers(m.Get("normal"), k, 2, "numbers [mean, sd]", false);
    if (!in_range(v[0])) Fail(m.Get("normal"), k, "expected a mean" + range);
    if (v[1] < 0) {
      Fail(m.Get("normal"), k, "expected a standard deviation >= 0, got " + FormatNumber(v[1]));
    }
    dist.kind = Distribution::Kind::kNormal;
    dist.a = v[0] * scale;
    dist.b = v[1] * scale;
  }
  return dist;
}

std::vector<Distribution> Loader::LoadDistributions(const YAML::Node& node, const std::string& key,
                                                    size_t count, const std::string& what,
                                                    double min, bool min_inclusive) {
  if (!node.IsSequence()) {
    return std::vector<Distribution>(count, LoadDistribution(node, key, 1, min, min_inclusive));
  }
  const std::vector<YAML::Node> items = List(node, key);
  if (items.size() != count) {
    Fail(node, key,
         "expected one distribution for all or " + std::to_string(count) + " (" + what +
             "), got a list of " + std::to_string(items.size()));
  }
  std::vector<Distribution> dists;
  for (size_t i = 0; i < items.size(); ++i) {
    dists.push_back(LoadDistribution(items[i], Index(key, i), 1, min, min_inclusive));
  }
  return dists;
}

void Loader::LoadValidation(const YAML::Node& node, const VehicleGeometry& vehicle,
                            ValidationSettings* validation) {
  const Map m = OpenMap(node, "validation", {"samples", "seed", "min_success", "perturbations"});
  ValidationSettings& v = *validation;
  if (m.Has("samples")) v.samples = Integer(m.Get("samples"), "validation.samples", 1);
  if (m.Has("seed")) v.seed = static_cast<uint64_t>(Integer(m.Get("seed"), "validation.seed", 0));
  if (m.Has("min_success")) {
    v.min_success = Number(m.Get("min_success"), "validation.min_success");
    if (v.min_success < 0 || v.min_success > 1) {
      Fail(m.Get("min_success"), "validation.min_success",
           "expected a probability in [0, 1], got " + Describe(m.Get("min_success")));
    }
  }
  if (!m.Has("perturbations")) return;
  const std::string key = "validation.perturbations";
  const Map p = OpenMap(
      m.Get("perturbations"), key,
      {"friction", "mass_scale", "inertia_scale", "hitch_offset_error", "wheel_radius_error",
       "steering_bias", "steering_gain_error", "actuator_delay", "start_error", "feedback_noise"});
  const double inf = std::numeric_limits<double>::infinity();
  const size_t bodies = 1 + vehicle.trailers.size();
  const auto one = [&](const char* name, double scale, double min, bool inclusive) {
    return LoadDistribution(p.Get(name), Join(key, name), scale, min, inclusive);
  };
  if (p.Has("friction")) v.friction = one("friction", 1, 0, false);
  if (p.Has("mass_scale")) {
    v.mass_scale = LoadDistributions(p.Get("mass_scale"), Join(key, "mass_scale"), bodies,
                                     "one per body, tractor first", 0, false);
  }
  if (p.Has("inertia_scale")) {
    v.inertia_scale = LoadDistributions(p.Get("inertia_scale"), Join(key, "inertia_scale"), bodies,
                                        "one per body, tractor first", 0, false);
  }
  if (p.Has("wheel_radius_error")) {
    v.wheel_radius_error =
        LoadDistributions(p.Get("wheel_radius_error"), Join(key, "wheel_radius_error"), bodies,
                          "one per body, tractor first", -1, false);
  }
  if (p.Has("hitch_offset_error")) {
    if (vehicle.trailers.empty()) {
      Fail(p.Get("hitch_offset_error"), Join(key, "hitch_offset_error"),
           "the vehicle has no trailers");
    }
    v.hitch_offset_error =
        LoadDistributions(p.Get("hitch_offset_error"), Join(key, "hitch_offset_error"),
                          vehicle.trailers.size(), "one per trailer", -inf, false);
  }
  if (p.Has("steering_bias")) v.steering_bias = one("steering_bias", kRadPerDeg, -inf, false);
  if (p.Has("steering_gain_error"))
    v.steering_gain_error = one("steering_gain_error", 1, -1, false);
  if (p.Has("actuator_delay")) v.actuator_delay = one("actuator_delay", 1, 0, true);
  if (p.Has("start_error")) {
    const std::string k = Join(key, "start_error");
    const Map s = OpenMap(p.Get("start_error"), k, {"x", "y", "heading"});
    if (s.Has("x")) v.start_x = LoadDistribution(s.Get("x"), Join(k, "x"), 1, -inf, false);
    if (s.Has("y")) v.start_y = LoadDistribution(s.Get("y"), Join(k, "y"), 1, -inf, false);
    if (s.Has("heading")) {
      v.start_heading =
          LoadDistribution(s.Get("heading"), Join(k, "heading"), kRadPerDeg, -inf, false);
    }
  }
  if (p.Has("feedback_noise")) {
    const std::string k = Join(key, "feedback_noise");
    const Map s = OpenMap(p.Get("feedback_noise"), k, {"position", "heading"});
    if (s.Has("position")) {
      v.feedback_position_noise = NonNegative(s.Get("position"), Join(k, "position"));
    }
    if (s.Has("heading")) {
      v.feedback_heading_noise = NonNegative(s.Get("heading"), Join(k, "heading")) * kRadPerDeg;
    }
  }
}

void Loader::LoadMeshes(Scenario* s) {
#ifdef PATHWARP_HAVE_SIM
  // vehicle meshes: readable and usable (they are only placed in the MuJoCo model)
  for (const auto& [key, node] : mesh_nodes_) {
    if (key == "environment.mesh") continue;
    try {
      ImportMesh(ResolvePath(node.Scalar()));
    } catch (const MeshError& e) {
      Fail(node, key, e.what());
    }
  }
  if (s->environment.mesh.empty()) return;
  try {
    const std::vector<Polygon> footprint = EnvironmentObstacles(*s);
    s->obstacles.insert(s->obstacles.end(), footprint.begin(), footprint.end());
  } catch (const MeshError& e) {
    Fail(mesh_nodes_["environment.mesh"], "environment.mesh", e.what());
  }
#else
  if (!mesh_nodes_.empty()) {
    const auto& [key, node] = *mesh_nodes_.begin();
    throw SimRequiredError(path_, key,
                           "mesh files need the sim library (built with PATHWARP_BUILD_SIM=OFF)",
                           LineOf(node));
  }
  (void)s;
#endif
}

void Loader::CheckGuessPlan(const Scenario& scenario) {
  const std::string key = "planner.initial_guess.from_plan";
  const std::string& file = scenario.planner.initial_guess.from_plan;
  Plan plan;
  try {
    plan = ReadPlanJson(file);
  } catch (const InputError& e) {
    Fail(from_plan_node_, key, e.what());
  }
  GuessFromPlan(plan, scenario, file, key, LineOf(from_plan_node_));
}

void Loader::FailValidation(const std::string& problem) const {
  // split "key: problem" and find the key's line, or that of its closest parent
  const size_t colon = problem.find(": ");
  if (colon == std::string::npos) throw InputError(path_, "", problem);
  const std::string key = problem.substr(0, colon);
  int line = 0;
  for (std::string k = key; !k.empty() && line == 0;) {
    const auto it = lines_.find(k);
    if (it != lines_.end()) line = it->second;
    const size_t cut = k.find_last_of(".[");
    k = cut == std::string::npos ? "" : k.substr(0, cut);
  }
  throw InputError(path_, key, problem.substr(colon + 2), line);
}

Scenario Loader::Load() {
  const std::string text = text_ != nullptr ? *text_ : ReadTextFile(path_);

  // parse
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path_, "", "malformed YAML: " + e.msg, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(path_, "", "empty file; expected a scenario mapping");
  }
  if (!root.IsMap()) {
    throw InputError(path_, "", "expected a mapping at the top level, got " + Describe(root),
                     LineOf(root));
  }
  const Map top =
      OpenMap(root, "",
              {"name", "units", "vehicle", "start", "goal", "limits", "obstacles",
               "collision_points", "planner", "simulation", "environment", "validation"});

  Scenario s;
  s.source_path = path_;

  // name: usable as a folder name
  if (top.Has("name")) {
    s.name = String(top.Get("name"), "name");
    bool usable = !s.name.empty() && s.name != "." && s.name != ".." &&
                  s.name.find_first_of("/\\") == std::string::npos;
    for (char c : s.name) usable = usable && static_cast<unsigned char>(c) >= 0x20;
    if (!usable) {
      Fail(top.Get("name"), "name",
           "expected a name usable as a folder name (no '/'), got " + Describe(top.Get("name")));
    }
  } else {
    s.name = fs::path(path_).stem().string();
  }

  const YAML::Node units = Required(top, "units");
  const std::string unit_name = String(units, "units");
  if (unit_name == "inch") {
    s.units = LengthUnit::kInch;
  } else if (unit_name == "m") {
    s.units = LengthUnit::kMeter;
  } else {
    Fail(units, "units", "expected inch or m, got " + Describe(units));
  }

  LoadVehicle(Required(top, "vehicle"), &s.vehicle);
  s.start = LoadState(Required(top, "start"), "start", s.vehicle);
  s.goal = LoadState(Required(top, "goal"), "goal", s.vehicle);
  if (top.Has("limits")) LoadLimits(top.Get("limits"), &s.limits);
  if (top.Has("obstacles")) LoadObstacles(top.Get("obstacles"), &s.obstacles);
  if (top.Has("collision_points")) {
    s.collision_points = Integer(top.Get("collision_points"), "collision_points", 0);
  }
  if (top.Has("planner")) LoadPlanner(top.Get("planner"), s.vehicle, &s);
  if (top.Has("simulation")) LoadSimulation(top.Get("simulation"), &s.simulation);
  if (top.Has("environment")) LoadEnvironment(top.Get("environment"), &s.environment);
  if (top.Has("validation")) LoadValidation(top.Get("validation"), s.vehicle, &s.validation);
  LoadMeshes(&s);

  // size limits (issue 13; also checked by ValidateScenario), semantic checks,
  // then the plan named as initial guess
  if (std::string limit = CheckScenarioLimits(s); !limit.empty()) FailValidation(limit);
  const std::string problem = ValidateScenario(s);
  if (!problem.empty()) FailValidation(problem);
  if (!s.planner.initial_guess.from_plan.empty()) CheckGuessPlan(s);
  return s;
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  Loader loader(path);
  try {
    return loader.Load();
  } catch (const YAML::Exception& e) {
    // a safety net: yaml-cpp errors not caught above
    throw InputError(path, "", "malformed YAML: " + e.msg, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
}

Scenario LoadScenarioFromText(const std::string& text, const std::string& path) {
  Loader loader(path, &text);
  try {
    return loader.Load();
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", "malformed YAML: " + e.msg, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
}

}  // namespace pathwarp
