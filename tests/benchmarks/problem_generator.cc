#include "problem_generator.h"

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp::bench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double Deg(double d) { return d * kPi / 180; }
// start and goal keep this many planner clearance margins (0.5 in per 22 in
// of tractor width, plan_scenario.cc) from every obstacle
constexpr double kClearanceMargins = 2.0;
constexpr double kMarginPerWidth = 0.5 / 22.0;
constexpr int kMaxAttempts = 10000;

// Uniform numbers from raw mt19937_64 output (the same on every library).
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  // in [0, 1): the top 53 bits
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  bool Coin() { return (engine_() >> 63) != 0; }
  double Sign() { return Coin() ? 1.0 : -1.0; }

 private:
  std::mt19937_64 engine_;
};

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

Polygon Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// --- vehicles (the shipped scenarios' geometry) ---

TractorGeometry PaperTractor() {
  TractorGeometry t;
  t.wheelbase = 26.5;
  t.length = 48;
  t.width = 22;
  t.rear_overhang = 11;
  t.wheel_radius = 4;
  t.track = 18;
  t.max_steering = Deg(30);
  return t;
}

TrailerGeometry PaperTrailer() {
  TrailerGeometry g;
  g.hitch_offset = 12.25;
  g.length = 39;
  g.width = 22;
  g.rear_overhang = 8;
  g.body_length = 47;
  g.wheel_radius = 4;
  g.track = 18;
  return g;
}

// the paper's tractor-trailer (tt-dock-collision): inches, steering 30,
// jackknife 60 deg, 20 harmonics
Scenario TractorTrailerBase() {
  Scenario s;
  s.units = LengthUnit::kInch;
  s.vehicle.tractor = PaperTractor();
  s.vehicle.trailers = {PaperTrailer()};
  s.limits.steering = Deg(30);
  s.limits.jackknife = Deg(60);
  s.collision_points = 28;
  s.planner.harmonics = 20;
  s.planner.path_points = 101;
  s.simulation.max_speed = 0.5;
  return s;
}

// the steerable trailer (stt-dock-collision): all limits 30 deg, 15 harmonics
Scenario SteerableTrailerBase() {
  Scenario s = TractorTrailerBase();
  s.vehicle.trailers[0].steerable = true;
  s.vehicle.trailers[0].max_steering = Deg(30);
  s.limits.jackknife = Deg(30);
  s.limits.trailer_steering = Deg(30);
  s.planner.harmonics = 15;
  return s;
}

// the car of car-parallel-park (metres), with a 35 deg steering limit
Scenario CarBase() {
  Scenario s;
  s.units = LengthUnit::kMeter;
  TractorGeometry& t = s.vehicle.tractor;
  t.wheelbase = 2.7;
  t.length = 4.5;
  t.width = 1.8;
  t.rear_overhang = 0.9;
  t.wheel_radius = 0.32;
  t.track = 1.55;
  s.limits.steering = Deg(35);
  s.collision_points = 28;
  s.planner.harmonics = 10;
  s.planner.path_points = 101;
  s.simulation.max_speed = 1.0;
  return s;
}

// the two-trailer truck of tt2-turn, with steering 30 and jackknife 60 deg
Scenario TwoTrailerBase() {
  Scenario s = TractorTrailerBase();
  TrailerGeometry second;
  second.hitch_offset = -4;
  second.length = 30;
  second.width = 22;
  second.rear_overhang = 6;
  second.body_length = 40;
  second.wheel_radius = 4;
  second.track = 18;
  s.vehicle.trailers.push_back(second);
  return s;
}

// A full state: rear axle (x, y), tractor heading, the trailers' headings
// (absolute), steering and trailer wheel angles zero.
Eigen::VectorXd State(const Scenario& s, double x, double y, double heading,
                      const std::vector<double>& trailer_headings) {
  const TractorTrailerModel model(s.vehicle);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_states());
  q[0] = x;
  q[1] = y;
  q[model.heading_index(0)] = heading;
  for (int k = 0; k < model.num_trailers(); ++k)
    q[model.heading_index(k + 1)] = trailer_headings[k];
  return q;
}

// A chain with every body on `heading`.
Eigen::VectorXd Straight(const Scenario& s, double x, double y, double heading) {
  return State(s, x, y, heading, std::vector<double>(s.vehicle.trailers.size(), heading));
}

// A chain whose hitch angles are drawn within +-max_hitch.
Eigen::VectorXd Bent(const Scenario& s, Random& rng, double x, double y, double heading,
                     double max_hitch) {
  std::vector<double> headings;
  double h = heading;
  for (size_t k = 0; k < s.vehicle.trailers.size(); ++k) {
    h += rng.Uniform(-max_hitch, max_hitch);
    headings.push_back(h);
  }
  return State(s, x, y, heading, headings);
}

// True when q is feasible (limits, no overlap) with the vehicle grown by the
// clearance on every side.
bool Clear(const Scenario& s, const Eigen::VectorXd& q) {
  const TractorTrailerModel model(s.vehicle);
  if (CheckState(s, model, q).max_violation > 0) return false;
  if (s.obstacles.empty()) return true;
  const double c = kClearanceMargins * kMarginPerWidth * s.vehicle.tractor.width;
  Scenario grown = s;
  TractorGeometry& t = grown.vehicle.tractor;
  t.length += 2 * c;
  t.width += 2 * c;
  t.rear_overhang += c;
  for (TrailerGeometry& tr : grown.vehicle.trailers) {
    tr.width += 2 * c;
    tr.rear_overhang += c;
    tr.body_length += 2 * c;
  }
  return CheckState(grown, TractorTrailerModel(grown.vehicle), q).max_violation <= 0;
}

// Draws start states from `draw` until one is clear and its rear axle at
// least a tractor length from the goal's (s.goal set).
template <typename Draw>
Eigen::VectorXd ClearStart(const Scenario& s, Draw draw, const std::string& what) {
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Eigen::VectorXd q = draw();
    if ((q.head<2>() - s.goal.head<2>()).norm() >= s.vehicle.tractor.length && Clear(s, q)) {
      return q;
    }
  }
  throw std::runtime_error("problem generator: no clear start for " + what);
}

// --- families ---

// A U-shaped dock (as in tt-dock-collision: front edge at y = -14, a 28 in
// deep bay) with its bay centred at x = 0 and `bay_width` wide; the trailer
// backs in from the yard (y > -14).
void Dock(Random& rng, Scenario* s) {
  const double bay =
      rng.Uniform(s->vehicle.trailers[0].width + 8, s->vehicle.trailers[0].width + 20);
  const double left = -rng.Uniform(180, 260), right = rng.Uniform(180, 260);
  const double front = -14, back = -42, bottom = -60;
  s->obstacles = {{{left, bottom},
                   {right, bottom},
                   {right, front},
                   {bay / 2, front},
                   {bay / 2, back},
                   {-bay / 2, back},
                   {-bay / 2, front},
                   {left, front}}};
  // goal: trailer axle on the bay's centre line, its rear edge 1.5..4 in
  // short of the back wall (the tractor straight ahead of it)
  const TrailerGeometry& tr = s->vehicle.trailers[0];
  const double axle_y = back + tr.rear_overhang + rng.Uniform(1.5, 4);
  const double x = rng.Uniform(-0.15, 0.15) * (bay - tr.width);
  s->goal = Straight(*s, x, axle_y + tr.length + tr.hitch_offset, Deg(90));
  // start: anywhere in the yard in front of the dock, any heading, hitch
  // angle up to 20 deg
  s->start = ClearStart(
      *s,
      [&] {
        return Bent(*s, rng, rng.Uniform(-160, 160), rng.Uniform(front, 110),
                    rng.Uniform(-kPi, kPi), Deg(20));
      },
      s->name);
}

// Cars parked along a kerb (y < 0) in a lane 0.2..2.0 m, with a gap for
// ours; the start is in the street, facing either way.
void ParallelParking(Random& rng, Scenario* s) {
  const TractorGeometry& car = s->vehicle.tractor;
  const double gap = car.length + rng.Uniform(1.5, 3.0);
  s->obstacles = {Rectangle(-30, -1, 30, 0)};  // kerb
  for (double side : {-1.0, 1.0}) {
    double edge = side * gap / 2;  // near edge of the next parked car
    for (int k = 0; k < 3; ++k) {
      const double far = edge + side * car.length;
      if (k == 0 || rng.Unit() < 0.8) {
        s->obstacles.push_back(
            Rectangle(std::min(edge, far), 0.2, std::max(edge, far), 0.2 + car.width));
      }
      edge = far + side * rng.Uniform(0.8, 1.6);
    }
  }
  // goal: parked facing +x, the body in the gap
  const double slack = (gap - car.length) / 2;
  const double centre = rng.Uniform(-0.3, 0.3) * slack;
  s->goal = Straight(*s, centre - (car.length / 2 - car.rear_overhang),
                     0.2 + car.width / 2 + rng.Uniform(0, 0.1), 0);
  const double facing = rng.Coin() ? 0 : kPi;
  s->start = ClearStart(
      *s,
      [&] {
        return Straight(*s, rng.Uniform(-12, 12), rng.Uniform(2.4 + car.width / 2, 6.0),
                        facing + rng.Uniform(-Deg(10), Deg(10)));
      },
      s->name);
}

// Cars parked at right angles to a kerb (y < 0), in bays of one width; ours
// is the bay at x = 0, entered forwards or backwards from the aisle.
void PerpendicularParking(Random& rng, Scenario* s) {
  const TractorGeometry& car = s->vehicle.tractor;
  const double bay = car.width + rng.Uniform(0.8, 1.5);
  const double depth0 = 0.3, depth1 = depth0 + car.length;  // parked cars' y range
  s->obstacles = {Rectangle(-30, -1, 30, 0)};               // kerb
  for (int k = -3; k <= 3; ++k) {
    if (k == 0) continue;
    if (std::abs(k) == 1 || rng.Unit() < 0.8) {
      s->obstacles.push_back(
          Rectangle(k * bay - car.width / 2, depth0, k * bay + car.width / 2, depth1));
    }
  }
  const double x = rng.Uniform(-0.2, 0.2) * (bay - car.width);
  const double in = rng.Uniform(0, 0.3);
  if (rng.Coin()) {  // backed in: rear edge at the kerb end
    s->goal = Straight(*s, x, depth0 + car.rear_overhang + in, Deg(90));
  } else {  // driven in: front edge at the kerb end
    s->goal = Straight(*s, x, depth0 + car.length - car.rear_overhang + in, Deg(-90));
  }
  const double facing = rng.Coin() ? 0 : kPi;
  s->start = ClearStart(
      *s,
      [&] {
        return Straight(*s, rng.Uniform(-10, 10), rng.Uniform(depth1 + 1.5, depth1 + 4.5),
                        facing + rng.Uniform(-Deg(10), Deg(10)));
      },
      s->name);
}

// Open space: from a random pose, a lane change (index % 3 == 0), a U-turn
// (1) or reversing (2), the goal given in the start's frame.
void OpenSpace(Random& rng, int index, Scenario* s) {
  const double x0 = rng.Uniform(-100, 100), y0 = rng.Uniform(-100, 100);
  const double h0 = rng.Uniform(-kPi, kPi);
  s->start = Straight(*s, x0, y0, h0);
  double ahead = 0, left = 0, turn = 0;
  switch (index % 3) {
    case 0:  // lane change
      ahead = rng.Uniform(200, 400);
      left = rng.Sign() * rng.Uniform(30, 90);
      break;
    case 1: {  // U-turn
      const double side = rng.Sign();
      ahead = rng.Uniform(0, 80);
      left = side * rng.Uniform(120, 220);
      turn = side * kPi;
      break;
    }
    default:  // reversing
      ahead = -rng.Uniform(100, 250);
      left = rng.Uniform(-40, 40);
      turn = rng.Uniform(-Deg(30), Deg(30));
      break;
  }
  const double c = std::cos(h0), sn = std::sin(h0);
  s->goal = Straight(*s, x0 + c * ahead - sn * left, y0 + sn * ahead + c * left, h0 + turn);
}

// A wall across the straight line from start (facing +x at the origin) to
// a goal straight ahead; the wall is off-centre, so one way round is shorter.
// Sizes in car metres; for the (smaller) tractor-trailer one metre is 25 in.
void Wall(Random& rng, Scenario* s) {
  const double scale = s->units == LengthUnit::kMeter ? 1.0 : 25.0;
  const double distance = rng.Uniform(16, 24) * scale;
  const double lateral = rng.Uniform(-2, 2) * scale;
  const double half = rng.Uniform(4, 7) * scale;
  const double offset = rng.Uniform(-2, 2) * scale;
  const double thickness = 0.3 * scale;
  const double x = distance / 2, y = lateral / 2 + offset;
  s->obstacles = {Rectangle(x - thickness / 2, y - half, x + thickness / 2, y + half)};
  s->start = Straight(*s, 0, 0, 0);
  s->goal = Straight(*s, distance, lateral, rng.Uniform(-Deg(20), Deg(20)));
}

}  // namespace

const std::vector<std::string>& ProblemFamilies() {
  static const std::vector<std::string> families = {"tt-dock",           "stt-dock", "car-parallel",
                                                    "car-perpendicular", "tt2-open", "wall"};
  return families;
}

GeneratedProblem GenerateProblem(uint64_t seed, const std::string& family, int index) {
  Random rng(SplitMix64(SplitMix64(seed ^ Fnv1a(family)) + static_cast<uint64_t>(index)));
  GeneratedProblem p;
  p.family = family;
  p.index = index;
  Scenario& s = p.scenario;
  if (family == "tt-dock") {
    s = TractorTrailerBase();
  } else if (family == "stt-dock") {
    s = SteerableTrailerBase();
  } else if (family == "car-parallel" || family == "car-perpendicular") {
    s = CarBase();
  } else if (family == "tt2-open") {
    s = TwoTrailerBase();
  } else if (family == "wall") {
    s = index % 2 == 0 ? CarBase() : TractorTrailerBase();
  } else {
    throw std::invalid_argument("problem generator: unknown family \"" + family + "\"");
  }
  char name[64];
  std::snprintf(name, sizeof(name), "%s-%03d", family.c_str(), index);
  s.name = name;
  s.planner.max_iterations = 100;
  s.planner.tolerance = 0.01;
  s.planner.initial_guess = {};  // the planner's default

  if (family == "tt-dock" || family == "stt-dock") {
    Dock(rng, &s);
  } else if (family == "car-parallel") {
    ParallelParking(rng, &s);
  } else if (family == "car-perpendicular") {
    PerpendicularParking(rng, &s);
  } else if (family == "tt2-open") {
    OpenSpace(rng, index, &s);
  } else {
    Wall(rng, &s);
  }
  if (!Clear(s, s.start) || !Clear(s, s.goal)) {
    throw std::runtime_error("problem generator: " + s.name + ": start or goal not clear");
  }
  return p;
}

std::vector<GeneratedProblem> GenerateProblems(uint64_t seed, int per_family) {
  std::vector<GeneratedProblem> problems;
  for (const std::string& family : ProblemFamilies()) {
    for (int i = 0; i < per_family; ++i) problems.push_back(GenerateProblem(seed, family, i));
  }
  return problems;
}

}  // namespace pathwarp::bench
