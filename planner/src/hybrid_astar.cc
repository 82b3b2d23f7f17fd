#include "pathwarp/planner/hybrid_astar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/reeds_shepp.h"

namespace pathwarp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t Mix(std::uint64_t h, std::int64_t v) {
  // splitmix64 step over the running hash and the next field
  std::uint64_t z =
      h ^ (static_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// the steering limit the search uses: the planner's limit, else the
// vehicle's physical range, else 35 degrees
double SteeringLimit(const Scenario& s) {
  if (s.limits.steering) return *s.limits.steering;
  if (s.vehicle.tractor.max_steering > 0) return s.vehicle.tractor.max_steering;
  return 35.0 * kPi / 180.0;
}

}  // namespace

bool HybridAStarOptions::IsValid(std::string* error) const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(cell_per_width))
    return Invalid(
        error, "cell_per_width: expected a positive number, got " + FormatNumber(cell_per_width));
  if (heading_bins < 4)
    return Invalid(error, "heading_bins: expected at least 4, got " + std::to_string(heading_bins));
  if (steering_values < 3 || steering_values % 2 == 0)
    return Invalid(error, "steering_values: expected an odd number >= 3, got " +
                              std::to_string(steering_values));
  if (trailer_steering_values < 1 || trailer_steering_values % 2 == 0) {
    return Invalid(error, "trailer_steering_values: expected an odd number >= 1, got " +
                              std::to_string(trailer_steering_values));
  }
  if (!positive(step_per_width))
    return Invalid(
        error, "step_per_width: expected a positive number, got " + FormatNumber(step_per_width));
  if (substeps < 1)
    return Invalid(error, "substeps: expected at least 1, got " + std::to_string(substeps));
  if (!(reverse_cost >= 1))
    return Invalid(error, "reverse_cost: expected at least 1, got " + FormatNumber(reverse_cost));
  if (!(switch_per_width >= 0))
    return Invalid(error, "switch_per_width: expected >= 0, got " + FormatNumber(switch_per_width));
  if (!(steering_change_per_width >= 0)) {
    return Invalid(error, "steering_change_per_width: expected >= 0, got " +
                              FormatNumber(steering_change_per_width));
  }
  if (!(steering_cost >= 0))
    return Invalid(error, "steering_cost: expected >= 0, got " + FormatNumber(steering_cost));
  if (!(heuristic_weight >= 1))
    return Invalid(error,
                   "heuristic_weight: expected at least 1, got " + FormatNumber(heuristic_weight));
  if (!(clearance_per_width >= 0))
    return Invalid(error,
                   "clearance_per_width: expected >= 0, got " + FormatNumber(clearance_per_width));
  if (!(limit_backoff >= 0))
    return Invalid(error, "limit_backoff: expected >= 0, got " + FormatNumber(limit_backoff));
  if (!positive(goal_position_per_width)) {
    return Invalid(error, "goal_position_per_width: expected a positive number, got " +
                              FormatNumber(goal_position_per_width));
  }
  if (!positive(goal_angle_tolerance)) {
    return Invalid(error, "goal_angle_tolerance: expected a positive number, got " +
                              FormatNumber(goal_angle_tolerance));
  }
  if (expansion_interval < 0) {
    return Invalid(error,
                   "expansion_interval: expected >= 0, got " + std::to_string(expansion_interval));
  }
  if (max_expansions < 1) {
    return Invalid(error,
                   "max_expansions: expected at least 1, got " + std::to_string(max_expansions));
  }
  if (!positive(time_limit_s))
    return Invalid(error,
                   "time_limit_s: expected a positive number, got " + FormatNumber(time_limit_s));
  return true;
}

HybridAStar::HybridAStar(const Scenario& scenario, const TractorTrailerModel& model,
                         HybridAStarOptions options)
    : scenario_(&scenario), model_(&model), options_(std::move(options)) {
  if (std::string e; !options_.IsValid(&e)) throw std::invalid_argument("HybridAStarOptions: " + e);
  if (model.num_steerable() > 4)
    throw std::invalid_argument("HybridAStar: at most 4 steerable trailers");
  n_ = model.num_states();
  const Scenario& s = scenario;
  if (s.start.size() != n_ || s.goal.size() != n_) {
    throw std::invalid_argument("HybridAStar: start and goal must have " + std::to_string(n_) +
                                " components (the model's state)");
  }
  // lengths per tractor width, and the limits backed off
  width_ = s.vehicle.tractor.width;
  cell_ = options_.cell_per_width * width_;
  step_ = options_.step_per_width * width_;
  clearance_ = options_.clearance_per_width * width_;
  goal_position_tol_ = options_.goal_position_per_width * width_;
  steering_max_ = std::max(SteeringLimit(s) - options_.limit_backoff, 0.5 * SteeringLimit(s));
  radius_ = model.wheelbase() / std::tan(steering_max_);
  jackknife_max_ = s.limits.jackknife ? *s.limits.jackknife - options_.limit_backoff : 0;
  trailer_steering_max_ = s.limits.trailer_steering
                              ? *s.limits.trailer_steering - options_.limit_backoff
                              : 30.0 * kPi / 180.0;
  MakePrimitives();
  MakeBodies();
  MakeGrid();
  AllocateBuffers();
}

// primitives: both directions x steering values x trailer wheel angles
void HybridAStar::MakePrimitives() {
  const int half = options_.steering_values / 2;
  const int thalf = options_.trailer_steering_values / 2;
  const int ns = model_->num_steerable();
  int combos = 1;
  for (int k = 0; k < ns; ++k) combos *= options_.trailer_steering_values;
  for (int dir : {1, -1}) {
    for (int i = -half; i <= half; ++i) {
      for (int c = 0; c < combos; ++c) {
        Primitive p{dir, steering_max_ * i / half, {}, i + half};
        int rest = c;
        for (int k = 0; k < ns; ++k) {
          const int v = rest % options_.trailer_steering_values - thalf;
          rest /= options_.trailer_steering_values;
          p.trailer_steering[k] = thalf > 0 ? 0.6 * trailer_steering_max_ * v / thalf : 0.0;
        }
        primitives_.push_back(p);
      }
    }
  }
}

// bodies, inflated by the clearance
void HybridAStar::MakeBodies() {
  for (const BodyRectangle& r : BodyRectangles(scenario_->vehicle)) {
    Body b;
    b.rear = r.rear - clearance_;
    b.front = r.front + clearance_;
    b.half_width = r.half_width + clearance_;
    b.centre = 0.5 * (b.rear + b.front);
    b.radius = std::hypot(0.5 * (b.front - b.rear), b.half_width);
    bodies_.push_back(b);
  }
}

// the search region (start, goal and obstacles, padded by the vehicle's
// length), the obstacles' convex parts, the grid and its heuristic
void HybridAStar::MakeGrid() {
  const Scenario& s = *scenario_;
  const TractorTrailerModel& model = *model_;
  Eigen::AlignedBox2d region;
  region.extend(s.start.head<2>());
  region.extend(s.goal.head<2>());
  const bool collide = s.collision_points > 0;
  if (collide) {
    for (const Polygon& o : s.obstacles) {
      for (const Eigen::Vector2d& v : o) region.extend(v);
      for (Polygon& part : ConvexDecomposition(o)) {
        part_boxes_.push_back(BoundingBox(part));
        parts_.push_back(std::move(part));
      }
    }
  }
  double total_length = s.vehicle.tractor.length;
  for (const TrailerGeometry& t : s.vehicle.trailers)
    total_length += t.body_length + std::abs(t.hitch_offset);
  const double pad = 1.5 * total_length + 4 * radius_;
  region.min().array() -= pad;
  region.max().array() += pad;
  ObstacleGridOptions go;
  go.resolution = std::max(width_ / 4, std::sqrt(region.volume() / 2.5e5));
  // grid corners at multiples of the resolution (symmetric about the origin)
  region.min() = (region.min().array() / go.resolution).floor() * go.resolution;
  region.max() = (region.max().array() / go.resolution).ceil() * go.resolution;
  grid_ = ObstacleGrid(collide ? s.obstacles : std::vector<Polygon>{}, region, go);
  // heuristic around the obstacles: the tractor's axle midpoint stays half a
  // width from every obstacle (less the grid's own error)
  grid_.ComputeGoalDistance(s.goal.head<2>(),
                            std::max(0.0, 0.5 * s.vehicle.tractor.width - 1.5 * go.resolution));

  if (model.num_trailers() > 0) {
    Eigen::Vector2d p;
    double heading;
    model.BodyPose(s.goal, model.num_bodies() - 1, &p, &heading);
    last_goal_ = {p.x(), p.y(), heading};
  }
}

// the node pool, the table, the heap and the scratch, for the node budget
void HybridAStar::AllocateBuffers() {
  const int cap = options_.max_expansions * 2 + 16;
  capacity_ = cap;
  node_state_.Allocate(static_cast<size_t>(cap) * n_);
  node_g_.Allocate(cap);
  node_parent_.Allocate(cap);
  node_primitive_.Allocate(cap);
  node_closed_.Allocate(cap);
  node_key_.Allocate(cap);
  std::uint64_t tsize = 1;
  while (tsize < static_cast<std::uint64_t>(cap) * 2) tsize <<= 1;
  table_key_.Allocate(tsize);
  table_node_.Allocate(tsize);
  table_mask_ = tsize - 1;
  heap_.reserve(static_cast<size_t>(cap) * 4);
  for (Eigen::VectorXd* v : {&x_, &xs_, &k1_, &k2_, &k3_, &k4_, &child_}) v->setZero(n_);
  u_.setZero(model_->num_inputs());
  rect_.assign(4, Eigen::Vector2d::Zero());
  expansion_.reserve(16);
}

template <class T>
void HybridAStar::ZeroArray<T>::Allocate(size_t n) {
  T* p = static_cast<T*>(std::calloc(std::max<size_t>(n, 1), sizeof(T)));
  if (!p) throw std::bad_alloc();
  data_.reset(p);
  size_ = n;
}

bool HybridAStar::StateValid(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const TractorTrailerModel& m = *model_;
  if (jackknife_max_ > 0) {
    for (int k = 1; k <= m.num_trailers(); ++k) {
      if (std::abs(WrapAngle(x[m.heading_index(k - 1)] - x[m.heading_index(k)])) > jackknife_max_)
        return false;
    }
  }
  TractorTrailerModel::BodyFrames frames;
  m.Frames(x, &frames);
  for (int b = 0; b < m.num_bodies(); ++b) {
    Eigen::Vector2d p;
    m.BodyPose(frames, x, b, &p, nullptr);
    const Body& body = bodies_[b];
    const Eigen::Vector2d e = frames.e[b], nrm(-e.y(), e.x());
    const Eigen::Vector2d c = p + body.centre * e;
    const double clear = grid_.ClearanceLowerBound(c);
    if (clear == -kInf) return false;  // outside the search region
    if (clear > body.radius || parts_.empty()) continue;
    // exact: the inflated rectangle against every nearby convex part
    rect_[0] = p + body.rear * e - body.half_width * nrm;
    rect_[1] = p + body.front * e - body.half_width * nrm;
    rect_[2] = p + body.front * e + body.half_width * nrm;
    rect_[3] = p + body.rear * e + body.half_width * nrm;
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector2d& q : rect_) box.extend(q);
    for (size_t i = 0; i < parts_.size(); ++i) {
      if (!box.intersects(part_boxes_[i])) continue;
      if (PenetrationDepth(rect_, parts_[i]) > 0) return false;
    }
  }
  return true;
}

bool HybridAStar::Drive(const Eigen::VectorXd& x, const Primitive& p, double length,
                        Eigen::VectorXd& out) const {
  const TractorTrailerModel& m = *model_;
  out = x;
  out[TractorTrailerModel::kSteering] = p.steering;
  for (int k = 1, s = 0; k <= m.num_trailers(); ++k) {
    if (m.trailer_steering_index(k) >= 0)
      out[m.trailer_steering_index(k)] = p.trailer_steering[s++];
  }
  // rear-axle speed 1: time is arc length
  u_.setZero();
  u_[0] = p.direction / std::cos(p.steering);
  const int steps =
      std::max(options_.substeps, static_cast<int>(std::ceil(length / step_ * options_.substeps)));
  const double h = length / steps;
  for (int i = 0; i < steps; ++i) {
    m.Evaluate(out, u_, k1_, nullptr, nullptr);
    xs_ = out + 0.5 * h * k1_;
    m.Evaluate(xs_, u_, k2_, nullptr, nullptr);
    xs_ = out + 0.5 * h * k2_;
    m.Evaluate(xs_, u_, k3_, nullptr, nullptr);
    xs_ = out + h * k3_;
    m.Evaluate(xs_, u_, k4_, nullptr, nullptr);
    out += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    if (!StateValid(out)) return false;
  }
  return true;
}

double HybridAStar::Heuristic(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Eigen::VectorXd& g = scenario_->goal;
  const Pose2 from{x[0], x[1], x[TractorTrailerModel::kHeading]};
  const Pose2 to{g[0], g[1], g[TractorTrailerModel::kHeading]};
  double rs = ReedsSheppDistance(from, to, radius_);
  // with trailers, the last trailer's axle must reach its goal pose too: its
  // Reeds-Shepp length (at the tractor's radius: a guide, not a bound)
  if (model_->num_trailers() > 0) {
    const int last = model_->num_bodies() - 1;
    Eigen::Vector2d p;
    double heading;
    model_->BodyPose(x, last, &p, &heading);
    rs = std::max(rs, ReedsSheppDistance({p.x(), p.y(), heading}, last_goal_, radius_));
  }
  const double grid = grid_.GoalDistance(x.head<2>());
  return options_.heuristic_weight * std::max(rs, grid);
}

bool HybridAStar::AtGoal(const Eigen::Ref<const Eigen::VectorXd>& x, double* error) const {
  const TractorTrailerModel& m = *model_;
  const Eigen::VectorXd& g = scenario_->goal;
  const double dp = (x.head<2>() - g.head<2>()).norm();
  double da = 0;
  for (int b = 0; b < m.num_bodies(); ++b)
    da = std::max(da, std::abs(WrapAngle(x[m.heading_index(b)] - g[m.heading_index(b)])));
  for (int k = 1; k <= m.num_trailers(); ++k) {
    const int i = m.trailer_steering_index(k);
    if (i >= 0) da = std::max(da, std::abs(x[i] - g[i]));
  }
  if (error) *error = std::max(dp, da);
  return dp <= goal_position_tol_ && da <= options_.goal_angle_tolerance;
}

std::uint64_t HybridAStar::Key(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // cells and angle bins centred on the origin (round, not floor): a
  // problem mirrored in y, or given in other units, gets the same lattice
  const TractorTrailerModel& m = *model_;
  const int bins = options_.heading_bins;
  const double bin = kTwoPi / bins;
  auto angle_bin = [&](double a) {
    const long b = std::lround(WrapAngle(a) / bin) % bins;
    return static_cast<std::int64_t>(b < 0 ? b + bins : b);
  };
  std::uint64_t h = Mix(0, std::llround(x[0] / cell_));
  h = Mix(h, std::llround(x[1] / cell_));
  h = Mix(h, angle_bin(x[m.heading_index(0)]));
  for (int k = 1; k <= m.num_trailers(); ++k) {
    h = Mix(h, angle_bin(x[m.heading_index(k - 1)] - x[m.heading_index(k)]));
    if (m.trailer_steering_index(k) >= 0)
      h = Mix(h, std::lround(x[m.trailer_steering_index(k)] * 1000));
  }
  return h;
}

bool HybridAStar::AnalyticExpansion(int node) {
  const Eigen::VectorXd& g = scenario_->goal;
  Eigen::Map<const Eigen::VectorXd> x(&node_state_[static_cast<size_t>(node) * n_], n_);
  const Pose2 from{x[0], x[1], x[TractorTrailerModel::kHeading]};
  const Pose2 to{g[0], g[1], g[TractorTrailerModel::kHeading]};
  const ReedsSheppPath path = ShortestReedsSheppPath(from, to, radius_);
  expansion_.clear();
  x_ = x;
  for (int i = 0; i < path.num_segments; ++i) {
    const RsSegment& seg = path.segments[i];
    if (std::abs(seg.length) < 1e-9) continue;
    Primitive p{seg.length > 0 ? 1 : -1,
                seg.type == RsSegmentType::kLeft    ? steering_max_
                : seg.type == RsSegmentType::kRight ? -steering_max_
                                                    : 0.0,
                {},
                -1};
    if (!Drive(x_, p, std::abs(seg.length), child_)) return false;
    x_ = child_;
    expansion_.push_back({p, std::abs(seg.length)});
  }
  return AtGoal(x_, nullptr);
}

Eigen::Map<Eigen::VectorXd> HybridAStar::NodeState(int i) {
  return Eigen::Map<Eigen::VectorXd>(&node_state_[static_cast<size_t>(i) * n_], n_);
}

std::uint64_t HybridAStar::FindSlot(std::uint64_t key) const {
  std::uint64_t i = key & table_mask_;
  while (table_node_[i] != 0 && table_key_[i] != key) i = (i + 1) & table_mask_;
  return i;
}

// costs on a grid of 1e-9 tractor widths, equal costs to the node made
// first: the order of expansion does not depend on the unit's rounding
double HybridAStar::Quantize(double c) const {
  const double quantum = 1e-9 * width_;
  return std::round(c / quantum) * quantum;
}

void HybridAStar::Push(double f, int node) {
  heap_.push_back({-Quantize(f), -node});
  std::push_heap(heap_.begin(), heap_.end());
}

void HybridAStar::ResetSearch() {
  // empty the table: only the slots of the last search's nodes are in use
  for (int i = 0; i < last_count_; ++i) {
    std::uint64_t slot = node_key_[i] & table_mask_;
    while (table_node_[slot] != i + 1) slot = (slot + 1) & table_mask_;
    table_node_[slot] = 0;
  }
  last_count_ = 0;
  heap_.clear();
  expansion_.clear();
}

void HybridAStar::AddStartNode() {
  const Eigen::VectorXd& start = scenario_->start;
  NodeState(0) = start;
  node_g_[0] = 0;
  node_parent_[0] = -1;
  node_primitive_[0] = -1;
  node_closed_[0] = 0;
  node_key_[0] = Key(start);
  const std::uint64_t slot = FindSlot(node_key_[0]);
  table_key_[slot] = node_key_[0];
  table_node_[slot] = 1;
  last_count_ = 1;
  Push(Heuristic(start), 0);
}

bool HybridAStar::ExpandNode(int node, HybridAStarResult* result) {
  const double switch_cost = options_.switch_per_width * width_;
  const double change_cost = options_.steering_change_per_width * width_;
  x_ = NodeState(node);
  const int parent_prim = node_primitive_[node];
  for (size_t pi = 0; pi < primitives_.size(); ++pi) {
    const Primitive& p = primitives_[pi];
    if (!Drive(x_, p, step_, child_)) continue;
    double g = node_g_[node] + step_ * (p.direction > 0 ? 1.0 : options_.reverse_cost) +
               options_.steering_cost * step_ * std::abs(p.steering) / steering_max_;
    if (parent_prim >= 0) {
      const Primitive& q = primitives_[parent_prim];
      if (q.direction != p.direction) g += switch_cost;
      if (q.steering_index != p.steering_index) g += change_cost;
    }
    g = Quantize(g);
    const std::uint64_t key = Key(child_);
    const std::uint64_t slot = FindSlot(key);
    int target = table_node_[slot] - 1;
    if (target >= 0) {
      if (node_closed_[target] || g >= node_g_[target]) continue;
    } else {
      if (last_count_ >= capacity_ || heap_.size() + 1 >= heap_.capacity()) return false;
      target = last_count_++;
      table_key_[slot] = key;
      table_node_[slot] = target + 1;
      node_key_[target] = key;
      node_closed_[target] = 0;
    }
    NodeState(target) = child_;
    node_g_[target] = g;
    node_parent_[target] = node;
    node_primitive_[target] = static_cast<int>(pi);
    ++result->generated;
    Push(g + Heuristic(child_), target);
  }
  return true;
}

void HybridAStar::TracePath(int goal_node, HybridAStarResult* result) {
  // primitives from the start to goal_node, then the expansion
  std::vector<int> chain;
  for (int i = goal_node; i >= 0; i = node_parent_[i]) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  std::vector<std::pair<Primitive, double>> pieces;
  for (size_t c = 1; c < chain.size(); ++c)
    pieces.push_back({primitives_[node_primitive_[chain[c]]], step_});
  for (const auto& e : expansion_) pieces.push_back(e);
  result->states.resize(n_, static_cast<int>(chain.size()) + (expansion_.empty() ? 0 : 1));
  for (size_t c = 0; c < chain.size(); ++c) result->states.col(c) = NodeState(chain[c]);
  if (!expansion_.empty()) result->states.col(result->states.cols() - 1) = x_;
  // consecutive equal pieces merged into segments
  for (const auto& [p, len] : pieces) {
    if (!result->segments.empty()) {
      SearchSegment& last = result->segments.back();
      if (last.direction == p.direction && last.steering == p.steering &&
          last.trailer_steering == p.trailer_steering) {
        last.length += len;
        continue;
      }
      if (last.direction != p.direction) ++result->cusps;
    }
    result->segments.push_back({p.direction, p.steering, p.trailer_steering, len});
  }
  for (const SearchSegment& seg : result->segments) result->length += seg.length;
  AtGoal(result->states.col(result->states.cols() - 1), &result->end_error);
  result->found = true;
}

HybridAStarResult HybridAStar::Search() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  HybridAStarResult result;
  const Scenario& s = *scenario_;
  auto finish = [&](const std::string& message) {
    result.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    result.message = message;
    return result;
  };
  ResetSearch();

  // the start: clear of the obstacles and joined to the goal
  if (!StateValid(s.start)) {
    return finish("the start collides with an obstacle (with a clearance of " +
                  FormatNumber(clearance_) + ") or exceeds a limit");
  }
  if (grid_.GoalDistance(s.start.head<2>()) == kInf) {
    return finish(
        "no corridor as wide as the tractor joins the start to the goal around the "
        "obstacles (2-D grid of " +
        std::to_string(grid_.corners()) + " corners)");
  }
  AddStartNode();

  // best first, until the goal, the node budget or the time limit
  int goal_node = -1;
  bool budget = false, timeout = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end());
    const int node = -heap_.back().second;
    heap_.pop_back();
    if (node_closed_[node]) continue;
    node_closed_[node] = 1;
    ++result.expansions;
    if ((result.expansions & 63) == 0 &&
        std::chrono::duration<double>(Clock::now() - t0).count() > options_.time_limit_s) {
      timeout = true;
      break;
    }
    if (AtGoal(NodeState(node), nullptr)) {
      goal_node = node;
      break;
    }
    if (options_.expansion_interval > 0 && result.expansions % options_.expansion_interval == 1 &&
        AnalyticExpansion(node)) {
      goal_node = node;
      break;
    }
    expansion_.clear();
    if (result.expansions >= options_.max_expansions || !ExpandNode(node, &result)) {
      budget = true;
      break;
    }
  }

  if (goal_node < 0) {
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::string why =
        timeout  ? "the time limit of " + FormatNumber(options_.time_limit_s) + " s ran out"
        : budget ? "the node budget of " + std::to_string(options_.max_expansions) +
                       " expansions ran out"
                 : "every reachable lattice cell was explored without reaching the goal";
    return finish("searched " + std::to_string(result.expansions) + " states in " +
                  FormatNumber(std::round(ms)) + " ms: " + why);
  }
  TracePath(goal_node, &result);
  return finish("found " + std::to_string(result.segments.size()) + " segments, " +
                std::to_string(result.cusps) + " cusps, length " + FormatNumber(result.length) +
                " after " + std::to_string(result.expansions) + " expansions");
}

}  // namespace pathwarp
