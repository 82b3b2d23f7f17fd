// The same problem in inches and in metres, and mirrored (y -> -y), gets
// the same verdict with no initial guess (issue 10, item 4): every length the
// planner uses follows the vehicle's size, so the units do not change the
// method, and every converged plan is free of overlap in the dense check;
// the iteration counts agree within 2. Before the search's lattice was
// centred on the origin, with its costs on a grid of 1e-9 widths and ties to
// the node made first (2026-12-19), they were 6 (inch), 29 (metre) and 7
// (mirrored): rounding in other units and floor() bins changed the searched
// path. Now 3, 3 and 1; the metric search expands the same nodes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// the paper's docking into the U-shaped dock of tt-dock-collision.yaml,
// without an initial guess
Scenario Dock() {
  Scenario s = testing::PaperDockFree();
  s.planner.initial_guess.segments.clear();
  s.limits.steering = testing::Deg(30);
  s.limits.jackknife = testing::Deg(60);
  s.collision_points = 28;
  s.obstacles = {
      {{-80, -60}, {220, -60}, {220, -14}, {97, -14}, {97, -42}, {63, -42}, {63, -14}, {-80, -14}}};
  return s;
}

Scenario Scaled(Scenario s, double k) {
  TractorGeometry& t = s.vehicle.tractor;
  for (double* v : {&t.wheelbase, &t.length, &t.width, &t.rear_overhang, &t.wheel_radius, &t.track})
    *v *= k;
  for (TrailerGeometry& g : s.vehicle.trailers) {
    for (double* v : {&g.hitch_offset, &g.length, &g.width, &g.rear_overhang, &g.body_length,
                      &g.wheel_radius, &g.track})
      *v *= k;
  }
  for (Polygon& p : s.obstacles)
    for (Eigen::Vector2d& v : p) v *= k;
  s.start.head<2>() *= k;
  s.goal.head<2>() *= k;
  s.planner.tolerance *= k;  // the same tolerance, in the new unit
  s.units = LengthUnit::kMeter;
  return s;
}

Scenario Mirrored(Scenario s) {
  const TractorTrailerModel model(s.vehicle);
  for (Polygon& p : s.obstacles) {
    for (Eigen::Vector2d& v : p) v.y() = -v.y();
    std::reverse(p.begin(), p.end());  // keep the orientation
  }
  for (Eigen::VectorXd* x : {&s.start, &s.goal}) {
    (*x)[1] = -(*x)[1];
    for (int i = 2; i < x->size(); ++i) (*x)[i] = -(*x)[i];  // every angle
  }
  return s;
}

void ExpectSolved(const Scenario& s, const Plan& p) {
  ASSERT_EQ(p.summary.status, SolverStatus::kConverged) << s.name << ": " << p.summary.message;
  const DenseCheckResult d =
      DenseCheck(s, TractorTrailerModel(s.vehicle), StackedCoefficients(p.coefficients), 10);
  EXPECT_EQ(d.max_penetration, 0) << s.name << ": " << d.worst;
}

TEST(ScaleAndMirror, InchesMetresAndMirroredAgree) {
  const Scenario inch = Dock();
  const Scenario metre = Scaled(inch, 0.0254);
  const Scenario mirror = Mirrored(inch);
  const Plan a = PlanScenario(inch), b = PlanScenario(metre), c = PlanScenario(mirror);
  ExpectSolved(inch, a);
  ExpectSolved(metre, b);
  ExpectSolved(mirror, c);
  std::printf("iterations: inch %d, metre %d, mirrored %d; seeds %s, %s, %s\n",
              a.summary.iterations, b.summary.iterations, c.summary.iterations, a.seed.c_str(),
              b.seed.c_str(), c.seed.c_str());
  EXPECT_LE(std::abs(a.summary.iterations - b.summary.iterations), 2);
  EXPECT_LE(std::abs(a.summary.iterations - c.summary.iterations), 2);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.seed, c.seed);
  // the same search in either unit
  EXPECT_EQ(a.search.expansions, b.search.expansions);
  EXPECT_NEAR(b.search.length, 0.0254 * a.search.length, 1e-6 * b.search.length);
}

}  // namespace
}  // namespace pathwarp
