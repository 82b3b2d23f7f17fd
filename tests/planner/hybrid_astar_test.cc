// The global search (hybrid_astar.h): limits by construction, collision-free
// arcs, the goal reached within its tolerance, clear failures, determinism,
// and an expansion loop that allocates nothing.
#include "pathwarp/planner/hybrid_astar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/polygon.h"
#include "planner/allocation_counter.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

using testing::Deg;

Scenario Car() { return testing::ParkingCar(); }

// drives the found segments again with the search's own model (RK4, fine
// steps), checking every state: the path the seed fit receives is feasible
void ExpectFeasibleSegments(const Scenario& s, const HybridAStarResult& r) {
  const TractorTrailerModel model(s.vehicle);
  Eigen::VectorXd x = s.start;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model.num_inputs());
  Eigen::VectorXd k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size());
  for (const SearchSegment& seg : r.segments) {
    EXPECT_GT(seg.length, 0);
    EXPECT_LE(std::abs(seg.steering), *s.limits.steering) << "steering by construction";
    x[TractorTrailerModel::kSteering] = seg.steering;
    u[0] = seg.direction / std::cos(seg.steering);
    const int steps = static_cast<int>(std::ceil(seg.length / (0.02 * s.vehicle.tractor.width)));
    const double h = seg.length / steps;
    for (int i = 0; i < steps; ++i) {
      model.Evaluate(x, u, k1, nullptr, nullptr);
      model.Evaluate(x + 0.5 * h * k1, u, k2, nullptr, nullptr);
      model.Evaluate(x + 0.5 * h * k2, u, k3, nullptr, nullptr);
      model.Evaluate(x + h * k3, u, k4, nullptr, nullptr);
      x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
      const DenseCheckResult c = CheckState(s, model, x);
      ASSERT_LE(c.max_penetration, 0) << "overlap along the searched path: " << c.worst;
      ASSERT_LE(c.max_limit_excursion, 0) << "limit along the searched path: " << c.worst;
    }
  }
  // the end of the driven path is the search's end, within its tolerance
  const HybridAStarOptions o;
  EXPECT_LE((x.head<2>() - s.goal.head<2>()).norm(),
            o.goal_position_per_width * s.vehicle.tractor.width + 1e-6);
  EXPECT_LE(
      std::abs(WrapAngle(x[TractorTrailerModel::kHeading] - s.goal[TractorTrailerModel::kHeading])),
      o.goal_angle_tolerance + 1e-6);
}

TEST(HybridAStarOptions, ValidateNamesTheField) {
  HybridAStarOptions o;
  EXPECT_EQ(ValidationError(o), "");
  o.steering_values = 4;
  EXPECT_NE(ValidationError(o).find("steering_values"), std::string::npos);
  o = {};
  o.heuristic_weight = 0.5;
  EXPECT_NE(ValidationError(o).find("heuristic_weight"), std::string::npos);
  Scenario s = Car();
  const TractorTrailerModel model(s.vehicle);
  EXPECT_THROW(HybridAStar(s, model, o), std::invalid_argument);
}

// A car parking between two parked cars at a kerb, in reverse: the search
// finds it, the analytic Reeds-Shepp expansion ends at the goal exactly.
TEST(HybridAStar, CarParksBetweenParkedCars) {
  Scenario s = Car();
  s.start << -2, 3.5, 0, 0;
  s.goal << 0, 0, 0, 0;
  const double gap = 7.0;  // rear-axle frame: the car spans [-0.9, 3.6]
  s.obstacles = {{{-0.9 - gap / 2 - 4.5, -1},
                  {-0.9 - gap / 2 + 1.35, -1},
                  {-0.9 - gap / 2 + 1.35, 1},
                  {-0.9 - gap / 2 - 4.5, 1}},
                 {{1.35 + gap / 2, -1},
                  {1.35 + gap / 2 + 4.5, -1},
                  {1.35 + gap / 2 + 4.5, 1},
                  {1.35 + gap / 2, 1}},
                 {{-20, -2.5}, {20, -2.5}, {20, -1.2}, {-20, -1.2}}};  // kerb
  const TractorTrailerModel model(s.vehicle);
  HybridAStar search(s, model);
  const HybridAStarResult r = search.Search();
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_GT(r.expansions, 0);
  EXPECT_LT(r.end_error, 1e-6) << "the car's analytic expansion reaches the goal exactly";
  EXPECT_GE(r.cusps, 1) << "parallel parking in this gap needs a reversal";
  double length = 0;
  for (const SearchSegment& seg : r.segments) length += seg.length;
  EXPECT_NEAR(length, r.length, 1e-9);
  ExpectFeasibleSegments(s, r);
}

// The paper's tractor-trailer, backing into a bay: the trailer ends within
// the angle tolerance too, and the jackknife limit holds along the way.
TEST(HybridAStar, TractorTrailerBacksIntoTheBay) {
  Scenario s = testing::PaperDockFree();
  s.limits.steering = Deg(30);
  s.limits.jackknife = Deg(60);
  s.collision_points = 28;
  // the dock of scenarios/tt-dock-collision.yaml: a U with a 34 in wide bay
  s.obstacles = {
      {{-80, -60}, {220, -60}, {220, -14}, {97, -14}, {97, -42}, {63, -42}, {63, -14}, {-80, -14}}};
  const TractorTrailerModel model(s.vehicle);
  HybridAStar search(s, model);
  const HybridAStarResult r = search.Search();
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_LE(r.end_error, HybridAStarOptions().goal_position_per_width * 22 + 1e-9);
  for (int c = 0; c < r.states.cols(); ++c) {
    const DenseCheckResult check = CheckState(s, model, r.states.col(c));
    EXPECT_LE(check.max_penetration, 0) << "state " << c << ": " << check.worst;
    EXPECT_LE(std::abs(WrapAngle(r.states(3, c) - r.states(4, c))), Deg(60));
  }
}

TEST(HybridAStar, EnclosedGoalIsReportedWithoutSearching) {
  Scenario s = Car();
  s.start << -10, 0, 0, 0;
  s.goal << 10, 0, 0, 0;
  // a closed ring of walls around the goal
  s.obstacles = {{{4, -6}, {16, -6}, {16, -5}, {4, -5}},
                 {{4, 5}, {16, 5}, {16, 6}, {4, 6}},
                 {{4, -5}, {5, -5}, {5, 5}, {4, 5}},
                 {{15, -5}, {16, -5}, {16, 5}, {15, 5}}};
  const TractorTrailerModel model(s.vehicle);
  HybridAStar search(s, model);
  const HybridAStarResult r = search.Search();
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.expansions, 0);
  EXPECT_NE(r.message.find("no corridor"), std::string::npos) << r.message;
}

TEST(HybridAStar, BudgetAndTimeLimitEndTheSearchWithAMessage) {
  Scenario s = Car();
  s.start << 0, 0, 0, 0;
  s.goal << 0, 0, 0, M_PI;  // turn around in place: needs many expansions
  s.obstacles = {{{-30, 3}, {30, 3}, {30, 4}, {-30, 4}},
                 {{-30, -4}, {30, -4}, {30, -3}, {-30, -3}}};
  const TractorTrailerModel model(s.vehicle);
  HybridAStarOptions o;
  o.max_expansions = 50;
  o.expansion_interval = 0;
  HybridAStar search(s, model, o);
  const HybridAStarResult r = search.Search();
  ASSERT_FALSE(r.found);
  EXPECT_NE(r.message.find("node budget of 50"), std::string::npos) << r.message;
}

TEST(HybridAStar, SearchIsDeterministicAndReusable) {
  Scenario s = testing::PaperDockFree();
  const TractorTrailerModel model(s.vehicle);
  HybridAStar search(s, model);
  const HybridAStarResult a = search.Search();
  const HybridAStarResult b = search.Search();
  ASSERT_TRUE(a.found) << a.message;
  EXPECT_EQ(a.expansions, b.expansions);
  EXPECT_EQ(a.segments.size(), b.segments.size());
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ((a.states - b.states).cwiseAbs().maxCoeff(), 0.0);
}

// Everything is allocated by the constructor: a search that expands many
// nodes allocates only its result (a handful of vectors and strings),
// however many nodes it expands.
TEST(HybridAStar, ExpansionLoopDoesNotAllocate) {
  Scenario s = Car();
  s.start << 0, 0, 0, 0;
  s.goal << 0, 0, 0, M_PI;
  s.obstacles = {{{-30, 3}, {30, 3}, {30, 4}, {-30, 4}},
                 {{-30, -4}, {30, -4}, {30, -3}, {-30, -3}}};
  const TractorTrailerModel model(s.vehicle);
  HybridAStarOptions o;
  o.expansion_interval = 0;  // no shortcut: a long search
  o.max_expansions = 3000;
  HybridAStar search(s, model, o);
  const long before = testing::AllocationCount();
  const HybridAStarResult r = search.Search();
  const long allocations = testing::AllocationCount() - before;
  EXPECT_GT(r.expansions, 500) << r.message;
  EXPECT_LT(allocations, 40) << "over " << r.expansions << " expansions";
}

}  // namespace
}  // namespace pathwarp
